//! What a planning query asks for (start, goals, limits) and what it returns (a raw path with
//! statistics, or a typed failure).

use std::time::{Duration, Instant};

use thiserror::Error;

use crate::space::{Config, PlanningSpace};

/// Where a path may end: one configuration, or several (e.g. the inverse-kinematics solutions of
/// a tool-pose region). A path to any one of them answers the query.
#[derive(Debug, Clone, PartialEq)]
pub struct Goal {
    configs: Vec<Config>,
}

impl Goal {
    /// A single goal configuration.
    pub fn config(q: Config) -> Self {
        Self { configs: vec![q] }
    }

    /// A set of goal configurations; the planner connects to any of them.
    pub fn any_of(configs: Vec<Config>) -> Self {
        Self { configs }
    }

    /// The goal configurations, in the caller's order (a plan names its goal by index here).
    pub fn configs(&self) -> &[Config] {
        &self.configs
    }
}

impl From<Config> for Goal {
    fn from(q: Config) -> Self {
        Self::config(q)
    }
}

/// Budget of one query. Every run stops at `max_iterations`; `time_limit`, if set, may cut it
/// shorter (the only way wall-clock time can influence a result).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Maximum number of planner iterations (samples for the trees, search rounds for the PRM).
    pub max_iterations: usize,
    /// Optional wall-clock limit, measured from the start of the query.
    pub time_limit: Option<Duration>,
}

impl Default for Limits {
    fn default() -> Self {
        Self { max_iterations: 10_000, time_limit: None }
    }
}

impl Limits {
    /// An iteration limit without a time limit.
    pub fn iterations(max_iterations: usize) -> Self {
        Self { max_iterations, time_limit: None }
    }

    /// The same limits with a time limit.
    pub fn with_time_limit(self, limit: Duration) -> Self {
        Self { time_limit: Some(limit), ..self }
    }
}

/// A planning query: from `start` to any of `goal`, within `limits`.
#[derive(Debug, Clone, PartialEq)]
pub struct Query {
    /// Start configuration.
    pub start: Config,
    /// Goal configuration(s).
    pub goal: Goal,
    /// Iteration and time limits.
    pub limits: Limits,
}

impl Query {
    /// A query with the default limits.
    pub fn new(start: Config, goal: impl Into<Goal>) -> Self {
        Self { start, goal: goal.into(), limits: Limits::default() }
    }

    /// The same query with other limits.
    pub fn with_limits(self, limits: Limits) -> Self {
        Self { limits, ..self }
    }
}

/// Why a query failed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PlanError {
    /// The start configuration is outside the bounds or violates the clearance margin.
    #[error("the start configuration is invalid{}", reason_suffix(.reason))]
    StartInvalid {
        /// What is wrong, if known (e.g. the names of colliding parts, filled in by the caller).
        reason: Option<String>,
    },
    /// Every goal configuration is outside the bounds or violates the clearance margin.
    #[error("no goal configuration is valid{}", reason_suffix(.reason))]
    GoalInvalid {
        /// What is wrong, if known.
        reason: Option<String>,
    },
    /// The iteration limit was reached without a path.
    #[error("no path found in {iterations} iterations (closest reached state is {closest:.3} from the goal)")]
    NoPath {
        /// Iterations run.
        iterations: usize,
        /// Distance (in the space's metric) from the nearest goal to the closest state reached from the start.
        closest: f64,
    },
    /// The time limit was reached without a path.
    #[error("time limit reached after {iterations} iterations without a path (closest reached state is {closest:.3} from the goal)")]
    TimeLimit {
        /// Iterations run.
        iterations: usize,
        /// Distance (in the space's metric) from the nearest goal to the closest state reached from the start.
        closest: f64,
    },
    /// The query does not fit the space (wrong dimension, no goal, non-finite numbers).
    #[error("bad query: {0}")]
    BadQuery(String),
}

fn reason_suffix(reason: &Option<String>) -> String {
    reason.as_ref().map(|r| format!(": {r}")).unwrap_or_default()
}

