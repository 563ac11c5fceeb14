//! `move`: go to a configuration, or put the tool at a position (optionally its axis within a
//! cone), reached by a free motion. A tool pose is solved by IK at the current stage position,
//! then over the stage's travel.

use kinematics::inverse::{solve_from, IkFrame, IkOptions, IkTarget};

use super::{simple, Context, Progress, StepFailure, StepPlan};
use planner::scene::task::{MoveTarget, Step};

pub fn plan(ctx: &Context, p: &mut Progress, index: usize, target: &MoveTarget) -> Result<StepPlan, StepFailure> {
    let model = &ctx.collision.model;
    let goal = match target {
        MoveTarget::Angles { angles, stage } => model.state(angles, stage.unwrap_or(p.state.stage()))?,
        MoveTarget::ToolPose { position, axis } => {
            let (lo, hi) = model.config().stage.range();
            let mut stages = vec![p.state.stage()];
            if hi > lo {
                stages.extend((0..=50).map(|i| lo + (hi - lo) * f64::from(i) / 50.0));
            }
            let mut found = None;
            for s in stages {
                let base_from_world = model.world_from_base_at(s).inverse();
                let mut t = IkTarget::position((base_from_world * position).coords, IkFrame::Tool);
                if let Some((a, cone)) = axis {
                    t = t.with_axis(base_from_world.rotation * a, *cone);
                }
                if let Ok(sol) = solve_from(model.robot(), &t, &IkOptions::default(), p.state.angles()) {
                    let st = model.state(&sol.angles, s)?;
                    if ctx.free(&st, p.holding) {
                        found = Some(st);
                        break;
                    }
                }
            }
            found.ok_or_else(|| {
                StepFailure::Geometry(format!(
                    "no collision-free configuration puts the tool at ({:.1}, {:.1}, {:.1}) mm{}",
                    position.x,
                    position.y,
                    position.z,
                    if axis.is_some() { " with its axis in the cone" } else { "" }
                ))
            })?
        }
    };
    if !ctx.free(&goal, p.holding) {
        return Err(StepFailure::Geometry("the target configuration does not keep the margin".into()));
    }
    let holding = p.holding;
    Ok(simple(index, Step::Move(target.clone()), p, Some(goal), holding))
}
