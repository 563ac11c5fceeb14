//! Why a single-motion plan failed, in the kinds the command line reports.

use thiserror::Error;

/// Why [`super::plan_motion`] produced no motion.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PlanFailure {
    /// The request itself is wrong (dimensions, limits, a bad roadmap file): not a planning
    /// outcome.
    #[error("{0}")]
    InvalidRequest(String),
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
    #[error("{0}")]
    Internal(String),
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