impl PlanError {
    /// Attaches a reason (e.g. the colliding parts) to a `StartInvalid` or `GoalInvalid` error;
    /// other errors are returned unchanged.
    pub fn with_reason(self, why: impl Into<String>) -> Self {
        match self {
            PlanError::StartInvalid { .. } => PlanError::StartInvalid { reason: Some(why.into()) },
            PlanError::GoalInvalid { .. } => PlanError::GoalInvalid { reason: Some(why.into()) },
            other => other,
        }
    }
}

/// Work done by a query.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PlanStats {
    /// Iterations run.
    pub iterations: usize,
    /// Nodes in the tree(s) or roadmap at the end.
    pub nodes: usize,
    /// State checks (`is_valid` and `free_radius` calls).
    pub validity_checks: usize,
    /// Segment checks (`motion_is_valid` calls).
    pub motion_checks: usize,
    /// Whether the time limit cut the run short (an anytime planner still returns its best path).
    pub time_limited: bool,
    /// Wall-clock time of the query.
    pub elapsed: Duration,
}

/// A found path: raw (not shortcut), every consecutive pair checked by `motion_is_valid`.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// Waypoints from the start to the reached goal, both included.
    pub path: Vec<Config>,
    /// Index of the reached goal in [`Goal::configs`].
    pub goal_index: usize,
    /// Length of the path in the space's metric.
    pub length: f64,
    /// Cost under the planner's cost function (equals `length` unless a clearance term is used).
    pub cost: f64,
    /// Work done.
    pub stats: PlanStats,
    /// For an anytime planner, `(iteration, cost)` each time the best path improved (the last
    /// entry is `cost`); empty for the others.
    pub improvements: Vec<(usize, f64)>,
}

/// Length of a polyline in the space's metric.
pub fn path_length(space: &PlanningSpace, path: &[Config]) -> f64 {
    path.windows(2).map(|w| space.distance(&w[0], &w[1])).sum()
}

/// The checks common to every planner: dimensions and finiteness of the query.
pub(crate) fn check_query(space: &PlanningSpace, query: &Query) -> Result<(), PlanError> {
    let dim = space.dim();
    if space.upper.len() != dim || space.weights.len() != dim {
        return Err(PlanError::BadQuery("the space's lower, upper and weights differ in length".into()));
    }
    let finite = |q: &[f64]| q.iter().all(|v| v.is_finite());
    if query.start.len() != dim || !finite(&query.start) {
        return Err(PlanError::BadQuery(format!("the start must have {dim} finite coordinates")));
    }
    if query.goal.configs.is_empty() {
        return Err(PlanError::BadQuery("the goal set is empty".into()));
    }
    if let Some(i) = query.goal.configs.iter().position(|g| g.len() != dim || !finite(g)) {
        return Err(PlanError::BadQuery(format!("goal {i} must have {dim} finite coordinates")));
    }
    Ok(())
}

/// Tracks the limits of a running query. The clock is read once per iteration (tens of ns,
/// small next to one extension) so a long iteration cannot overshoot the limit much.
pub(crate) struct Budget {
    started: Instant,
    deadline: Option<Instant>,
    max_iterations: usize,
}

/// How a run ended without a path.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Stop {
    Iterations,
    Time,
}

impl Budget {
    pub(crate) fn new(limits: &Limits) -> Self {
        let started = Instant::now();
        Self { started, deadline: limits.time_limit.map(|d| started + d), max_iterations: limits.max_iterations }
    }

    /// Whether iteration `i` (0-based) may run.
    #[inline]
    pub(crate) fn check(&self, i: usize) -> Result<(), Stop> {
        if i >= self.max_iterations {
            return Err(Stop::Iterations);
        }
        match self.deadline {
            Some(d) if Instant::now() >= d => Err(Stop::Time),
            _ => Ok(()),
        }
    }

    pub(crate) fn elapsed(&self) -> Duration {
        self.started.elapsed()
    }
}

impl Stop {
    pub(crate) fn error(self, iterations: usize, closest: f64) -> PlanError {
        match self {
            Stop::Iterations => PlanError::NoPath { iterations, closest },
            Stop::Time => PlanError::TimeLimit { iterations, closest },
        }
    }
}
