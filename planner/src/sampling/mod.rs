//! Sampling-based planners over the planning space: RRT-Connect, an asymptotically optimal RRT*, and a lazy PRM.
//!
//! - `query`: what a query asks ([`Query`], [`Goal`], [`Limits`]) and returns ([`Plan`],
//!   [`PlanStats`], [`PlanError`]);
//! - [`rrt_connect`](mod@rrt_connect): the default planner, bidirectional and fast;
//! - [`rrt_star`](mod@rrt_star): anytime, asymptotically optimal in path length (optionally with a clearance
//!   term), returning the best path found within the limits;
//! - [`prm`]: a lazily checked roadmap reused across queries, with `roadmap_file` to save it
//!   and load it back against a new scene;
//! - [`rng`], `nearest`, `steer`: the seeded generator, nearest neighbours, extension step.
//!
//! All planners return the raw path (shortcutting belongs to `smoothing`). Every edge of a
//! returned path has passed [`Validity::motion_is_valid`];
//! steps are proposed in the space's metric, longer where the free radius allows, never trusted
//! by interpolation. With a fixed seed and iteration limit, results are reproducible bit for bit.

mod counted;
mod endpoints;
mod nearest;
pub mod prm;
mod query;
pub mod rng;
mod roadmap_file;
pub mod rrt_connect;
pub mod rrt_star;
mod search;
mod steer;

pub use prm::{LazyPrm, PrmOptions};
pub use query::{path_length, Goal, Limits, Plan, PlanError, PlanStats, Query};
pub use roadmap_file::RoadmapError;
pub use rrt_connect::{rrt_connect, RrtConnectOptions};
pub use rrt_star::{rrt_star, RrtStarOptions};

use crate::space::{PlanningSpace, Validity};

/// Which one-shot planner [`plan`] runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Algorithm {
    /// Bidirectional RRT-Connect (the default).
    RrtConnect(RrtConnectOptions),
    /// Anytime RRT*.
    RrtStar(RrtStarOptions),
}

impl Default for Algorithm {
    fn default() -> Self {
        Algorithm::RrtConnect(RrtConnectOptions::default())
    }
}

/// Runs the chosen one-shot planner on a query.
pub fn plan<V: Validity + ?Sized>(
    space: &PlanningSpace,
    world: &V,
    query: &Query,
    algorithm: &Algorithm,
) -> Result<Plan, PlanError> {
    match algorithm {
        Algorithm::RrtConnect(o) => rrt_connect(space, world, query, o),
        Algorithm::RrtStar(o) => rrt_star(space, world, query, o),
    }
}
