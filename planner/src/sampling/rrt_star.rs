//! Anytime RRT* (Karaman & Frazzoli 2011, k-nearest variant): a single tree from the start,
//! each new node joined to its cheapest valid neighbour and then offered as a cheaper parent to
//! its neighbours (rewiring). It keeps improving until the iteration or time limit, or until a
//! target cost is met, and returns the best path found.
//!
//! Cost: path length in the space's metric, optionally with a clearance term: an edge of length
//! `d` between nodes whose smaller free radius is `c` costs `d · (1 + λ · s / (s + c))` with
//! `λ = clearance_weight` and `s = clearance_scale`, so edges near obstacles cost up to `1 + λ`
//! times their length and edges in the open cost their length.
//!
//! Monotone: node costs only ever decrease (a rewire is taken only when strictly cheaper, and
//! descendants are recomputed from their parents), so the best cost never increases during a
//! run, and a longer run on the same seed is the shorter run continued: more iterations never
//! give a costlier path. Determinism as for RRT-Connect: one seeded generator, ties by index.

use crate::space::{Config, PlanningSpace, Validity};

use super::counted::Counted;
use super::endpoints::{goal_distance, valid_goals};
use super::nearest::{PointSet, NO_PARENT};
use super::query::{path_length, Budget, Plan, PlanError, PlanStats, Query, Stop};
use super::rng::PlannerRng;
use super::steer::{base_step, reach, steer};

/// Settings of [`rrt_star`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RrtStarOptions {
    /// Seed of the run's random generator.
    pub seed: u64,
    /// Base extension step in the space's metric (mm); `None`: a tenth of the space's diameter.
    pub step: Option<f64>,
    /// Let a node with free radius `c` reach up to `max(step, c)`.
    pub clearance_step: bool,
    /// Probability of sampling a goal instead of a uniform state.
    pub goal_bias: f64,
    /// Neighbours considered: `ceil(k_factor · ln n)` for `n` nodes. `None`: `1.1 · e · (1 + 1/d)`,
    /// above the bound `e · (1 + 1/d)` that asymptotic optimality needs.
    pub k_factor: Option<f64>,
    /// `λ` of the clearance term (0: pure path length).
    pub clearance_weight: f64,
    /// `s` of the clearance term (mm): the clearance at which the term has fallen to half.
    pub clearance_scale: f64,
    /// Stop as soon as the best cost is at most this.
    pub target_cost: Option<f64>,
    /// With no clearance term, first try the straight segment to each goal: when valid it is
    /// already a shortest path in the metric and is returned at once.
    pub try_direct: bool,
}

impl Default for RrtStarOptions {
    fn default() -> Self {
        Self {
            seed: 0,
            step: None,
            clearance_step: true,
            goal_bias: 0.05,
            k_factor: None,
            clearance_weight: 0.0,
            clearance_scale: 1.0,
            target_cost: None,
            try_direct: true,
        }
    }
}

/// The tree with costs; `children` lets a rewire update every descendant's cost.
struct Tree {
    points: PointSet,
    parent: Vec<u32>,
    cost: Vec<f64>,
    edge_cost: Vec<f64>,
    radius: Vec<f64>,
    children: Vec<Vec<u32>>,
}

impl Tree {
    fn push(&mut self, q: &[f64], parent: u32, edge_cost: f64, radius: f64) -> usize {
        let cost = if parent == NO_PARENT { 0.0 } else { self.cost[parent as usize] + edge_cost };
        let i = self.points.push(q);
        self.parent.push(parent);
        self.cost.push(cost);
        self.edge_cost.push(edge_cost);
        self.radius.push(radius);
        self.children.push(Vec::new());
        if parent != NO_PARENT {
            self.children[parent as usize].push(i as u32);
        }
        i
    }

    /// Makes `p` the parent of `j` through an edge of cost `e`, and updates the costs below `j`.
    fn reparent(&mut self, j: usize, p: usize, e: f64, stack: &mut Vec<u32>) {
        let old = self.parent[j];
        if old != NO_PARENT {
            let siblings = &mut self.children[old as usize];
            if let Some(k) = siblings.iter().position(|&c| c as usize == j) {
                siblings.swap_remove(k);
            }
        }
        self.parent[j] = p as u32;
        self.children[p].push(j as u32);
        self.edge_cost[j] = e;
        self.cost[j] = self.cost[p] + e;
        stack.clear();
        stack.push(j as u32);
        while let Some(x) = stack.pop() {
            let x = x as usize;
            for k in 0..self.children[x].len() {
                let c = self.children[x][k] as usize;
                self.cost[c] = self.cost[x] + self.edge_cost[c];
                stack.push(c as u32);
            }
        }
    }

