//! Errors of building, writing and reading schedules.

use std::path::PathBuf;

use planner::timing::TimingError;
use thiserror::Error;

/// Why a schedule could not be built, written or read.
#[derive(Debug, Error)]
pub enum ScheduleError {
    /// The trajectory could not be resampled (bad period, say).
    #[error("cannot resample the trajectory: {0}")]
    Resample(#[from] TimingError),
    #[error(
        "trajectory sample {index} has {got} coordinates, expected {expected} (the angles, then the stage if any)"
    )]
    Dimension { index: usize, expected: usize, got: usize },
    #[error("the trajectory has no samples")]
    Empty,
    #[error("row {row} (t = {t} s) has a non-finite value in {column}")]
    NonFinite { row: usize, t: f64, column: String },
    #[error("row {row}: {what}")]
    BadRow { row: usize, what: String },
    /// Motor steps need every cable's spool radius and steps per revolution.
    #[error("cable {cable} has no {what} in the robot file, so its motor steps are unknown")]
    NoSteps { cable: String, what: &'static str },
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A problem in a schedule file, located as `FILE:LINE:COLUMN: what was expected`.
    #[error("{}:{line}:{column}: {what}", path.display())]
    Parse { path: PathBuf, line: usize, column: usize, what: String },
    #[error("cannot encode the schedule as JSON: {0}")]
    Json(#[from] serde_json::Error),
    /// The cable map refused a configuration (the dimensions were checked first: a broken
    /// invariant).
    #[error(transparent)]
    Kinematics(#[from] kinematics::KinematicsError),
}
