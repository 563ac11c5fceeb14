//! Cable-length schedules: what the motor controller runs. A time-stamped table of the bending
//! angles, every cable's length and the stage position, written as CSV and JSON.
//!
//! Where to look:
//! - `build`: a schedule from a trajectory, resampled at the control period;
//! - `layout`: the column order shared by both file forms;
//! - `csv`: the CSV writer; [`read`]: the strict CSV reader;
//! - `json`: the JSON form;
//! - `steps`: motor steps per cable and their sign convention;
//! - `error`: what can go wrong.

mod build;
mod csv;
mod error;
mod json;
mod layout;
pub mod read;
mod steps;

pub use build::{DEFAULT_CONTROL_PERIOD, DEFAULT_PERIOD};
pub use csv::WriteOptions;
pub use error::ScheduleError;
pub use read::{parse_csv, ReadOptions, ScheduleFile};
pub use steps::MotorSteps;

use crate::sequencer::Phase;

/// One row of a schedule.
#[derive(Debug, Clone, PartialEq)]
pub struct ScheduleRow {
    /// Time from the start (s).
    pub t: f64,
    /// The phase of the procedure this row belongs to (the `step` column), when the schedule
    /// comes from the sequencer or the abort planner.
    pub step: Option<Phase>,
    /// One bending angle per section (rad).
    pub angles: Vec<f64>,
    /// One length per cable, in the robot file's cable order (mm).
    pub cables: Vec<f64>,
    /// The insertion stage position (mm), when the scene has a stage.
    pub stage: Option<f64>,
}

/// A schedule: column names and rows.
#[derive(Debug, Clone, PartialEq)]
pub struct Schedule {
    /// Cable names, in the robot file's order (the CSV's cable columns).
    pub cable_names: Vec<String>,
    /// Whether rows carry a `stage` column.
    pub has_stage: bool,
    /// Whether rows carry a `step` column (after `t`).
    pub has_step: bool,
    pub rows: Vec<ScheduleRow>,
}