    /// Waypoints from node `i` up to its root.
    fn to_root(&self, i: usize) -> Vec<Config> {
        self.points.path_to_root(&self.parent, i)
    }
}

/// A neighbour of a new state: node, cost through it, edge cost, and the segment's check result
/// once known (so a segment is never checked twice in one iteration).
struct Near {
    node: usize,
    total: f64,
    edge: f64,
    valid: Option<bool>,
}

/// Plans with anytime RRT* from `query.start` to any of the goals, returning the cheapest path
/// found within the limits (see the module notes for the cost and the guarantees).
///
/// Errors: [`PlanError::StartInvalid`], [`PlanError::GoalInvalid`], [`PlanError::NoPath`] or
/// [`PlanError::TimeLimit`] when no path was found by the limit, [`PlanError::BadQuery`].
pub fn rrt_star<V: Validity + ?Sized>(
    space: &PlanningSpace,
    world: &V,
    query: &Query,
    options: &RrtStarOptions,
) -> Result<Plan, PlanError> {
    let budget = Budget::new(&query.limits);
    let base = base_step(space, options.step)?;
    let lambda = options.clearance_weight;
    let scale = options.clearance_scale;
    if !(lambda.is_finite() && lambda >= 0.0 && scale.is_finite() && scale > 0.0) {
        return Err(PlanError::BadQuery("clearance_weight must be ≥ 0 and clearance_scale > 0".into()));
    }
    if !(0.0..=1.0).contains(&options.goal_bias) {
        return Err(PlanError::BadQuery("goal_bias must be in [0, 1]".into()));
    }
    let dim = space.dim();
    let k_factor = options.k_factor.unwrap_or(1.1 * std::f64::consts::E * (1.0 + 1.0 / dim.max(1) as f64));
    if !(k_factor.is_finite() && k_factor > 0.0) {
        return Err(PlanError::BadQuery("k_factor must be positive".into()));
    }
    let mut w = Counted::new(world);
    let goals = valid_goals(space, &mut w, query)?;
    let configs = query.goal.configs();
    let need_radius = options.clearance_step || lambda > 0.0;
    let edge_cost = |d: f64, c: f64| if lambda > 0.0 { d * (1.0 + lambda * scale / (scale + c)) } else { d };
    let stats = |iterations: usize, nodes: usize, time_limited: bool, w: &Counted<'_, V>| PlanStats {
        iterations,
        nodes,
        validity_checks: w.states,
        motion_checks: w.motions,
        time_limited,
        elapsed: budget.elapsed(),
    };

    if options.try_direct && lambda == 0.0 {
        for &g in &goals {
            if w.motion_is_valid(&query.start, &configs[g]) {
                let path = vec![query.start.clone(), configs[g].clone()];
                let length = path_length(space, &path);
                let stats = stats(0, 2, false, &w);
                return Ok(Plan { path, goal_index: g, length, cost: length, stats, improvements: vec![(0, length)] });
            }
        }
    }

    let cap = query.limits.max_iterations.min(4096) + 1;
    let mut tree = Tree {
        points: PointSet::with_capacity(dim, cap),
        parent: Vec::with_capacity(cap),
        cost: Vec::with_capacity(cap),
        edge_cost: Vec::with_capacity(cap),
        radius: Vec::with_capacity(cap),
        children: Vec::with_capacity(cap),
    };
    let r0 = if need_radius { w.free_radius(&query.start) } else { 0.0 };
    tree.push(&query.start, NO_PARENT, 0.0, r0);
    // goal_node[g]: the tree node that is goal g, once reached.
    let mut goal_node: Vec<Option<usize>> = vec![None; configs.len()];
    let mut best: Option<(f64, usize)> = None;
    let mut improvements = Vec::new();
    let mut closest = goal_distance(space, query, &goals, &query.start);
    let mut rng = PlannerRng::new(options.seed);
    let mut sample = vec![0.0; dim];
    let mut cand = vec![0.0; dim];
    let mut knn = Vec::new();
    let mut near: Vec<Near> = Vec::new();
    let mut stack = Vec::new();
    let mut it = 0;
    let stop = loop {
        if let Err(stop) = budget.check(it) {
            break stop;
        }
        if let (Some(t), Some((c, _))) = (options.target_cost, best) {
            if c <= t {
                break Stop::Iterations;
            }
        }
        it += 1;
        let mut sampled_goal = None;
        if options.goal_bias > 0.0 && rng.unit() < options.goal_bias {
            let g = goals[rng.below(goals.len())];
            sample.copy_from_slice(&configs[g]);
            sampled_goal = Some(g);
        } else {
            rng.sample_into(space, &mut sample);
        }
        let Some((n, d)) = tree.points.nearest(&space.weights, &sample) else { break Stop::Iterations };
        let reached =
            steer(tree.points.get(n), &sample, d, reach(base, tree.radius[n], options.clearance_step), &mut cand);
        let goal_here = if reached { sampled_goal } else { None };
        let existing = goal_here.and_then(|g| goal_node[g]);
        if existing.is_none() && !w.is_valid(&cand) {
            continue;
        }
        let r = match existing {
            Some(x) => tree.radius[x],
            None if need_radius => w.free_radius(&cand),
            None => 0.0,
        };

        // Neighbours, cheapest route first (ties by index for determinism).
        let k = ((k_factor * ((tree.points.len() + 1) as f64).ln()).ceil() as usize).max(1);
        tree.points.k_nearest(&space.weights, &cand, k, &mut knn);
        near.clear();
        for &(j, dj) in &knn {
            if Some(j) == existing {
                continue;
            }
            let e = edge_cost(dj, r.min(tree.radius[j]));
            near.push(Near { node: j, total: tree.cost[j] + e, edge: e, valid: None });
        }
        near.sort_by(|a, b| a.total.total_cmp(&b.total).then(a.node.cmp(&b.node)));

        let x = match existing {
            // A goal already in the tree: only try to give it a cheaper parent. A descendant of
            // it can never be cheaper, so no cycle can form.
            Some(x) => {
                for nb in near.iter_mut() {
                    if nb.total >= tree.cost[x] || nb.node == tree.parent[x] as usize {
                        break;
                    }
                    let ok = w.motion_is_valid(tree.points.get(nb.node), &cand);
                    nb.valid = Some(ok);
                    if ok {
                        tree.reparent(x, nb.node, nb.edge, &mut stack);
                        break;
                    }
                }
                x
            }
            None => {
                let mut parent = None;
                for (idx, nb) in near.iter_mut().enumerate() {
                    let ok = w.motion_is_valid(tree.points.get(nb.node), &cand);
                    nb.valid = Some(ok);
                    if ok {
                        parent = Some(idx);
                        break;
                    }
                }
                let Some(p) = parent else { continue };
                let x = tree.push(&cand, near[p].node as u32, near[p].edge, r);
                closest = closest.min(goal_distance(space, query, &goals, &cand));
                if let Some(g) = goal_here {
                    goal_node[g] = Some(x);
                }
                x
            }
        };

        // Rewire: offer the node as a cheaper parent to its neighbours.
        for nb in &near {
            let j = nb.node;
            if nb.valid == Some(false) || j == tree.parent[x] as usize || tree.cost[x] + nb.edge >= tree.cost[j] {
                continue;
            }
            if nb.valid == Some(true) || w.motion_is_valid(&cand, tree.points.get(j)) {
                tree.reparent(j, x, nb.edge, &mut stack);
            }
        }

        let now = goals
            .iter()
            .filter_map(|&g| goal_node[g].map(|x| (tree.cost[x], g)))
            .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        if let Some((c, g)) = now {
            if best.is_none_or(|(b, _)| c < b) {
                improvements.push((it, c));
            }
            best = Some((c, g));
        }
    };

    let nodes = tree.points.len();
    match best {
        Some((cost, g)) => {
            let Some(x) = goal_node[g] else { return Err(stop.error(it, closest)) };
            let mut path = tree.to_root(x);
            path.reverse();
            let length = path_length(space, &path);
            let stats = stats(it, nodes, stop == Stop::Time, &w);
            Ok(Plan { path, goal_index: g, length, cost, stats, improvements })
        }
        None => Err(stop.error(it, 0.0f64.max(closest))),
    }
}
