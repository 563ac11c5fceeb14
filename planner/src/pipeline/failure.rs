//! Why a single-motion plan failed, in the kinds the command line reports: [`PlanFailure`],
//! with [`RequestError`] (the request is wrong) and [`PipelineError`] (a stage after the
//! planner failed where it should not) behind its two non-planning kinds.

use std::path::PathBuf;

use kinematics::{KinematicsError, ModelError};
use thiserror::Error;

use crate::collision::CollisionError;
use crate::sampling::{PlanError, RoadmapError};
use crate::smoothing::SmoothingError;
use crate::timing::TimingError;

/// Why [`super::plan_motion`] produced no motion.
#[derive(Debug, Error)]
pub enum PlanFailure {
    /// The request itself is wrong (dimensions, limits, a bad roadmap file): not a planning
    /// outcome.
    #[error(transparent)]
    InvalidRequest(#[from] RequestError),
    /// The start keeps no margin.
    #[error("the start configuration is in collision or inside the margin{}", with_pair(.pair, *.clearance))]
    StartInCollision { pair: Option<[String; 2]>, clearance: f64 },
    /// Every goal candidate keeps no margin.
    #[error("{candidates} goal configuration(s), none clear of the margin; the best{}", with_pair(.pair, *.clearance))]
    GoalInCollision { candidates: usize, pair: Option<[String; 2]>, clearance: f64 },
    /// No configuration reaches the goal (or has the start's cable lengths).
    #[error("{what}; the closest found is {distance:.3} mm away")]
    Unreachable { what: String, distance: f64 },
    /// The iteration limit came first.
    #[error(
        "no path found in {iterations} iterations; the closest state reached is {closest:.3} mm (metric) from a goal"
    )]
    NoPath { iterations: usize, closest: f64 },
    /// The time limit came first.
    #[error("time limit of {limit_ms} ms reached after {iterations} iterations; the closest state reached is {closest:.3} mm (metric) from a goal")]
    TimeLimit { iterations: usize, closest: f64, limit_ms: u128 },
    /// A later stage failed where it should not (time scaling, the final certified check, a
    /// roadmap that cannot be saved).
    #[error(transparent)]
    Internal(#[from] PipelineError),
}

/// Why a motion request is wrong.
#[derive(Debug, Error)]
pub enum RequestError {
    /// A configuration (`what`: `start` or `goal`) with the wrong number of values.
    #[error(
        "{what}: expected {dof} angles{}, got {found} values",
        if *.with_stage { format!(" (or {} with the stage position)", dof + 1) } else { String::new() }
    )]
    AngleCount { what: &'static str, dof: usize, with_stage: bool, found: usize },
    /// A configuration the collision model refuses (angles beyond their limits, the stage
    /// beyond its travel).
    #[error("{what}: {source}")]
    State {
        what: &'static str,
        #[source]
        source: CollisionError,
    },
    /// Start cable lengths the inverse cable map cannot read (wrong count, not finite).
    #[error("start cable lengths: {0}")]
    StartCables(#[source] KinematicsError),
    /// The start is outside the planning space's bounds.
    #[error("start: outside the limits")]
    StartOutsideLimits,
    /// A swab-tip goal for a robot without a tool to hold the swab.
    #[error("swab tip goal: the robot defines no tool to hold the swab")]
    NoTool,
    /// The robot with its tool moved to the swab's tip end is not a valid robot.
    #[error("swab tip goal: {0}")]
    SwabTipRobot(#[source] ModelError),
    /// A tool goal's position tolerance that is not a positive number of mm.
    #[error("tool goal: the position tolerance must be a positive number of mm")]
    PositionTolerance,
    /// A tool goal's axis tolerance that is not an angle ≥ 0.
    #[error("tool goal: the axis tolerance must be an angle ≥ 0")]
    AxisTolerance,
    /// The inverse kinematics refused the tool goal (other than "out of reach").
    #[error("tool goal: {0}")]
    ToolGoal(#[source] KinematicsError),
    /// The sampling planner refused the query (its settings or dimensions).
    #[error("{0}")]
    Query(#[source] PlanError),
    /// The roadmap file cannot be read.
    #[error("{}: {source}", .path.display())]
    Roadmap {
        path: PathBuf,
        #[source]
        source: RoadmapError,
    },
}

/// A stage after the sampling planner failed where it should not.
#[derive(Debug, Error)]
pub enum PipelineError {
    /// The smoothing of a proven path.
    #[error("smoothing: {0}")]
    Smoothing(#[source] SmoothingError),
    /// The time scaling of the smoothed path (or its limits).
    #[error("time scaling: {0}")]
    TimeScaling(#[source] TimingError),
    /// The swab tip's travel along the trajectory.
    #[error("tip travel: {0}")]
    TipTravel(#[source] KinematicsError),
    /// The sampling planner rejected a start or goal that the pipeline had checked.
    #[error("the sampling planner rejected an endpoint the pipeline accepted: {0}")]
    Endpoint(#[source] PlanError),
    /// The roadmap cannot be saved.
    #[error("saving the roadmap {}: {source}", .path.display())]
    RoadmapSave {
        path: PathBuf,
        #[source]
        source: RoadmapError,
    },
    /// The one sample of a trajectory at rest is outside the planning space.
    #[error("sample 0 is out of limits")]
    SampleOutOfLimits,
    /// A sample of the trajectory is outside the planning space.
    #[error("trajectory sample {segment} or {} is outside the limits", segment + 1)]
    SegmentOutOfLimits { segment: usize },
    /// A vertex of the smoothed path is outside the planning space.
    #[error("smoothed path vertex {piece} or {} is outside the limits", piece + 1)]
    PieceOutOfLimits { piece: usize },
    /// A straight piece of the smoothed path fails the final certified motion check.
    #[error("smoothed path piece {piece} fails the certified motion check")]
    PieceNotCertified { piece: usize },
    /// A trajectory sample on no piece of the smoothed path (the time scaling left the path).
    #[error("trajectory sample {sample} lies on no piece of the smoothed path")]
    SampleOffPath { sample: usize },
    /// A segment between two samples (cutting a corner of the path) fails the final certified
    /// motion check.
    #[error("trajectory segment {segment} (t = {t:.3} s) fails the certified motion check")]
    NotCertified { segment: usize, t: f64 },
    /// An invariant of the caller's that did not hold (which one).
    #[error("{0}")]
    Invariant(&'static str),
}

fn with_pair(pair: &Option<[String; 2]>, clearance: f64) -> String {
    match pair {
        Some([a, b]) => format!(": {a} against {b}, clearance {clearance:.3} mm"),
        None => format!(": clearance {clearance:.3} mm"),
    }
}

impl PlanFailure {
    /// The kind as the command line prints it (`invalid_request` and `internal` are not
    /// planning outcomes: the command line reports them as errors).
    pub fn kind(&self) -> &'static str {
        match self {
            PlanFailure::InvalidRequest(_) => "invalid_request",
            PlanFailure::StartInCollision { .. } => "start_in_collision",
            PlanFailure::GoalInCollision { .. } => "goal_in_collision",
            PlanFailure::Unreachable { .. } => "unreachable",
            PlanFailure::NoPath { .. } => "no_path",
            PlanFailure::TimeLimit { .. } => "time_limit",
            PlanFailure::Internal(_) => "internal",
        }
    }

    /// Whether this is an answer "there is no such motion" (as opposed to a bad request or an
    /// internal failure).
    pub fn is_no_solution(&self) -> bool {
        !matches!(self, PlanFailure::InvalidRequest(_) | PlanFailure::Internal(_))
    }
}
