//! Kinematics of the cable-driven cruciform continuum robot (constant-curvature sections).
//!
//! Where to look:
//! - [`robot`]: the robot model (sections, cables, tool) and its invariants;
//! - [`robot_file`]: the YAML robot description and its error messages;
//! - [`section`]: one bending section, the small-angle-safe arc formulas;
//! - [`forward`]: forward kinematics, backbone points and the tip Jacobian;
//! - [`cable_map`]: cable lengths from angles, their Jacobian, and angles back from lengths.
//!
//! Units: millimetres and radians. Frames are named by what they map (`base_from_tip`).

pub mod cable_map;
pub mod error;
pub mod file_error;
mod file_schema;
pub mod file_values;
pub mod forward;
pub mod inverse;
pub mod pose;
pub mod robot;
pub mod robot_file;
pub mod section;
pub mod small_angle;
pub mod temp_files;
pub mod workspace;
pub mod workspace_plot;
pub mod yaml_locate;

pub use error::{KinematicsError, ModelError};
pub use file_error::FileError;
pub use robot::{Cable, CableDrive, Robot, Section};
pub use robot_file::{load_robot, parse_robot};
