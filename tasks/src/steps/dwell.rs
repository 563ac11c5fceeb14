//! `dwell`: stay where the previous step ended for some seconds (the schedule holds the state).

use super::{simple, Context, Progress, StepFailure, StepPlan};
use planner::scene::task::Step;

pub fn plan(_ctx: &Context, p: &mut Progress, index: usize, step: &Step) -> Result<StepPlan, StepFailure> {
    let holding = p.holding;
    Ok(simple(index, step.clone(), p, None, holding))
}
