//! A closed-loop simulation of a procedure with a moving head: a controller executing the
//! current schedule at its control period (100 Hz), a camera reporting the true head at 30 Hz,
//! each report answered by [`Planner::replan`](crate::Planner::replan) one frame plus the
//! answer's time after its frame, the controller switching to each new plan. At every tick the
//! robot and what it holds are measured against the true head: the smallest clearance, the ticks
//! below the margin and below 0 outside the allowed contacts.
//!
//! - `head_motion`: the true head ([`HeadMotion`]): a smooth random walk and a few jerks;
//! - `closed_loop`: one run ([`run`], [`RunStats`], [`Outcome`]).
//!
//! The controller calls the library, not `swabplan serve` through a pipe: the decisions are the
//! same, the pipe's time is not in them (answers are modelled to take `answer_s`). In one run
//! of ten the mouth closes (by up to 10 mm); the camera reports the opening with the pose, and
//! the true head is rebuilt with it at every tick it changes. An `abort`'s retreat (or an
//! escape's) is followed to its end, each report proving what is left of it again; one that
//! runs past what its reports proved ends the run as a report with no proven answer does. When
//! a report has no
//! proven answer, the run ends there ([`Outcome::NoRetreat`], with when and why in
//! [`RunStats::no_retreat`]): what a real controller does then (stop along the path, unproven)
//! is not simulated.

mod closed_loop;
mod head_motion;

pub use closed_loop::{run, LoopError, LoopSettings, NoRetreat, Outcome, RunStats};
pub use head_motion::{HeadMotion, HeadMotionSettings, Jerk, MouthClosing};
