//! Re-planning for a moved head: the answers to "what now?" once the head is not where the
//! schedule was planned for.
//!
//! - `certify`: whether a plan is still proven against the head where it now is
//!   ([`certify_remainder`], [`certify_schedule`]): the schedule's own motions from a time on,
//!   proven one by one by the certified motion check with each phase's rules (what is held, the
//!   contacts allowed) from the plan and the head's solids grown by what is not known about the
//!   head (its reported pose's error, its motion during the latency), up to where the first one
//!   is not;
//! - `decide`: the decision for a head update ([`Planner::replan`](crate::Planner::replan),
//!   [`Decision`], [`Replan`]): `continue`, `replanned`, `retreat_and_retry` or `abort`, the
//!   cheapest whose plan is proven for the horizon.
//!
//! Not built: `reanchored` (the remaining mouth segments moved with the head in its frame,
//! joined by a certified transition): the ladder refuses it with that reason and goes on to the
//! retreat and retry. A head update that changes the mouth's opening is not taken either (the
//! world's solids would change shape, not only pose).

mod certify;
mod decide;

pub use certify::{certify_remainder, certify_schedule, Certified, CertifyError, CertifyFailure};
pub use decide::{
    Decision, NewPlan, Refusal, Replan, ReplanError, ReplanSettings, DEFAULT_HEAD_SPEED_MM_S, DEFAULT_HORIZON_S,
    DEFAULT_LATENCY_S,
};
