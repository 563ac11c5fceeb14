//! The answer to a head update: [`answer_head`], the one place the re-planning decisions for a
//! moved head are made, by `Planner::replan` (`tasks::replan`): `continue`, `replanned`,
//! `reanchored`, `retreat_and_retry` or `abort`.
//!
//! Only a running plan is re-planned. Idle, held or retreating, a head update is an error (kind
//! `not_built`) and nothing changes: the service does not decide for a robot at rest at a hold
//! or on its way to park. A `mouth_opening_mm` rebuilds the head with that opening (the
//! planner keeps it for later updates): a changed mouth is never `reanchored`, and one too
//! small for the swab with the margin gets no new insertion.

use planner::scene::PoseUncertainty;
use tasks::replan::{Decision as ReplanDecision, HeadReport, NewPlan, ReplanError, ReplanSettings};
use tasks::sequencer::Procedure;
use tasks::{Planner, SCHEMA_VERSION};

use super::protocol::{Decision, ErrorKind, HeadAnswer, HeadRequest, HeadTag, Id};
use super::session::{Outputs, Settings, Stage};

/// What [`answer_head`] is given.
pub struct HeadContext<'a> {
    /// The update's input line and `id` (for the answer).
    pub line: usize,
    pub id: Option<Id>,
    /// The planner, loaded once: the decision re-poses its head to the report.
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
pub enum HeadOutcome {
    /// A decision. With `plan`, that procedure becomes the current plan (its schedule the one
    /// the answer's `out` names; its gate is the `insert` step's start unless already
    /// confirmed); `decision: abort` ends the plan as an `abort` request does.
    Decided { answer: HeadAnswer, plan: Option<Box<Procedure>> },
    /// An error answer (`{schema_version, id, error: {kind, message}}`).
    Error { kind: ErrorKind, message: String },
}

/// Answers the head update `update` (parsed and checked: finite, in range; `update.t` within
/// the current schedule): `Planner::replan` on the running plan with the update's uncertainty
/// (the scene head's without one), `--latency-ms` and `--head-speed-mm-s`.
pub fn answer_head(ctx: HeadContext<'_>, update: &HeadRequest) -> HeadOutcome {
    let error = |kind, message: String| HeadOutcome::Error { kind, message: format!("line {}: {message}", ctx.line) };
    let current = match ctx.stage {
        Stage::Running(p) => &p.procedure,
        Stage::Idle => {
            return error(
                ErrorKind::NotBuilt,
                "head: no plan is running: a head update is decided only for a running plan".into(),
            )
        }
        Stage::Held { .. } => {
            return error(
                ErrorKind::NotBuilt,
                "head: the plan is held: a head update is not decided while held (resume or abort first)".into(),
            )
        }
        Stage::Aborted => {
            return error(
                ErrorKind::NotBuilt,
                "head: a retreat is under way: a head update is not decided for it".into(),
            )
        }
    };
    let uncertainty = match update.uncertainty {
        Some(u) => match PoseUncertainty::new(u.position_mm.0, u.angle_deg.0) {
            Some(u) => Some(u),
            None => return error(ErrorKind::InvalidRequest, "uncertainty: finite values ≥ 0 expected".into()),
        },
        None => None,
    };
    let settings = ReplanSettings {
        latency: ctx.settings.latency_s(),
        head_speed: ctx.settings.head_speed_mm_s,
        uncertainty,
        options: ctx.settings.options.clone(),
        ..ReplanSettings::default()
    };
    let report = HeadReport {
        world_from_head: update.pose.world_from_head(),
        mouth_opening: update.mouth_opening_mm.map(|m| m.0),
    };
    let answer = match ctx.planner.replan(current, update.t.0, report, &settings) {
        Ok(a) => a,
        Err(e @ (ReplanError::OutsideSchedule { .. } | ReplanError::Settings(_) | ReplanError::Pose(_))) => {
            return error(ErrorKind::InvalidRequest, format!("head: {e}"))
        }
        Err(e @ (ReplanError::NoRetreat { .. } | ReplanError::MouthClosed { .. })) => {
            return error(ErrorKind::NoSolution, format!("head: {e}"))
        }
        Err(e) => return error(ErrorKind::Internal, format!("head: {e}")),
    };
    let decision = match answer.decision {
        ReplanDecision::Continue => Decision::Continue,
        ReplanDecision::Replanned => Decision::Replanned,
        ReplanDecision::Reanchored => Decision::Reanchored,
        ReplanDecision::RetreatAndRetry => Decision::RetreatAndRetry,
        ReplanDecision::Abort => Decision::Abort,
    };
    let reason = answer.reason();
    let (out, plan) = match answer.plan {
        None => (None, None),
        Some(NewPlan::Procedure(p)) => match ctx.outputs.write("replan", &p.schedule) {
            Ok(path) => (Some(path.display().to_string()), Some(p)),
            Err(e) => return error(ErrorKind::Internal, e),
        },
        Some(NewPlan::Retreat(r)) => match ctx.outputs.write("abort", &r.schedule) {
            Ok(path) => (Some(path.display().to_string()), None),
            Err(e) => return error(ErrorKind::Internal, e),
        },
    };
    HeadOutcome::Decided {
        answer: HeadAnswer {
            schema_version: SCHEMA_VERSION,
            id: ctx.id,
            kind: HeadTag::Tag,
            decision,
            t: answer.at,
            certified_until: answer.certified_until,
            reason,
            out,
            margin_mm: answer.margin,
        },
        plan,
    }
}
