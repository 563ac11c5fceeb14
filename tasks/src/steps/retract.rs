//! `retract`: back out of the mouth along the corridor, guided, touching nothing: the mirror
//! of `insert`, from wherever the tip is on the corridor to the insertion's pre-insertion pose.

use super::{Context, Holding, Progress, StepFailure, StepPlan};
use crate::guided::{line, AxisRule};
use planner::scene::task::Step;

pub fn plan(ctx: &Context, p: &mut Progress, index: usize) -> Result<StepPlan, StepFailure> {
    let Some(insertion) = p.insertion.clone() else {
        return Err(StepFailure::Precondition("nothing to retract: no `insert` step before".into()));
    };
    let (Some(first), true) = (insertion.first(), p.holding == Holding::Swab) else {
        return Err(StepFailure::Precondition("the tool holds no swab in the mouth".into()));
    };
    let tip = ctx.swab_tip();
    let lm = &ctx.scene.head.landmarks;
    let here = ctx.here(&tip, &p.state);
    let out = ctx.here(&tip, first);
    let corridor = ctx.segment(
        "retract along the corridor",
        &tip,
        &p.state,
        &line(here.point, out.point, AxisRule::Fixed(lm.corridor_direction), ctx.guide.options.step),
        Holding::Swab,
        ctx.allowed(Vec::new())?,
    )?;
    let end = super::last_state(std::slice::from_ref(&corridor), &p.state);
    let plan = StepPlan {
        index,
        step: Step::Retract,
        entry: None,
        segments: vec![corridor],
        end: end.clone(),
        holding_before: Holding::Swab,
        holding_after: Holding::Swab,
        left_in_tube: None,
        event_at_end: None,
        strokes: Vec::new(),
    };
    p.state = end;
    p.insertion = None;
    Ok(plan)
}
