//! RRT-Connect (Kuffner & LaValle 2000): two trees, one from the start and one from the goal(s),
//! each extended toward a random sample in turn and then greedily connected to the other's
//! newest node. Fast and not optimal: the default planner, whose raw path is meant to be
//! shortcut afterwards.
//!
//! Determinism: every random number comes from one [`PlannerRng`] seeded by
//! [`RrtConnectOptions::seed`]; nearest neighbours break ties by index; nothing iterates a hash
//! map. The same space, world, query, seed and iteration limit give the same path bit for bit;
//! a time limit can only end a run earlier.

use crate::space::{Config, PlanningSpace, Validity};

use super::counted::Counted;
use super::endpoints::{goal_distance, valid_goals};
use super::nearest::{PointSet, NO_PARENT};
use super::query::{path_length, Budget, Plan, PlanError, PlanStats, Query};
use super::rng::PlannerRng;
use super::steer::{base_step, reach, steer};

/// Settings of [`rrt_connect`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RrtConnectOptions {
    /// Seed of the run's random generator.
    pub seed: u64,
    /// Base extension step in the space's metric (mm); `None`: a tenth of the space's diameter.
    pub step: Option<f64>,
    /// Let a node with free radius `c` reach up to `max(step, c)` (see `steer`).
    pub clearance_step: bool,
    /// Try the straight segment from the start to each goal before growing trees: one motion
    /// check often solves an approach in free space.
    pub try_direct: bool,
}

impl Default for RrtConnectOptions {
    fn default() -> Self {
        Self { seed: 0, step: None, clearance_step: true, try_direct: true }
    }
}

/// Nodes reserved up front so that typical runs never reallocate.
const INITIAL_CAPACITY: usize = 256;

/// One tree: flat coordinates, parent links, free radii and (for the goal tree) the goal each
/// node descends from.
struct Tree {
    points: PointSet,
    parent: Vec<u32>,
    radius: Vec<f64>,
    root_goal: Vec<u32>,
}

impl Tree {
    fn new(dim: usize) -> Self {
        Self {
            points: PointSet::with_capacity(dim, INITIAL_CAPACITY),
            parent: Vec::with_capacity(INITIAL_CAPACITY),
            radius: Vec::with_capacity(INITIAL_CAPACITY),
            root_goal: Vec::with_capacity(INITIAL_CAPACITY),
        }
    }

    #[inline]
    fn push(&mut self, q: &[f64], parent: u32, radius: f64, root_goal: u32) -> usize {
        self.parent.push(parent);
        self.radius.push(radius);
        self.root_goal.push(root_goal);
        self.points.push(q)
    }

    fn len(&self) -> usize {
        self.parent.len()
    }

    /// Waypoints from node `i` up to its root.
    fn to_root(&self, i: usize) -> Vec<Config> {
        self.points.path_to_root(&self.parent, i)
    }
}

/// The run's fixed context, so the extension helpers take few arguments.
struct Ctx<'s, 'v, V: Validity + ?Sized> {
    space: &'s PlanningSpace,
    world: Counted<'v, V>,
    base: f64,
    clearance_step: bool,
}

impl<V: Validity + ?Sized> Ctx<'_, '_, V> {
    #[inline]
    fn radius(&mut self, q: &[f64]) -> f64 {
        if self.clearance_step {
            self.world.free_radius(q)
        } else {
            0.0
        }
    }

    /// Adds to `tree` a node at most one reach from `from` toward `target`, if the segment is
    /// valid. Returns the new node and whether it is `target` itself.
    #[inline]
    fn step_from(&mut self, tree: &mut Tree, from: usize, target: &[f64], cand: &mut [f64]) -> Option<(usize, bool)> {
        let q = tree.points.get(from);
        let dist = self.space.distance(q, target);
        let reached = steer(q, target, dist, reach(self.base, tree.radius[from], self.clearance_step), cand);
        if !self.world.motion_is_valid(q, cand) {
            return None;
        }
        let r = self.radius(cand);
        let goal = tree.root_goal[from];
        Some((tree.push(cand, from as u32, r, goal), reached))
    }
}

