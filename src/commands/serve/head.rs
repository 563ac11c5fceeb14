//! The answer to a head update: [`answer_head`], the one place the re-planning decisions for a
//! moved head (`continue`, `replanned`, `reanchored`, `retreat_and_retry`, `abort`) are made.
//!
//! On this branch the decisions are not built: every head update that reaches it (valid, not
//! superseded, its `t` within the current schedule and not past a closed gate) is answered with
//! an error of kind `not_built`, and nothing changes (the planner's head stays where it is).

use tasks::sequencer::Procedure;
use tasks::Planner;

use super::protocol::{ErrorKind, HeadAnswer, HeadRequest, Id};
use super::session::{Outputs, Settings, Stage};

/// What [`answer_head`] is given.
#[allow(dead_code, reason = "read by the replan decisions, not on this branch")]
pub struct HeadContext<'a> {
    /// The update's input line and `id` (for the answer).
    pub line: usize,
    pub id: Option<Id>,
    /// The planner, loaded once: the decision may re-pose its head (`Planner::set_head_pose`).
    pub planner: &'a mut Planner,
    /// Where the service is: no plan, running the current plan (its procedure, gate and CSV),
    /// held (the plan, the hold and its resumption when already planned), or aborted.
    pub stage: &'a Stage,
    /// `--seed`, `--latency-ms`, `--head-speed-mm-s`, the sequencer's options.
    pub settings: &'a Settings,
    /// Where a decision's schedule is written (`outputs.write("replan", &schedule)`).
    pub outputs: &'a mut Outputs,
}

/// What the service does with a head update.
#[allow(dead_code, reason = "`Decided` is made by the replan decisions, not on this branch")]
pub enum HeadOutcome {
    /// A decision. With `plan`, that procedure becomes the current plan (its schedule the one
    /// the answer's `out` names; its gate is the `insert` step's start unless already
    /// confirmed); `decision: abort` ends the plan as an `abort` request does.
    Decided { answer: HeadAnswer, plan: Option<Box<Procedure>> },
    /// An error answer (`{schema_version, id, error: {kind, message}}`).
    Error { kind: ErrorKind, message: String },
}

/// Answers the head update `update` (parsed and checked: finite, in range; `update.t` within
/// the current schedule). Its pose is `update.pose.world_from_head()`; the widening of a
/// certification against it is `uncertainty.widening(lever, settings.head_speed_mm_s,
/// settings.latency_s())` with the update's uncertainty, or the scene head's without one.
pub fn answer_head(ctx: HeadContext<'_>, update: &HeadRequest) -> HeadOutcome {
    let _ = update;
    HeadOutcome::Error {
        kind: ErrorKind::NotBuilt,
        message: format!("line {}: head updates are answered by the replan decisions, not on this branch", ctx.line),
    }
}
