//! The task sequencer: the steps of `tasks::steps` joined into one timed procedure.
//!
//! Where to look:
//! - `sequence`: each step from the end of the one before: the free motion to its entry
//!   (`planner::pipeline`), then its guided segments, time-scaled;
//! - `phase`: [`Phase`], the schedule's step name of a motion;
//! - `event`: [`Event`] and [`EventKind`], set by the motion that causes them;
//! - `assembly`: [`assemble`], timed motions joined into one trajectory and schedule (used by
//!   the procedure and the abort planner);
//! - `procedure`: the whole procedure as one trajectory and schedule, with its events;
//! - `durations`: where its time goes, per step, motion and cause ([`step_durations`]);
//! - `report`: the dry-run report per step, and its clearance part alone ([`step_clearances`]).

mod assembly;
mod durations;
mod event;
mod phase;
mod procedure;
mod report;
pub(crate) mod sequence;

pub use assembly::{assemble, Assembly, AssemblyError};
pub use durations::{step_durations, DurationError, MotionDuration, StepDuration};
pub use event::{Event, EventKind};
pub use phase::{Phase, UnknownPhase};
pub(crate) use procedure::{join_steps, plan_procedure, plan_remainder};
pub use procedure::{Procedure, ProcedureFailure, Span};
pub use report::{
    add_retreats, step_clearances, step_reports, RetreatReport, StepClearance, StepReport, RETREAT_SAMPLES,
};
pub(crate) use sequence::SequenceStart;
pub use sequence::{
    Piece, SegmentTimingError, SequenceError, SequenceInternal, SequenceOptions, Sequenced, StepMotion,
};
