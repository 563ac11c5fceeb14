//! Kinematics of the cable-driven cruciform continuum robot (constant-curvature sections).
//!
//! - `robot`: the robot model ([`Robot`], [`Section`], [`Cable`], [`CableDrive`]) and its
//!   invariants;
//! - [`robot_file`]: the YAML robot description ([`load_robot`], [`parse_robot`]) and its error
//!   messages (the file plumbing is in the `files` crate);
//! - [`section`]: one bending section, the small-angle-safe arc formulas;
//! - [`forward`]: forward kinematics, backbone points, the tip Jacobian and the lever arms;
//! - [`cable_map`]: cable lengths from angles, their Jacobian, and angles back from lengths;
//! - [`inverse`]: inverse kinematics (tip or tool position, optional axis cone);
//! - [`travel`]: the length of the curve a point traces along a configuration path;
//! - [`workspace`]: exact reachable bounds, cable-length ranges and point clouds (the CSV and
//!   SVG output is the program's);
//! - `error`: [`KinematicsError`] (queries) and [`ModelError`] (robot invariants);
//! - `small_angle` (private): sin(x)/x and (1 − cos x)/x, exact and smooth through zero.
//!
//! Units: millimetres and radians. Frames are named by what they map (`base_from_tip`).
//!
//! A module in `code` rather than a link is private: its public types are re-exported where
//! the list names them.

pub mod cable_map;
mod error;
pub mod forward;
pub mod inverse;
mod robot;
pub mod robot_file;
pub mod section;
pub(crate) mod small_angle;
pub mod travel;
pub mod workspace;

pub use error::{KinematicsError, ModelError};
pub use robot::{Cable, CableDrive, Robot, Section};
pub use robot_file::{load_robot, parse_robot};
pub use workspace::{WorkspaceBounds, WorkspaceError, WorkspacePoint};
