//! The task sequencer: the steps of `tasks::steps` joined into one timed procedure.
//!
//! Where to look:
//! - [`mod@sequence`]: each step from the end of the one before: the free motion to its entry
//!   (`planner::pipeline`), then its guided segments, time-scaled;
//! - [`procedure`]: the whole procedure as one trajectory and schedule, with its events;
//! - [`report`]: the dry-run report per step.

pub mod procedure;
pub mod report;
pub mod sequence;

pub use procedure::{plan_procedure, Procedure, ProcedureFailure};
pub use report::{add_retreats, step_reports, RetreatReport, StepReport};
pub use sequence::{sequence, Piece, SequenceError, SequenceOptions, Sequenced, StepMotion};
