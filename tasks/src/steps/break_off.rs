//! `break`: lever the shaft against the tube's rim until it breaks at the break point.
//!
//! Geometry: the swab stands in the tube with its break point level with the rim (after
//! `tube`). Lean: the swab turns about its tip end until the break point reaches the rim's
//! inner edge on the side of the lever direction d (the shaft touching the rim there, by
//! [`RIM_CONTACT`] at most). Bend: the handle part turns about the break
//! point by the break angle, its handle end moving further toward d, over the rim's edge; the
//! tip part stays where the lean left it, hanging in the tube (checked: its axis segment with
//! the tip's radius stays within the modelled bore and above the inner bottom). The bend is
//! certified with the handle part only (the collision model's swab is rigid; the shaft bends).
//! d: the `direction` parameter; by default away from the robot's base, else toward it, else
//! to either side, whichever works first. The lever needs stage travel: with the clinic's earlier
//! 250 mm travel no direction allowed 30° (away from the base the stage ran out at ~9°, toward it
//! section 1 reached its 85° limit at ~22°), hence its 400 mm travel now.

use nalgebra::{Point3, Unit, UnitQuaternion, Vector3};
use planner::collision::{AllowedContact, PartId};
use planner::scene::TubeGeometry;

use super::{Context, Holding, Progress, Segment, StepFailure, StepPlan, RIM_CONTACT};
use crate::guided::{turn, Waypoint};
use crate::sequencer::EventKind;
use planner::scene::task::{BreakParams, Step};

/// How far the break point may be from the rim's level when the step starts (mm).
pub const LEVEL_TOLERANCE: f64 = 0.5;

/// Where the tip part leaves the tube's bore ([`tip_part_inside`]).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum TipPartOutside {
    /// Part of it is `height` mm above the rim.
    #[error("the tip part sticks {height:.2} mm out of the tube")]
    SticksOut { height: f64 },
    /// It reaches `reach` mm from the tube's axis (its radius included) `depth` mm below the
    /// rim, beyond the modelled bore's radius `bore`.
    #[error(
        "the tip part reaches {reach:.2} mm from the tube's axis {depth:.1} mm below the rim, beyond the bore ({bore:.2} mm)"
    )]
    BeyondBore { reach: f64, depth: f64, bore: f64 },
    #[error("the tip part reaches the tube's bottom")]
    Bottom,
}

/// Whether the tip part, the segment from the break point `b` to the tip end `e`, lies in the
/// bore with its radii: the shaft's radius near the break point, the tip's over the tip.
pub fn tip_part_inside(
    tube: &TubeGeometry,
    b: &Point3<f64>,
    e: &Point3<f64>,
    shaft_r: f64,
    tip_r: f64,
    tip_len: f64,
) -> Result<(), TipPartOutside> {
    let up = tube.axis.into_inner();
    let len = (e - b).norm();
    for i in 0..=100 {
        let t = i as f64 / 100.0;
        let q = b + (e - b) * t;
        let rel = q - tube.rim_centre;
        let h = rel.dot(&up);
        let radial = (rel - up * h).norm();
        let r = if (1.0 - t) * len <= tip_len { tip_r } else { shaft_r };
        if h > 1e-6 {
            return Err(TipPartOutside::SticksOut { height: h });
        }
        if radial + r > tube.modelled_inner_radius + 1e-6 {
            return Err(TipPartOutside::BeyondBore { reach: radial + r, depth: -h, bore: tube.modelled_inner_radius });
        }
        if -h + r > tube.inner_depth {
            return Err(TipPartOutside::Bottom);
        }
    }
    Ok(())
}