/// Plans with RRT-Connect from `query.start` to any of the goals.
///
/// Returns the raw path (start and reached goal included) or why there is none:
/// [`PlanError::StartInvalid`], [`PlanError::GoalInvalid`] (no goal valid), [`PlanError::NoPath`]
/// at the iteration limit, [`PlanError::TimeLimit`] at the time limit, [`PlanError::BadQuery`].
pub fn rrt_connect<V: Validity + ?Sized>(
    space: &PlanningSpace,
    world: &V,
    query: &Query,
    options: &RrtConnectOptions,
) -> Result<Plan, PlanError> {
    let budget = Budget::new(&query.limits);
    let mut ctx = Ctx {
        space,
        world: Counted::new(world),
        base: base_step(space, options.step)?,
        clearance_step: options.clearance_step,
    };
    let goals = valid_goals(space, &mut ctx.world, query)?;
    let configs = query.goal.configs();
    let dim = space.dim();
    let finish = |path: Vec<Config>, goal_index: usize, iterations: usize, nodes: usize, ctx: &Ctx<'_, '_, V>| {
        let length = path_length(space, &path);
        let stats = PlanStats {
            iterations,
            nodes,
            validity_checks: ctx.world.states,
            motion_checks: ctx.world.motions,
            time_limited: false,
            elapsed: budget.elapsed(),
        };
        Plan { path, goal_index, length, cost: length, stats, improvements: Vec::new() }
    };

    if options.try_direct {
        for &g in &goals {
            if ctx.world.motion_is_valid(&query.start, &configs[g]) {
                return Ok(finish(vec![query.start.clone(), configs[g].clone()], g, 0, 2, &ctx));
            }
        }
    }

    // trees[0] grows from the start, trees[1] from every valid goal.
    let mut trees = [Tree::new(dim), Tree::new(dim)];
    let r = ctx.radius(&query.start);
    trees[0].push(&query.start, NO_PARENT, r, 0);
    for &g in &goals {
        let r = ctx.radius(&configs[g]);
        trees[1].push(&configs[g], NO_PARENT, r, g as u32);
    }
    let mut closest = goal_distance(space, query, &goals, &query.start);
    let mut sample = vec![0.0; dim];
    let mut cand = vec![0.0; dim];
    let mut target = vec![0.0; dim];
    let mut rng = PlannerRng::new(options.seed);
    let mut a = 0;
    let mut it = 0;
    loop {
        if let Err(stop) = budget.check(it) {
            return Err(stop.error(it, closest));
        }
        it += 1;
        rng.sample_into(space, &mut sample);
        let (ta, tb) = split(&mut trees, a);
        let Some((i_new, _)) = grow_toward(&mut ctx, ta, &sample, &mut cand) else {
            a = 1 - a;
            continue;
        };
        if a == 0 {
            closest = closest.min(goal_distance(space, query, &goals, ta.points.get(i_new)));
        }
        target.copy_from_slice(ta.points.get(i_new));
        // Greedy connect of the other tree to the new node, continuing from each node it adds.
        let Some((mut last, _)) = tb.points.nearest(&space.weights, &target) else {
            a = 1 - a;
            continue;
        };
        loop {
            match ctx.step_from(tb, last, &target, &mut cand) {
                None => break,
                Some((j, reached)) => {
                    if a == 1 {
                        closest = closest.min(goal_distance(space, query, &goals, tb.points.get(j)));
                    }
                    if reached {
                        let (start_node, goal_node) = if a == 0 { (i_new, j) } else { (j, i_new) };
                        let nodes = trees[0].len() + trees[1].len();
                        let mut path = trees[0].to_root(start_node);
                        path.reverse();
                        // The meeting node is in both trees; keep one copy.
                        let goal_side = &trees[1];
                        let goal_index = goal_side.root_goal[goal_node] as usize;
                        if goal_side.parent[goal_node] != NO_PARENT {
                            path.extend(goal_side.to_root(goal_side.parent[goal_node] as usize));
                        }
                        return Ok(finish(path, goal_index, it, nodes, &ctx));
                    }
                    last = j;
                }
            }
        }
        a = 1 - a;
    }
}

/// The tree to extend (`a`) and the other one.
#[inline]
fn split(trees: &mut [Tree; 2], a: usize) -> (&mut Tree, &mut Tree) {
    let [t0, t1] = trees;
    if a == 0 {
        (t0, t1)
    } else {
        (t1, t0)
    }
}

/// One extension of `tree` from its node nearest to `target`.
#[inline]
fn grow_toward<V: Validity + ?Sized>(
    ctx: &mut Ctx<'_, '_, V>,
    tree: &mut Tree,
    target: &[f64],
    cand: &mut [f64],
) -> Option<(usize, bool)> {
    let (n, _) = tree.points.nearest(&ctx.space.weights, target)?;
    ctx.step_from(tree, n, target, cand)
}
