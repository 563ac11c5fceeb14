//! A lazily checked probabilistic roadmap (Bohlin & Kavraki 2000), reused across queries.
//!
//! Nodes are random states joined to their nearest neighbours without any check. A query
//! searches the roadmap (A*, metric length) for a candidate path and only then checks what that
//! path uses: its nodes (`is_valid`), then its edges (`motion_is_valid`). Results are cached on
//! the roadmap; an invalid node or edge is removed from later searches and the search is
//! repeated, growing the roadmap when it no longer connects the query. A later query on the
//! same world pays only for what no earlier query checked.
//!
//! The cache belongs to one world, named by a key the caller chooses (e.g. a scene hash):
//! [`LazyPrm::set_world`] with another key forgets every cached result, and so does loading a
//! saved roadmap against another world (`roadmap_file`); nodes and edges are then
//! re-checked lazily as queries use them.
//!
//! Determinism: the roadmap owns its seeded generator (saved with it), nodes and edges live in
//! vectors in creation order, and A* breaks ties by node index.

use crate::space::{Config, PlanningSpace, Validity};

use super::counted::Counted;
use super::endpoints::{goal_distance, valid_goals};
use super::nearest::PointSet;
use super::query::{path_length, Budget, Plan, PlanError, PlanStats, Query};
use super::rng::PlannerRng;
use super::search::astar;

/// Settings of a [`LazyPrm`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PrmOptions {
    /// Seed of the roadmap's random generator.
    pub seed: u64,
    /// Each new node is joined to this many nearest existing nodes.
    pub neighbors: usize,
    /// Nodes added when the roadmap no longer connects a query.
    pub batch: usize,
    /// Longest edge allowed (metric); `None`: no limit.
    pub max_edge: Option<f64>,
}

impl Default for PrmOptions {
    fn default() -> Self {
        Self { seed: 0, neighbors: 10, batch: 100, max_edge: None }
    }
}

/// What is known about a node or an edge in the current world.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// Not checked yet.
    Unknown,
    /// Checked and valid.
    Valid,
    /// Checked and invalid: never used again in this world.
    Invalid,
}

/// An undirected roadmap edge.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Edge {
    pub(crate) a: u32,
    pub(crate) b: u32,
    pub(crate) length: f64,
    pub(crate) status: Status,
}

/// A lazy roadmap over one planning space.
#[derive(Debug, Clone)]
pub struct LazyPrm {
    pub(crate) space: PlanningSpace,
    pub(crate) options: PrmOptions,
    pub(crate) rng: PlannerRng,
    pub(crate) points: PointSet,
    pub(crate) node_status: Vec<Status>,
    pub(crate) edges: Vec<Edge>,
    /// Edge ids of each node, in creation order.
    pub(crate) adjacency: Vec<Vec<u32>>,
    pub(crate) world: Option<String>,
}

impl LazyPrm {
    /// An empty roadmap (grow it with [`LazyPrm::grow`], or let queries grow it).
    pub fn new(space: PlanningSpace, options: PrmOptions) -> Self {
        let dim = space.dim();
        Self {
            space,
            options,
            rng: PlannerRng::new(options.seed),
            points: PointSet::with_capacity(dim, 0),
            node_status: Vec::new(),
            edges: Vec::new(),
            adjacency: Vec::new(),
            world: None,
        }
    }

    /// The planning space.
    pub fn space(&self) -> &PlanningSpace {
        &self.space
    }

    /// The settings.
    pub fn options(&self) -> &PrmOptions {
        &self.options
    }

    /// Number of nodes.
    pub fn node_count(&self) -> usize {
        self.node_status.len()
    }

    /// Number of edges.
    pub fn edge_count(&self) -> usize {
        self.edges.len()
    }

    /// Node `i`'s configuration.
    pub fn node(&self, i: usize) -> Option<&[f64]> {
        (i < self.node_count()).then(|| self.points.get(i))
    }

    /// What is known of node `i`.
    pub fn node_status(&self, i: usize) -> Option<Status> {
        self.node_status.get(i).copied()
    }