pub fn plan(ctx: &Context, p: &mut Progress, index: usize, params: &BreakParams) -> Result<StepPlan, StepFailure> {
    if p.holding != Holding::Swab {
        return Err(StepFailure::Precondition("the tool holds no whole swab to break".into()));
    }
    let scene = ctx.scene;
    let tube = &scene.tube;
    let up = tube.axis.into_inner();
    let (tip, bp) = (ctx.swab_tip(), ctx.break_point());
    let b0 = ctx.here(&bp, &p.state);
    let e0 = ctx.here(&tip, &p.state);
    let level = (b0.point - tube.rim_centre).dot(&up);
    let radial = ((b0.point - tube.rim_centre) - up * level).norm();
    if level.abs() > LEVEL_TOLERANCE || radial > tube.modelled_inner_radius {
        return Err(StepFailure::Precondition(format!(
            "the break point is not at the tube's rim ({level:+.1} mm from its level, {radial:.1} mm from its axis); \
             `tube` must come first"
        )));
    }
    // Without a given direction: away from the base first, then toward it, then sideways.
    let away = tube.rim_centre.coords - scene.world_from_base_at(p.state.stage()).translation.vector;
    let candidates = match params.direction {
        Some(d) => vec![("the given direction", d)],
        None => {
            let side = up.cross(&away);
            vec![
                ("away from the base", away),
                ("toward the base", -away),
                ("to one side", side),
                ("to the other side", -side),
            ]
        }
    };
    let mut failures = Vec::new();
    for (label, toward) in candidates {
        match lever(ctx, p, params, &e0, toward) {
            Ok(plan) => {
                let (lean, bend, b1, e1) = plan;
                let segments = vec![lean, bend];
                let end = super::last_state(&segments, &p.state);
                let plan = StepPlan {
                    index,
                    step: Step::Break(params.clone()),
                    entry: None,
                    segments,
                    end: end.clone(),
                    holding_before: Holding::Swab,
                    holding_after: Holding::Handle,
                    left_in_tube: Some((b1, e1)),
                    event_at_end: None,
                    strokes: Vec::new(),
                };
                p.state = end;
                p.holding = Holding::Handle;
                return Ok(plan);
            }
            Err(e) => failures.push((label, e)),
        }
    }
    if failures.len() == 1 {
        return Err(failures.swap_remove(0).1);
    }
    let all = failures.iter().map(|(l, e)| format!("{l}: {e}")).collect::<Vec<_>>().join("; ");
    Err(StepFailure::Geometry(format!("no lever direction works ({all})")))
}

type Lever = (Segment, Segment, Point3<f64>, Point3<f64>);

/// The lean and the bend toward `toward`, with the tip part's ends after the lean.
fn lever(
    ctx: &Context,
    p: &Progress,
    params: &BreakParams,
    e0: &Waypoint,
    toward: Vector3<f64>,
) -> Result<Lever, StepFailure> {
    let (tube, swab) = (&ctx.scene.tube, &ctx.scene.swab);
    let up = tube.axis.into_inner();
    let (tip, bp) = (ctx.swab_tip(), ctx.break_point());
    let flat = toward - up * toward.dot(&up);
    if flat.norm() < 1e-6 {
        return Err(StepFailure::Geometry("the break direction is along the tube's axis".into()));
    }
    let d = flat.normalize();
    // The rim's inner edge on d's side, where the shaft is levered.
    let edge = tube.rim_centre + d * (tube.modelled_inner_radius - swab.shaft_radius);
    let lean_axis = Unit::new_normalize(e0.point - edge);
    let lean = ctx.segment(
        "lean on the rim",
        &tip,
        &p.state,
        &turn(e0.point, e0.axis, lean_axis, ctx.guide.options.angle_step),
        Holding::Swab,
        ctx.allowed(vec![AllowedContact::new(PartId::SwabShaft, "tube", RIM_CONTACT)])?,
    )?;
    let leaned = super::last_state(std::slice::from_ref(&lean), &p.state);
    let b1 = ctx.here(&bp, &leaned);
    let e1 = ctx.here(&tip, &leaned);
    tip_part_inside(tube, &b1.point, &e1.point, swab.shaft_radius, swab.tip_radius, swab.tip_length)
        .map_err(|m| StepFailure::Geometry(format!("after leaning on the rim, {m}")))?;
    // Turning the swab's axis about up × d moves its handle end toward d.
    let k = Unit::new_normalize(up.cross(&d));
    let bent = Unit::new_normalize(UnitQuaternion::from_axis_angle(&k, params.angle) * b1.axis.into_inner());
    let mut bend = ctx.segment(
        "bend at the break point",
        &bp,
        &leaned,
        &turn(b1.point, b1.axis, bent, ctx.guide.options.angle_step),
        Holding::Handle,
        ctx.allowed(vec![
            AllowedContact::new(PartId::SwabShaft, "tube", RIM_CONTACT),
            AllowedContact::new(PartId::SwabTip, "tube", RIM_CONTACT),
        ])?,
    )?;
    // The shaft breaks where the bend ends.
    bend.event_at_end = Some(EventKind::Break);
    Ok((lean, bend, b1.point, e1.point))
}
