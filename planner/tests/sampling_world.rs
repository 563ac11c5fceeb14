//! Exact test worlds for the sampling planners: axis-aligned boxes and metric balls (weighted-L1
//! "diamonds") in a box-bounded configuration space, with exact state checks, exact free radii
//! and exact segment tests. Obstacles are open sets: touching their boundary is allowed.
//!
//! Included by the `sampling_*` tests and the `sampling` bench with `#[path]`; as a test target
//! of its own it has no tests.
#![allow(dead_code)]

use planner::space::{Config, PlanningSpace, Validity};

/// An open obstacle.
#[derive(Debug, Clone, PartialEq)]
pub enum Obstacle {
    /// `lo < x < hi` in every coordinate.
    Box { lo: Vec<f64>, hi: Vec<f64> },
    /// Weighted-L1 distance from `center` below `radius`.
    Ball { center: Vec<f64>, radius: f64 },
}

/// A configuration space with obstacles.
#[derive(Debug, Clone)]
pub struct World {
    pub space: PlanningSpace,
    pub obstacles: Vec<Obstacle>,
}

impl World {
    pub fn new(space: PlanningSpace) -> Self {
        Self { space, obstacles: Vec::new() }
    }

    pub fn with_box(mut self, lo: &[f64], hi: &[f64]) -> Self {
        self.obstacles.push(Obstacle::Box { lo: lo.to_vec(), hi: hi.to_vec() });
        self
    }

    pub fn with_ball(mut self, center: &[f64], radius: f64) -> Self {
        self.obstacles.push(Obstacle::Ball { center: center.to_vec(), radius });
        self
    }

    /// Exact weighted-L1 distance from `q` to the closure of obstacle `o` (0 inside).
    pub fn distance_to(&self, o: &Obstacle, q: &[f64]) -> f64 {
        let w = &self.space.weights;
        match o {
            Obstacle::Box { lo, hi } => (0..q.len()).map(|i| w[i] * (lo[i] - q[i]).max(q[i] - hi[i]).max(0.0)).sum(),
            Obstacle::Ball { center, radius } => (self.space.distance(q, center) - radius).max(0.0),
        }
    }

    /// Whether `q` is in the open interior of `o`.
    fn inside(&self, o: &Obstacle, q: &[f64]) -> bool {
        match o {
            Obstacle::Box { lo, hi } => (0..q.len()).all(|i| lo[i] < q[i] && q[i] < hi[i]),
            Obstacle::Ball { center, radius } => self.space.distance(q, center) < *radius,
        }
    }

    /// Exact test of the segment `a`–`b` against the open obstacle `o`.
    pub fn segment_hits(&self, o: &Obstacle, a: &[f64], b: &[f64]) -> bool {
        match o {
            Obstacle::Box { lo, hi } => {
                // Slab test with open slabs: the set of t where the segment is strictly inside.
                let (mut t0, mut t1) = (0.0f64, 1.0f64);
                let (mut open0, mut open1) = (false, false);
                for i in 0..a.len() {
                    let d = b[i] - a[i];
                    if d == 0.0 {
                        if !(lo[i] < a[i] && a[i] < hi[i]) {
                            return false;
                        }
                        continue;
                    }
                    let (mut u, mut v) = ((lo[i] - a[i]) / d, (hi[i] - a[i]) / d);
                    if u > v {
                        std::mem::swap(&mut u, &mut v);
                    }
                    if u >= t0 {
                        (t0, open0) = (u, true);
                    }
                    if v <= t1 {
                        (t1, open1) = (v, true);
                    }
                }
                if open0 || open1 {
                    t0 < t1
                } else {
                    t0 <= t1
                }
            }
            Obstacle::Ball { center, radius } => {
                // The distance to the center along the segment is convex and piecewise linear:
                // its minimum is at an end or where a coordinate crosses the center's.
                let mut best = self.space.distance(a, center).min(self.space.distance(b, center));
                for i in 0..a.len() {
                    let d = b[i] - a[i];
                    if d != 0.0 {
                        let t = (center[i] - a[i]) / d;
                        if t > 0.0 && t < 1.0 {
                            best = best.min(self.space.distance(&self.space.interpolate(a, b, t), center));
                        }
                    }
                }
                best < *radius
            }
        }
    }