    /// Counts of (unknown, valid, invalid) edges.
    pub fn edge_status_counts(&self) -> (usize, usize, usize) {
        self.edges.iter().fold((0, 0, 0), |(u, v, x), e| match e.status {
            Status::Unknown => (u + 1, v, x),
            Status::Valid => (u, v + 1, x),
            Status::Invalid => (u, v, x + 1),
        })
    }

    /// The key of the world the cached results belong to, if set.
    pub fn world(&self) -> Option<&str> {
        self.world.as_deref()
    }

    /// Declares the world the next queries run against. A key other than the current one
    /// forgets every cached check (the roadmap itself is kept).
    pub fn set_world(&mut self, key: &str) {
        if self.world.as_deref() != Some(key) {
            self.invalidate();
            self.world = Some(key.to_owned());
        }
    }

    /// Forgets every cached check, except that nodes outside the bounds stay invalid.
    pub fn invalidate(&mut self) {
        for (i, s) in self.node_status.iter_mut().enumerate() {
            *s = if self.space.contains(self.points.get(i)) { Status::Unknown } else { Status::Invalid };
        }
        for e in &mut self.edges {
            e.status = Status::Unknown;
        }
    }

    /// Adds `n` random nodes, each joined (unchecked) to its nearest neighbours.
    pub fn grow(&mut self, n: usize) {
        let mut q = vec![0.0; self.space.dim()];
        for _ in 0..n {
            self.rng.sample_into(&self.space, &mut q);
            self.add_node(&q, Status::Unknown);
        }
    }

    /// Adds a node joined to its nearest existing nodes; returns its index.
    fn add_node(&mut self, q: &[f64], status: Status) -> usize {
        let mut near = Vec::with_capacity(self.options.neighbors);
        self.points.k_nearest(&self.space.weights, q, self.options.neighbors, &mut near);
        let i = self.points.push(q);
        self.node_status.push(status);
        self.adjacency.push(Vec::with_capacity(near.len()));
        for (j, d) in near {
            if self.options.max_edge.is_some_and(|m| d > m) {
                continue;
            }
            let id = self.edges.len() as u32;
            self.edges.push(Edge { a: j as u32, b: i as u32, length: d, status: Status::Unknown });
            self.adjacency[j].push(id);
            self.adjacency[i].push(id);
        }
        i
    }

    /// The node at exactly `q` if there is one (so repeated queries reuse their nodes),
    /// otherwise a new one. `q` has been checked valid.
    fn query_node(&mut self, q: &[f64]) -> usize {
        match self.points.nearest(&self.space.weights, q) {
            Some((i, d)) if d == 0.0 && self.points.get(i) == q => {
                self.node_status[i] = Status::Valid;
                i
            }
            _ => self.add_node(q, Status::Valid),
        }
    }

    /// Answers a query on the roadmap, checking lazily and growing it as needed.
    ///
    /// The start and the valid goals become roadmap nodes. Each iteration is one search and
    /// the checks of its candidate path; when no candidate is left, [`PrmOptions::batch`] nodes
    /// are added. The cache must belong to `world` (see [`LazyPrm::set_world`]).
    ///
    /// Errors as for the tree planners; `closest` is measured over the part of the roadmap
    /// proven reachable from the start.
    pub fn query<V: Validity + ?Sized>(&mut self, world: &V, query: &Query) -> Result<Plan, PlanError> {
        let budget = Budget::new(&query.limits);
        if self.space.dim() != query.start.len() {
            return Err(PlanError::BadQuery(format!("the roadmap has dimension {}", self.space.dim())));
        }
        let mut w = Counted::new(world);
        let space = self.space.clone();
        let goals = valid_goals(&space, &mut w, query)?;
        let start = self.query_node(&query.start);
        let goal_nodes: Vec<(usize, usize)> =
            goals.iter().map(|&g| (self.query_node(&query.goal.configs()[g]), g)).collect();
        let mut it = 0;
        loop {
            if let Err(stop) = budget.check(it) {
                let closest = self.closest_reached(&space, query, &goals, start);
                return Err(stop.error(it, closest));
            }
            it += 1;
            let Some(nodes) = self.search(start, &goal_nodes) else {
                self.grow(self.options.batch.max(1));
                continue;
            };
            if self.check_path(&mut w, &nodes) {
                let path: Vec<Config> = nodes.iter().map(|&i| self.points.get(i).to_vec()).collect();
                let last = nodes[nodes.len() - 1];
                let goal_index = goal_nodes.iter().find(|(n, _)| *n == last).map_or(goals[0], |&(_, g)| g);
                let length = path_length(&space, &path);
                let stats = PlanStats {
                    iterations: it,
                    nodes: self.node_count(),
                    validity_checks: w.states,
                    motion_checks: w.motions,
                    time_limited: false,
                    elapsed: budget.elapsed(),
                };
                return Ok(Plan { path, goal_index, length, cost: length, stats, improvements: Vec::new() });
            }
        }
    }

