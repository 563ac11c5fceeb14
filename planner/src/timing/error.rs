//! Errors of time scaling.

use thiserror::Error;

/// Why a path could not be time-scaled.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum TimingError {
    #[error("the path has no configurations")]
    EmptyPath,
    #[error("configuration {index} has {got} coordinates, expected {expected} (angles, then the stage if any)")]
    Dimension { index: usize, expected: usize, got: usize },
    #[error("configuration {index} has a non-finite coordinate")]
    NonFinite { index: usize },
    #[error("cable {cable} has no drive limits in the robot model")]
    NoDrive { cable: String },
    #[error("bad limit: {0}")]
    BadLimit(String),
    #[error("bad timing settings: {0}")]
    BadSettings(String),
    #[error("bad trajectory: {0}")]
    BadTrajectory(String),
    #[error("the path speed is zero at grid node {node} and the next one: the limits allow no motion there")]
    Stalled { node: usize },
    /// A moving start (metric mm/s along the path) faster than the path lets come to rest.
    #[error("the path is too short to come to rest from {speed:.3} mm/s within the limits (at most {max:.3} mm/s)")]
    CannotStop { speed: f64, max: f64 },
    /// The time scaling's duration (s) beyond [`super::TimingSettings::max_duration`].
    #[error("the timed motion would last {duration:.3e} s, more than the {max} s allowed")]
    TooLong { duration: f64, max: f64 },
    #[error("the sampled trajectory still exceeds a limit by a factor {ratio:.4} after every repair")]
    LimitsNotMet { ratio: f64 },
    /// The robot model refused a configuration (after [`TimingError::Dimension`] was checked, a
    /// broken invariant).
    #[error(transparent)]
    Kinematics(#[from] kinematics::KinematicsError),
}
