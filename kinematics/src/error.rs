//! Typed errors of the kinematics crate.

use thiserror::Error;

/// A robot model that breaks an invariant (indices are 1-based, as in the robot file).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ModelError {
    #[error("the robot has no sections")]
    NoSections,
    #[error("section {index}: {what}")]
    Section { index: usize, what: String },
    #[error("cable {index} ({name}): {what}")]
    Cable { index: usize, name: String, what: String },
}

/// A query the model cannot answer (indices are 1-based).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum KinematicsError {
    #[error("expected {expected} angles (one per section), got {got}")]
    AngleCount { expected: usize, got: usize },
    #[error("angle {index} is not a finite number")]
    NotFinite { index: usize },
    #[error("angle {index} is {angle_deg:.4}°, beyond its limit of ±{limit_deg:.4}°")]
    BeyondLimit { index: usize, angle_deg: f64, limit_deg: f64 },
    #[error("expected {expected} cable lengths (one per cable, in the robot file's order), got {got}")]
    CableCount { expected: usize, got: usize },
    #[error("cable length {index} is not a finite positive number of mm")]
    BadCableLength { index: usize },
    #[error(
        "inconsistent cable lengths: cable {cable} is {excess:+.4} mm off the best fit of section \
         {section} ({state}), more than the tolerance of {tolerance} mm"
    )]
    InconsistentCables { cable: String, section: usize, excess: f64, tolerance: f64, state: &'static str },
    #[error(
        "the cable lengths ask for section {section} to bend {angle_deg:.3}°, beyond its limit of \
         ±{limit_deg:.3}°"
    )]
    CablesBeyondLimit { section: usize, angle_deg: f64, limit_deg: f64 },
    #[error("the robot defines no tool (tip_from_tool)")]
    NoTool,
    #[error("unreachable: {what}; the closest reachable point found is {distance:.4} mm away")]
    Unreachable { what: String, distance: f64, best_angles: Vec<f64> },
    #[error("invalid target: {0}")]
    InvalidTarget(String),
    #[error("invalid solver options: {0}")]
    InvalidOptions(String),
}
