//! The task model: the scene's `task` list ([`entry::TaskStep`], a `kind` and its parameters as
//! written) turned into typed [`Step`]s with their defaults when the scene is loaded, every
//! error located at its entry's field (`task[2].strokes`).
//!
//! Where to look: `entry`: one entry as written, and its JSON Schema; `parse`: reading an
//! entry's parameters; [`StepKind`], [`Step`], the parameter types and [`Region`] here.
//!
//! Step kinds and parameters (units: mm, seconds, degrees where the name ends in `_deg`):
//! - `grasp`, `retract`, `tube`, `release`, `park`: no parameters;
//! - `insert { standoff: 30 }`: how far before the mouth centre the swab tip waits on the
//!   corridor's axis before the guided insertion;
//! - `sample { regions: [posterior_wall, tonsil_left, tonsil_right], strokes: 3,
//!   stroke_length: 10, press_depth: 1, min_stroke_length: 6, abort_force_n: 1.4 }` (where a
//!   full stroke does not fit, it shortens down to `min_stroke_length`; `tasks::steps::stroke`);
//!   `press_force_n` (N) instead of `press_depth`: the press as a target force;
//! - `break { angle_deg: 30, direction: [x, y, z] }`: the direction (world frame) the handle is
//!   levered toward; by default the first that works of away from the robot's base, toward
//!   it, and either side, perpendicular to the tube's axis;
//! - `move { to: { angles_deg: [...], stage: mm } | { position: [x, y, z], axis: [x, y, z],
//!   axis_tol_deg: 5 } }`: a configuration, or a tool pose (world frame);
//! - `dwell { seconds }`.
//!
//! Errors name the entry by its 0-based index in the list, as every list field of a scene file
//! does (`task[0]` is the first step), and the field.

mod entry;
mod parse;

use std::fmt;
use std::str::FromStr;

use nalgebra::{Point3, Vector3};
use thiserror::Error;

pub use entry::TaskStep;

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

    /// The head groups the swab tip may touch while it wipes this region: the region, and for a
    /// tonsil its palatoglossal arch, the anterior pillar in front of it (the procedure wipes
    /// "both tonsil/pillar areas"; the head model has no posterior pillar of its own, it is part
    /// of `posterior_wall`). The plan presses only the region's target; the pillar is allowed
    /// the same press so that a head moving the pillar onto the wiping tip is a contact with the
    /// area being sampled, bounded by the force limit, not a collision.
    pub fn wiped_groups(self) -> &'static [&'static str] {
        match self {
            Region::PosteriorWall => &["posterior_wall"],
            Region::TonsilLeft => &["tonsil_left", "palatoglossal_arch_left"],
            Region::TonsilRight => &["tonsil_right", "palatoglossal_arch_right"],
        }
    }
}

impl fmt::Display for Region {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// What a step does: the `kind` of a task entry.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum StepKind {
    Grasp,
    Insert,
    Sample,
    Retract,
    Tube,
    Break,
    Release,
    Park,
    Move,
    Dwell,
}

impl StepKind {
    pub const ALL: [StepKind; 10] = [
        StepKind::Grasp,
        StepKind::Insert,
        StepKind::Sample,
        StepKind::Retract,
        StepKind::Tube,
        StepKind::Break,
        StepKind::Release,
        StepKind::Park,
        StepKind::Move,
        StepKind::Dwell,
    ];

    /// The kind as written in the scene file.
    pub fn name(self) -> &'static str {
        match self {
            StepKind::Grasp => "grasp",
            StepKind::Insert => "insert",
            StepKind::Sample => "sample",
            StepKind::Retract => "retract",
            StepKind::Tube => "tube",
            StepKind::Break => "break",
            StepKind::Release => "release",
            StepKind::Park => "park",
            StepKind::Move => "move",
            StepKind::Dwell => "dwell",
        }
    }

    pub fn parse(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }
}

impl fmt::Display for StepKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A name that is not a step kind.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("unknown step kind `{name}`; expected one of {}", KINDS.join(", "), name = .0)]
pub struct UnknownKind(pub String);

