//! Placing the platform for the patient: the search `swabplan place` runs.
//!
//! - [`aim`]: the candidates, in closed form: the yaw and tilt that point the placed stage
//!   along the head's corridor (mouth centre and corridor direction), the translation that puts
//!   the mouth on the stage's line at the layout's depth, fractions 0, 1/4, 1/2, 3/4, 1 of that
//!   aim, each with offsets of 0, −25 and +25 mm along the line; and the aim with the robot
//!   bent ([`aim::BENDS_DEG`]: the swab's axis turned by the bend, the platform turning the
//!   rest, the translation putting the bent swab's tip on the pre-insertion pose); each clamped
//!   to the scene's ranges (the clamps recorded: what limited the search);
//! - [`search`]: [`place`]: the recorded placement (`platform.applied`) or else the nominal one
//!   first, then the others by weighted travel (L1: |x| + |y| + |height| + 5 mm/deg ·
//!   (|yaw| + |tilt|)); each is refused when a riding solid comes within the scene's margin of
//!   a room or patient solid, else the whole task is planned; the first that plans and
//!   certifies wins: the least weighted travel among the candidates that plan (after the
//!   recorded or nominal one, which wins whenever it plans). One `Planner`, re-posed between
//!   candidates, never rebuilt;
//! - [`placed_file`]: the scene file `place --out` writes (`platform.applied` set, relative paths
//!   rewritten); candidates sit on its 1e-4 mm / 1e-4 deg grid so it reads back exactly.

pub mod aim;
pub mod placed_file;
pub mod search;

pub use aim::{bent_candidates, candidates, closed_form_aim, corridor_translation, Candidate, Limit, Origin};
pub use placed_file::{placed_scene_text, HeadText, PlacedFileError};
pub use search::{place, Outcome, Placed, PlacementError, Tried};