    /// Exact check of a whole path: every waypoint in bounds and free, every edge free.
    pub fn path_is_valid(&self, path: &[Config]) -> bool {
        path.iter().all(|q| self.is_valid(q)) && path.windows(2).all(|w| self.motion_is_valid(&w[0], &w[1]))
    }
}

impl Validity for World {
    fn is_valid(&self, q: &[f64]) -> bool {
        self.space.contains(q) && !self.obstacles.iter().any(|o| self.inside(o, q))
    }

    fn free_radius(&self, q: &[f64]) -> f64 {
        if !self.is_valid(q) {
            return 0.0;
        }
        self.obstacles.iter().map(|o| self.distance_to(o, q)).fold(f64::INFINITY, f64::min)
    }

    fn motion_is_valid(&self, a: &[f64], b: &[f64]) -> bool {
        self.is_valid(a) && self.is_valid(b) && !self.obstacles.iter().any(|o| self.segment_hits(o, a, b))
    }
}

/// The unit square with metric weights `w`.
pub fn square(w: [f64; 2]) -> PlanningSpace {
    PlanningSpace { lower: vec![0.0, 0.0], upper: vec![1.0, 1.0], weights: w.to_vec() }
}

/// A metric ball (diamond) in the middle of the unit square, between start (0.1, 0.5) and goal (0.9, 0.5).
pub fn ball_in_the_way() -> World {
    World::new(square([2.0, 1.0])).with_ball(&[0.5, 0.5], 0.35)
}

pub const START_2D: [f64; 2] = [0.1, 0.5];
pub const GOAL_2D: [f64; 2] = [0.9, 0.5];

/// A wall x ∈ (0.4, 0.6), y ∈ (0.2, 0.8) in the unit square with the plain L1 metric: from
/// (0.1, 0.5) to (0.9, 0.5) the shortest path has length 0.8 + 2 · 0.3 = 1.4.
pub fn wall() -> World {
    World::new(square([1.0, 1.0])).with_box(&[0.4, 0.2], &[0.6, 0.8])
}
pub const WALL_OPTIMUM: f64 = 1.4;

/// The goal (0.8, 0.8) sealed inside a square shell of four boxes, plus the ball in the way.
pub fn sealed_goal() -> World {
    ball_in_the_way()
        .with_box(&[0.65, 0.65], &[0.95, 0.7])
        .with_box(&[0.65, 0.9], &[0.95, 0.95])
        .with_box(&[0.65, 0.65], &[0.7, 0.95])
        .with_box(&[0.9, 0.65], &[0.95, 0.95])
}
pub const SEALED_GOAL: [f64; 2] = [0.8, 0.8];

/// A robot-like 4-D space (three bending angles in rad with lever arms in mm/rad, and a stage in
/// mm) with box obstacles between a park configuration and a pose "in front of the mouth".
pub fn robot_like() -> World {
    let space = PlanningSpace {
        lower: vec![-1.5, -1.5, -1.5, 0.0],
        upper: vec![1.5, 1.5, 1.5, 100.0],
        weights: vec![60.0, 40.0, 20.0, 1.0],
    };
    World::new(space)
        // A slab across the first angle, passable only at large second angles.
        .with_box(&[-0.2, -1.0, -1.5, 0.0], &[0.2, 1.5, 1.5, 100.0])
        // Clutter near the goal.
        .with_box(&[0.5, -1.5, 0.3, 30.0], &[1.0, -0.2, 1.5, 60.0])
        .with_ball(&[0.8, 0.6, -0.6, 50.0], 25.0)
        .with_box(&[-1.5, -0.5, -0.5, 60.0], &[-0.9, 0.5, 0.5, 100.0])
}
pub const PARK_4D: [f64; 4] = [-1.0, 0.0, 0.0, 10.0];
pub const MOUTH_4D: [f64; 4] = [1.0, 0.2, 0.0, 70.0];
