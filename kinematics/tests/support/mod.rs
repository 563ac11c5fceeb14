//! Shared by the kinematics integration tests (`mod support;`): the shipped robot files.
#![allow(dead_code)]

use std::path::PathBuf;

use kinematics::Robot;

pub fn robot_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenes/robots").join(name)
}

pub fn series_unit() -> Robot {
    kinematics::load_robot(&robot_path("series-unit.yaml")).expect("series-unit.yaml loads")
}

pub fn cruciform() -> Robot {
    kinematics::load_robot(&robot_path("cruciform.yaml")).expect("cruciform.yaml loads")
}

/// `n` evenly spaced angles over [−limit, limit] (rad).
pub fn grid(limit: f64, n: usize) -> Vec<f64> {
    (0..n).map(|k| -limit + 2.0 * limit * k as f64 / (n - 1) as f64).collect()
}