impl FromStr for StepKind {
    type Err = UnknownKind;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::parse(s).ok_or_else(|| UnknownKind(s.to_string()))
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
    /// How deep the tip presses into the region's surface (mm); not used when `press_force_n`
    /// is given.
    pub press_depth: f64,
    /// The press given as a target force instead (N): the depth at each region is this force
    /// over the region's stiffness ([`SampleParams::press_depth_in`]).
    pub press_force_n: Option<f64>,
    /// The force a controller watching contact force aborts at (N); every planned contact
    /// tick's expected force must be below it. At most [`MAX_ABORT_FORCE_N`].
    pub abort_force_n: f64,
    /// The shortest pass a region may be wiped with where a full one does not fit (mm), at most
    /// `stroke_length`.
    pub min_stroke_length: f64,
}

/// The default and largest `abort_force_n` (N): domain.md's highest tolerated throat-swab force,
/// 2.4 ± 1.0 N, at the lower end of its spread, so it stays below what every volunteer within
/// one deviation tolerated.
pub const MAX_ABORT_FORCE_N: f64 = 1.4;

/// The default `min_stroke_length` (mm), or `stroke_length` when that is shorter.
pub const DEFAULT_MIN_STROKE_LENGTH: f64 = 6.0;

impl Default for SampleParams {
    fn default() -> Self {
        Self {
            regions: Region::ALL.to_vec(),
            strokes: 3,
            stroke_length: 10.0,
            press_depth: 1.0,
            press_force_n: None,
            abort_force_n: MAX_ABORT_FORCE_N,
            min_stroke_length: DEFAULT_MIN_STROKE_LENGTH,
        }
    }
}

impl SampleParams {
    /// The press depth (mm) at a region of stiffness `stiffness_n_per_mm`: `press_depth`, or
    /// the target force over the stiffness when the press is given as a force.
    pub fn press_depth_in(&self, stiffness_n_per_mm: f64) -> f64 {
        match self.press_force_n {
            Some(f) => f / stiffness_n_per_mm,
            None => self.press_depth,
        }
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
    pub fn kind(&self) -> StepKind {
        match self {
            Step::Grasp => StepKind::Grasp,
            Step::Insert(_) => StepKind::Insert,
            Step::Sample(_) => StepKind::Sample,
            Step::Retract => StepKind::Retract,
            Step::Tube => StepKind::Tube,
            Step::Break(_) => StepKind::Break,
            Step::Release => StepKind::Release,
            Step::Park => StepKind::Park,
            Step::Move(_) => StepKind::Move,
            Step::Dwell { .. } => StepKind::Dwell,
        }
    }
}

/// The kinds the parser knows, for error messages.
pub const KINDS: [&str; 10] =
    ["grasp", "insert", "sample", "retract", "tube", "break", "release", "park", "move", "dwell"];

/// What is wrong with a task entry. `index` is 0-based; `field` is relative to the entry
/// (`kind`, `strokes`, `regions[1]`, `to.position`).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TaskError {
    #[error("task[{index}].kind: unknown kind `{kind}`; expected one of {}", KINDS.join(", "))]
    UnknownKind { index: usize, kind: String },
    #[error("task[{index}].{field}: unknown parameter of `{kind}`; expected {expected}")]
    UnknownParam { index: usize, kind: StepKind, field: String, expected: String },
    #[error("task[{index}].{field}: missing parameter of `{kind}`")]
    MissingParam { index: usize, kind: StepKind, field: String },
    #[error("task[{index}].{field}: {what}")]
    BadParam { index: usize, kind: StepKind, field: String, what: String },
}

impl TaskError {
    /// The field's path in the scene file (`task[2].strokes`).
    pub fn path(&self) -> String {
        match self {
            TaskError::UnknownKind { index, .. } => format!("task[{index}].kind"),
            TaskError::UnknownParam { index, field, .. }
            | TaskError::MissingParam { index, field, .. }
            | TaskError::BadParam { index, field, .. } => format!("task[{index}].{field}"),
        }
    }

    /// What was expected, without the path.
    pub fn message(&self) -> String {
        let full = self.to_string();
        let path = self.path();
        full.strip_prefix(&path).and_then(|m| m.strip_prefix(": ")).map_or(full.clone(), str::to_string)
    }

    /// Whether the error is about the key itself (an unknown parameter), not its value.
    pub fn at_key(&self) -> bool {
        matches!(self, TaskError::UnknownParam { .. })
    }
}

/// Parses the scene's task list into typed steps (defaults filled in).
pub fn parse_task(steps: &[TaskStep]) -> Result<Vec<Step>, TaskError> {
    steps.iter().enumerate().map(|(i, s)| parse::step(i, s)).collect()
}
