//! One module per command.

pub mod abort;
pub mod bench;
pub mod cables;
pub mod check;
pub mod clearance;
pub mod dry_run;
pub mod fk;
pub mod ik;
pub mod place;
pub mod plan;
pub mod replan;
pub mod run;
pub mod scene;
pub mod schema;
pub mod serve;
pub mod suite;
pub mod sweep;
pub mod sweep_merge;
pub mod validate;
pub mod workspace;

use std::path::Path;

use anyhow::Result;
use kinematics::Robot;

/// Loads the robot file named by `--robot`.
pub fn load_robot(path: &Path) -> Result<Robot> {
    Ok(kinematics::load_robot(path)?)
}
