//! The throat-swab procedure: task, steps, sequencer, schedules, and what is made of them.
//!
//! Start at [`Planner`]: built once from a scene (`Planner::load("scenes/clinic.yaml")`), it
//! plans the whole procedure ([`Planner::plan`]) and retreats ([`Planner::abort`]), and moves
//! the head and the platform without rebuilding its collision world. `examples/plan_clinic.rs`
//! plans the clinic scene and writes its schedule the way a controller would.
//!
//! Where to look:
//! - `planner`: the [`Planner`] entry point and its rig poses;
//! - [`placement`]: the search for a placement of the platform for the patient (`place`);
//! - [`steps`]: **a step of the procedure** (grasp, insert, sample, break...), one file each;
//! - [`guided`]: guided, certified segments within a step (inverse kinematics along a line);
//! - [`sequencer`]: the steps joined into one timed [`Procedure`], and the dry-run reports;
//! - [`abort`]: the certified retreat from any moment of a schedule;
//! - [`hold`]: a hold (the abort's stop) and its resumption along the same path;
//! - [`replan`]: re-planning for a moved head (so far: whether the plan is still certified);
//! - [`schedule`]: the **cable-length schedule** (rows, CSV/JSON, motor steps, reading back);
//! - [`contacts`]: the planned contact per tick (press, expected force, abort force: contacts.csv);
//! - [`validate`]: the independent schedule validator;
//! - [`mcap_export`]: the Foxglove recording; [`plot`]: the schedule's SVG;
//! - [`sweep`]: patient-variation sweeps; [`regression`]: the regression suite and golden files.
//!
//! Cable lengths themselves come from `kinematics::cable_map`; collisions from
//! `planner::collision`.
//!
//! A module in `code` rather than a link is private: its public types are re-exported where
//! the list names them.

pub mod abort;
pub mod contacts;
pub mod guided;
pub mod hold;
pub mod mcap_export;
pub mod placement;
mod planner;
pub mod plot;
pub mod regression;
pub mod replan;
pub mod schedule;
pub mod sequencer;
pub mod simulate;
pub mod steps;
pub mod sweep;
pub mod validate;

/// The version of every JSON object the program prints or writes (`schema_version`): bumped by
/// a renamed or removed key, or a changed meaning or unit; an added key does not bump it (see
/// README.md). 2: `path_length` became `displacement_bound_mm`.
pub const SCHEMA_VERSION: u32 = 2;

pub use self::planner::{MouthFit, Planner, PlannerError, StepProgress};
pub use abort::{AbortError, Retreat};
pub use schedule::{Schedule, ScheduleRow};
pub use sequencer::{Procedure, ProcedureFailure, SequenceError, SequenceOptions};
pub use steps::FailureKind;