    /// A* from `start` to any goal node over what is not known invalid.
    fn search(&self, start: usize, goal_nodes: &[(usize, usize)]) -> Option<Vec<usize>> {
        let h = |n: usize| {
            let q = self.points.get(n);
            goal_nodes.iter().map(|&(g, _)| self.space.distance(q, self.points.get(g))).fold(f64::INFINITY, f64::min)
        };
        astar(
            self.node_count(),
            start,
            |n| goal_nodes.iter().any(|&(g, _)| g == n),
            h,
            |u, push| {
                for &id in &self.adjacency[u] {
                    let e = &self.edges[id as usize];
                    let v = if e.a as usize == u { e.b } else { e.a } as usize;
                    if e.status != Status::Invalid && self.node_status[v] != Status::Invalid {
                        push(v, e.length);
                    }
                }
            },
        )
    }

    /// Checks a candidate path's nodes, then its edges, caching each answer; stops at the first
    /// invalid one. Returns whether the whole path is valid.
    fn check_path<V: Validity + ?Sized>(&mut self, w: &mut Counted<'_, V>, nodes: &[usize]) -> bool {
        for &n in nodes {
            if self.node_status[n] == Status::Unknown {
                let ok = w.is_valid(self.points.get(n));
                self.node_status[n] = if ok { Status::Valid } else { Status::Invalid };
                if !ok {
                    return false;
                }
            }
        }
        for pair in nodes.windows(2) {
            let Some(id) = self.edge_between(pair[0], pair[1]) else { return false };
            let e = self.edges[id];
            if e.status == Status::Unknown {
                let ok = w.motion_is_valid(self.points.get(pair[0]), self.points.get(pair[1]));
                self.edges[id].status = if ok { Status::Valid } else { Status::Invalid };
            }
            if self.edges[id].status != Status::Valid {
                return false;
            }
        }
        true
    }

    /// The shortest usable edge joining `a` and `b` (the one A* took), lowest id on ties.
    fn edge_between(&self, a: usize, b: usize) -> Option<usize> {
        let mut best: Option<(f64, usize)> = None;
        for &id in &self.adjacency[a] {
            let e = &self.edges[id as usize];
            let other = if e.a as usize == a { e.b } else { e.a } as usize;
            if other == b && e.status != Status::Invalid && best.is_none_or(|(l, _)| e.length < l) {
                best = Some((e.length, id as usize));
            }
        }
        best.map(|(_, id)| id)
    }

    /// Distance to the goals of the closest node proven reachable from `start`.
    fn closest_reached(&self, space: &PlanningSpace, query: &Query, goals: &[usize], start: usize) -> f64 {
        let mut seen = vec![false; self.node_count()];
        let mut stack = vec![start];
        seen[start] = true;
        let mut best = f64::INFINITY;
        while let Some(u) = stack.pop() {
            best = best.min(goal_distance(space, query, goals, self.points.get(u)));
            for &id in &self.adjacency[u] {
                let e = &self.edges[id as usize];
                let v = if e.a as usize == u { e.b } else { e.a } as usize;
                if e.status == Status::Valid && !seen[v] {
                    seen[v] = true;
                    stack.push(v);
                }
            }
        }
        best
    }
}
