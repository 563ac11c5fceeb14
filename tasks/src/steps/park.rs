//! `park`: return to the scene's start configuration (reached by a free motion).

use super::{simple, Context, Progress, StepFailure, StepPlan};
use planner::scene::task::Step;

pub fn plan(ctx: &Context, p: &mut Progress, index: usize) -> Result<StepPlan, StepFailure> {
    let start = ctx.collision.start_state(ctx.scene)?;
    if !ctx.free(&start, p.holding) {
        return Err(StepFailure::Geometry(
            "the park configuration does not keep the margin with what the tool holds".into(),
        ));
    }
    let holding = p.holding;
    Ok(simple(index, Step::Park, p, Some(start), holding))
}
