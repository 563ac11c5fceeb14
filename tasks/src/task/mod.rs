//! The task model: the scene's loosely read `task` list turned into typed steps with their
//! defaults.
//!
//! Step kinds and parameters (units: mm, seconds, degrees where the name ends in `_deg`):
//! - `grasp`, `retract`, `tube`, `release`, `park`: no parameters;
//! - `insert { standoff: 30 }`: how far before the mouth centre the swab tip waits on the
//!   corridor's axis before the guided insertion;
//! - `sample { regions: [posterior_wall, tonsil_left, tonsil_right], strokes: 3,
//!   stroke_length: 10, press_depth: 1 }`;
//! - `break { angle_deg: 30, direction: [x, y, z] }`: the direction (world frame) the handle is
//!   levered toward; by default the first that works of away from the robot's base, toward
//!   it, and either side, perpendicular to the tube's axis;
//! - `move { to: { angles_deg: [...], stage: mm } | { position: [x, y, z], axis: [x, y, z],
//!   axis_tol_deg: 5 } }`: a configuration, or a tool pose (world frame);
//! - `dwell { seconds }`.
//!
//! Errors name the step by its 1-based index in the list, and the field.

mod parse;

use nalgebra::{Point3, Vector3};
use thiserror::Error;

use planner::scene::TaskStep;

/// A sampling region of the head (the head model's obstacle group of the same name).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Region {
    PosteriorWall,
    TonsilLeft,
    TonsilRight,
}

impl Region {
    pub const ALL: [Region; 3] = [Region::PosteriorWall, Region::TonsilLeft, Region::TonsilRight];

    /// The head region's group name.
    pub fn name(self) -> &'static str {
        match self {
            Region::PosteriorWall => "posterior_wall",
            Region::TonsilLeft => "tonsil_left",
            Region::TonsilRight => "tonsil_right",
        }
    }

    pub fn parse(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|r| r.name() == name)
    }
}

/// Parameters of `insert`.
#[derive(Debug, Clone, PartialEq)]
pub struct InsertParams {
    /// Distance of the waiting swab tip before the mouth centre, along the corridor (mm).
    pub standoff: f64,
}

impl Default for InsertParams {
    fn default() -> Self {
        Self { standoff: 30.0 }
    }
}

/// Parameters of `sample`.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleParams {
    /// Regions in the order they are wiped.
    pub regions: Vec<Region>,
    /// Passes across each region (one pass = one stroke length).
    pub strokes: u32,
    /// Length of one pass (mm).
    pub stroke_length: f64,
    /// How deep the tip presses into the region's surface (mm).
    pub press_depth: f64,
}

impl Default for SampleParams {
    fn default() -> Self {
        Self { regions: Region::ALL.to_vec(), strokes: 3, stroke_length: 10.0, press_depth: 1.0 }
    }
}

/// Parameters of `break`.
#[derive(Debug, Clone, PartialEq)]
pub struct BreakParams {
    /// Bend at the break point (rad).
    pub angle: f64,
    /// Where the handle is levered toward (world frame); `None`: the first that works of away
    /// from the robot's base, toward it, and either side.
    pub direction: Option<Vector3<f64>>,
}

impl Default for BreakParams {
    fn default() -> Self {
        Self { angle: 30f64.to_radians(), direction: None }
    }
}

/// Target of `move`.
#[derive(Debug, Clone, PartialEq)]
pub enum MoveTarget {
    /// One angle per section (rad) and the stage position (mm; the current one when `None`).
    Angles { angles: Vec<f64>, stage: Option<f64> },
    /// The tool's origin (world, mm), optionally its z axis within a cone (rad).
    ToolPose { position: Point3<f64>, axis: Option<(Vector3<f64>, f64)> },
}

/// One typed step of the procedure.
#[derive(Debug, Clone, PartialEq)]
pub enum Step {
    Grasp,
    Insert(InsertParams),
    Sample(SampleParams),
    Retract,
    Tube,
    Break(BreakParams),
    Release,
    Park,
    Move(MoveTarget),
    Dwell { seconds: f64 },
}

impl Step {
    /// The kind as written in the scene file.
    pub fn kind(&self) -> &'static str {
        match self {
            Step::Grasp => "grasp",
            Step::Insert(_) => "insert",
            Step::Sample(_) => "sample",
            Step::Retract => "retract",
            Step::Tube => "tube",
            Step::Break(_) => "break",
            Step::Release => "release",
            Step::Park => "park",
            Step::Move(_) => "move",
            Step::Dwell { .. } => "dwell",
        }
    }
}

/// The kinds the parser knows, for error messages.
pub const KINDS: [&str; 10] =
    ["grasp", "insert", "sample", "retract", "tube", "break", "release", "park", "move", "dwell"];

/// What is wrong with a task entry. `index` is 1-based.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TaskError {
    #[error("task step {index}: unknown kind `{kind}`; expected one of {}", KINDS.join(", "))]
    UnknownKind { index: usize, kind: String },
    #[error("task step {index} (`{kind}`): unknown parameter `{field}`; expected {expected}")]
    UnknownParam { index: usize, kind: &'static str, field: String, expected: String },
    #[error("task step {index} (`{kind}`): missing parameter `{field}`")]
    MissingParam { index: usize, kind: &'static str, field: String },
    #[error("task step {index} (`{kind}`): `{field}`: {what}")]
    BadParam { index: usize, kind: &'static str, field: String, what: String },
}

/// Parses the scene's task list into typed steps (defaults filled in).
pub fn parse_task(steps: &[TaskStep]) -> Result<Vec<Step>, TaskError> {
    steps.iter().enumerate().map(|(i, s)| parse::step(i + 1, s)).collect()
}

/// Parses one entry; `index` is its 1-based position, used in errors.
pub fn parse_step(index: usize, step: &TaskStep) -> Result<Step, TaskError> {
    parse::step(index, step)
}
