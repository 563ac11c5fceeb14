//! `tube`: put the swab into the transport tube tip first, down its axis, until the break
//! point is level with the rim.
//!
//! Geometry: the swab's axis down the tube's axis. Entry: the tip end the margin +
//! [`ABOVE_RIM`] mm above the rim's centre. Segment: the tip end down the axis to
//! `break_point` below the rim (the fit rule of the scene leaves the bottom clearance under
//! it). Allowed contacts: none. The modelled bore is at least the tip radius + the margin (the
//! loader checks it), so a swab on the axis keeps the margin from the wall inside and never
//! comes near the tube's outside; allowing `swab_tip`/`swab_shaft` vs `tube` would only hide
//! a swab that strays off the axis.

use super::{Context, Holding, Progress, StepFailure, StepPlan};
use crate::guided::{line, AxisRule, Waypoint};
use nalgebra::Unit;
use planner::scene::task::Step;

/// Height of the waiting tip end above the rim, beyond the margin (mm).
pub const ABOVE_RIM: f64 = 3.0;

pub fn plan(ctx: &Context, p: &mut Progress, index: usize) -> Result<StepPlan, StepFailure> {
    if p.holding != Holding::Swab {
        return Err(StepFailure::Precondition("the tool holds no swab to put into the tube".into()));
    }
    let tube = &ctx.scene.tube;
    let up = tube.axis.into_inner();
    let axis = Unit::new_unchecked(-up);
    let above = tube.rim_centre + up * (ctx.scene.margin + ABOVE_RIM);
    let down = tube.rim_centre - up * ctx.scene.swab.break_point;
    let tip = ctx.swab_tip();
    let entry = ctx.pose(&tip, &Waypoint { point: above, axis }, &p.state, Holding::Swab).map_err(StepFailure::guided(
        format!(
            "the tube is out of reach (no configuration holds the swab on its axis above the rim at ({:.1}, {:.1}, {:.1}) mm)",
            tube.rim_centre.x, tube.rim_centre.y, tube.rim_centre.z
        ),
    ))?;
    let descend = ctx.segment(
        "lower into the tube",
        &tip,
        &entry,
        &line(above, down, AxisRule::Fixed(axis), ctx.guide.options.step),
        Holding::Swab,
        ctx.allowed(Vec::new())?,
    )?;
    let end = super::last_state(std::slice::from_ref(&descend), &entry);
    let plan = StepPlan {
        index,
        step: Step::Tube,
        entry: Some(entry),
        segments: vec![descend],
        end: end.clone(),
        holding_before: Holding::Swab,
        holding_after: Holding::Swab,
        left_in_tube: None,
        event_at_end: None,
        strokes: Vec::new(),
    };
    p.state = end;
    Ok(plan)
}
