//! `sample`: wipe each target region with the swab tip.
//!
//! Geometry, per region (target point T on its surface, outward normal n, into the cavity):
//! the swab turns about the mouth centre (a remote centre of motion: the shaft stays in the
//! middle of the mouth opening), its tip capsule's end sphere (radius r) centred at
//! `T + n (r − press_depth) + s u`, `u` the stroke direction in the surface and `s` in
//! [−L/2, L/2] (the window slides by up to 4 mm where a centred one comes too near a
//! neighbour): so the tip presses exactly `press_depth` into a flat surface (less into a
//! convex one). Strokes run across the posterior wall (the head's y axis: under the uvula the
//! corridor has little height) and up and down the tonsils (their height; across them their
//! curvature would lift the tip off). Segments: approach to [`LIFT_GAP`] + the margin off the
//! surface at the stroke window's middle, touching nothing; press there; half a pass to one end
//! of the window, then the passes (length L, alternating, `strokes` of them), half a pass back
//! to the middle; lift off; back to the corridor's end, touching nothing. Press, strokes and
//! lift-off allow only `swab_tip` against that region, by the press depth +
//! [`PRESS_TOLERANCE`].

use nalgebra::{Point3, Vector3};
use planner::collision::{AllowedContact, PartId, State};
use planner::scene::SamplingTarget;

use super::{Context, Holding, Progress, Segment, StepFailure, StepPlan, PRESS_TOLERANCE};
use crate::guided::pivot_line;
use planner::scene::task::{Region, SampleParams, Step};

/// Distance beyond the margin of the tip from the surface before pressing and after (mm).
pub const LIFT_GAP: f64 = 1.5;
/// Shifts of the stroke's middle along the surface tried in turn (mm).
pub const WINDOW_SHIFTS: [f64; 9] = [0.0, 1.0, -1.0, 2.0, -2.0, 3.0, -3.0, 4.0, -4.0];

pub fn plan(ctx: &Context, p: &mut Progress, index: usize, params: &SampleParams) -> Result<StepPlan, StepFailure> {
    if p.holding != Holding::Swab || p.insertion.is_none() {
        return Err(StepFailure::Precondition("the swab must be inserted first (`insert` before `sample`)".into()));
    }
    let scene = ctx.scene;
    let lm = &scene.head.landmarks;
    let r = scene.swab.tip_radius;
    let pivot = lm.mouth_centre;
    let tip = ctx.swab_tip();
    let step = ctx.guide.options.step;
    // Waypoints of the tip's end-sphere centre along a line, the axis through the pivot.
    let centres = |from: Point3<f64>, to: Point3<f64>| pivot_line(from, to, pivot, r, step);
    let home = ctx.here(&tip, &p.state);
    let home_centre = home.point - home.axis.into_inner() * r;
    let head = scene.head.world_from_head.rotation;
    let mut segments: Vec<Segment> = Vec::new();
    let mut state = p.state.clone();
    let mut push = |seg: Segment, state: &mut State| {
        if let Some(s) = seg.states.last() {
            *state = s.clone();
        }
        segments.push(seg);
    };
    for &region in &params.regions {
        let t: &SamplingTarget = match region {
            Region::PosteriorWall => &lm.posterior_wall,
            Region::TonsilLeft => &lm.tonsil_left,
            Region::TonsilRight => &lm.tonsil_right,
        };
        let name = region.name();
        let n = t.normal.into_inner();
        let along = match region {
            Region::PosteriorWall => head * Vector3::y(),
            _ => head * Vector3::z(),
        };
        let u = (along - n * along.dot(&n)).normalize();
        let half = 0.5 * params.stroke_length;
        let off = r + scene.margin + LIFT_GAP;
        let press = r - params.press_depth;
        let touch =
            ctx.allowed(vec![AllowedContact::new(PartId::SwabTip, name, params.press_depth + PRESS_TOLERANCE)])?;
        let none = ctx.allowed(Vec::new())?;
        // The legs with the stroke's middle `o` mm along u from the target point. Approach,
        // press and lift at the middle: the stroke's ends may lie nearer other parts of the
        // region (the palatopharyngeal folds beside the posterior wall) than the margin.
        let legs = |o: f64| {
            let at = |depth: f64, s: f64| t.point + n * depth + u * (o + s);
            // A slid window says so in every label.
            let name = if o == 0.0 { name.to_string() } else { format!("{name} [window {o:+} mm]") };
            let mut legs: Vec<(String, Point3<f64>, Point3<f64>, bool)> = vec![
                (format!("approach {name}"), home_centre, at(off, 0.0), false),
                (format!("press {name}"), at(off, 0.0), at(press, 0.0), true),
            ];
            let mut s = 0.0;
            for k in 1..=params.strokes {
                let to = if k % 2 == 1 { -half } else { half };
                // The first pass starts at the middle: half a pass out, then the full pass.
                if k == 1 {
                    legs.push((format!("stroke {k} {name} (to its start)"), at(press, s), at(press, -to), true));
                    s = -to;
                }
                legs.push((format!("stroke {k} {name}"), at(press, s), at(press, to), true));
                s = to;
            }
            legs.push((format!("stroke end {name}"), at(press, s), at(press, 0.0), true));
            legs.push((format!("lift off {name}"), at(press, 0.0), at(off, 0.0), true));
            legs.push((format!("return from {name}"), at(off, 0.0), home_centre, false));
            legs
        };
        let run = |o: f64| -> Result<Vec<Segment>, StepFailure> {
            let mut out: Vec<Segment> = Vec::new();
            let mut st = state.clone();
            for (label, from, to, contact) in legs(o) {
                let allowed = if contact { touch.clone() } else { none.clone() };
                let seg = ctx.segment(label, &tip, &st, &centres(from, to), Holding::Swab, allowed)?;
                st = super::last_state(std::slice::from_ref(&seg), &st);
                out.push(seg);
            }
            Ok(out)
        };
        // Centred on the target first; where a stroke's end comes too near a neighbour (the
        // tongue under a tonsil in a small mouth), the window slides along the surface.
        let mut first_failure = None;
        let mut done = None;
        for o in WINDOW_SHIFTS {
            match run(o) {
                Ok(segs) => {
                    done = Some(segs);
                    break;
                }
                Err(e) => {
                    first_failure.get_or_insert(e);
                }
            }
        }
        match (done, first_failure) {
            (Some(segs), _) => {
                for seg in segs {
                    push(seg, &mut state);
                }
            }
            (None, Some(e)) => {
                return Err(StepFailure::Geometry(format!(
                    "{name}: no stroke window within {} mm of the target works; centred: {e}",
                    WINDOW_SHIFTS.iter().fold(0.0f64, |m, x| m.max(x.abs()))
                )))
            }
            (None, None) => return Err(StepFailure::Geometry(format!("{name}: no stroke window to try"))),
        }
    }
    let end = super::last_state(&segments, &p.state);
    let plan = StepPlan {
        index,
        step: Step::Sample(params.clone()),
        entry: None,
        segments,
        end: end.clone(),
        holding_before: Holding::Swab,
        holding_after: Holding::Swab,
        left_in_tube: None,
        event_at_end: None,
    };
    p.state = end;
    Ok(plan)
}
