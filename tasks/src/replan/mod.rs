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
//!   [`Decision`], [`Replan`]): `continue`, `replanned`, `reanchored`, `retreat_and_retry` or
//!   `abort`, the cheapest whose plan is proven for the horizon;
//! - `reanchor`: the rest of the head-frame steps under way (insert, sample, retract) moved
//!   with the head after a stop along the current path, and joined back to the plan by a
//!   certified motion ([`MAX_SHIFT_MM`], [`MAX_TURN_DEG`]).
//!
//! A report may change the mouth's opening ([`HeadReport`]): the head is rebuilt with it
//! (`Planner::set_mouth_opening`), every decision is certified against the new solids, a
//! changed mouth is never re-anchored, and a mouth too small for the swab with the margin gets
//! no new insertion: the plan continues while it is proven, else the retreat.

mod certify;
mod decide;
mod reanchor;

pub use certify::{certify_remainder, certify_schedule, Certified, CertifyError, CertifyFailure};
pub(crate) use decide::certify_by_rows;
pub use decide::{
    loosened, Decision, Escape, HeadReport, NewPlan, Refusal, Replan, ReplanError, ReplanSettings,
    DEFAULT_HEAD_SPEED_MM_S, DEFAULT_HORIZON_S, DEFAULT_LATENCY_S, ESCAPE_FLOOR_MM, ESCAPE_SLACK_MM,
    MOUTH_OPENING_TOLERANCE_MM,
};
pub use reanchor::{in_head_frame, MAX_SHIFT_MM, MAX_TURN_DEG};
