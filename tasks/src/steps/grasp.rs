//! `grasp`: pick the waiting swab out of its holder by the handle.
//!
//! Geometry: the tool's axis on the swab's axis (down the hole), its origin where the swab's
//! frame wants the gripping face (`holder.world_from_swab · tool_from_swab⁻¹`). Entry:
//! [`APPROACH`] mm above that on the same axis. Segments: the guided descent onto the handle
//! (empty-handed, touching nothing), then the lift along the hole's axis until the tip end is
//! the margin + [`LIFT_CLEARANCE`] above the holder's top (the tip may touch the hole's floor
//! it rests on, by [`HOLDER_REST`]).

use nalgebra::{Point3, Unit, Vector3};
use planner::collision::{AllowedContact, PartId};

use super::{Context, Holding, Progress, StepFailure, StepPlan, HOLDER_REST};
use crate::guided::{line, AxisRule, Waypoint};
use crate::sequencer::EventKind;
use planner::scene::task::Step;

/// Distance of the entry above the grip, along the swab's axis (mm).
pub const APPROACH: f64 = 30.0;
/// Height of the lifted tip end above the holder's top, beyond the margin (mm).
pub const LIFT_CLEARANCE: f64 = 5.0;

pub fn plan(ctx: &Context, p: &mut Progress, index: usize) -> Result<StepPlan, StepFailure> {
    if p.holding != Holding::Nothing {
        return Err(StepFailure::Precondition("the tool already holds something; release it first".into()));
    }
    let scene = ctx.scene;
    let world_from_tool = scene.holder.world_from_swab * scene.swab.tool_from_swab.inverse();
    let axis = Unit::new_normalize(world_from_tool.rotation * Vector3::z());
    let grip = Point3::from(world_from_tool.translation.vector);
    let above = grip - axis.into_inner() * APPROACH;
    let tool = ctx.tool();
    let step = ctx.guide.options.step;
    let entry = ctx
        .pose(&tool, &Waypoint { point: above, axis }, &p.state, Holding::Nothing)
        .map_err(StepFailure::guided("the swab in its holder is out of reach (the tool above the handle)"))?;
    let mut descend = ctx.segment(
        "descend onto the handle",
        &tool,
        &entry,
        &line(above, grip, AxisRule::Fixed(axis), step),
        Holding::Nothing,
        ctx.allowed(Vec::new())?,
    )?;
    // The tool grips the handle where the descent ends.
    descend.event_at_end = Some(EventKind::SuctionOn);
    let lift_by = scene.holder.hole_depth + scene.margin + LIFT_CLEARANCE;
    let gripped = super::last_state(std::slice::from_ref(&descend), &entry);
    let lift = ctx.segment(
        "lift out of the holder",
        &tool,
        &gripped,
        &line(grip, grip - axis.into_inner() * lift_by, AxisRule::Fixed(axis), step),
        Holding::Swab,
        ctx.allowed(vec![AllowedContact::new(PartId::SwabTip, "holder", HOLDER_REST)])?,
    )?;
    let segments = vec![descend, lift];
    let end = super::last_state(&segments, &entry);
    let plan = StepPlan {
        index,
        step: Step::Grasp,
        entry: Some(entry),
        segments,
        end: end.clone(),
        holding_before: Holding::Nothing,
        holding_after: Holding::Swab,
        left_in_tube: None,
        event_at_end: None,
        strokes: Vec::new(),
    };
    p.state = end;
    p.holding = Holding::Swab;
    Ok(plan)
}
