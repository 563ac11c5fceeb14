//! The local solve: [`refine`] a configuration from a seed, for a point fixed to the tip and
//! optionally its z axis, over the section angles and, when the base sits on a
//! [`PrismaticBase`] that moves, its position.
//!
//! Residual (all in the base frame at stage position 0):
//! `r = [p(α, s) − p*; w (u(α) − a*)]`, with `p(α, s) = s·d + base_from_tip(α) · tip_from_point`
//! the point, `u(α)` the point frame's z axis, `p*` and `a*` the target, `d` the stage's unit
//! direction and `w` the axis weight (mm/rad; [`RefineOptions::axis_weight`]). `|u − a*|` is
//! `2 sin(θ/2)` for an axis θ off, so a radian of axis weighs about `w` mm. Without an axis
//! target the axis residual is absent. The cost `½|r|²` is minimised by the bounded
//! Levenberg–Marquardt iteration of the module (angles within ±limit, the stage within its
//! travel), from the seed.
//!
//! Stopping rules, the first that holds: the position error is within
//! [`RefineOptions::position_tolerance`] and the axis within
//! [`RefineOptions::axis_tolerance`]; the projected gradient is stationary to rounding (a
//! local minimum with a non-zero residual, e.g. five constraints on four angles); an accepted
//! step lowers the cost by less than [`RefineOptions::min_relative_gain`] of it; the damping
//! exceeds 1e20 (no step helps); [`RefineOptions::max_iterations`] iterations (rejected steps
//! count). The result is the end point whatever stopped it: the caller judges it by its errors.

use nalgebra::{Isometry3, Translation3, Unit, Vector3};

use super::chain::Problem;
use super::iteration::{Settings, Solver};
use crate::error::KinematicsError;
use crate::forward;
use crate::robot::Robot;

/// A prismatic axis under the robot's base (the insertion stage): at position `s` the base is
/// translated by `s · direction`, the direction given in the base frame at `s = 0`, with
/// `min ≤ s ≤ max` (mm). `min == max` is a fixed base.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PrismaticBase {
    direction: Unit<Vector3<f64>>,
    min: f64,
    max: f64,
}

impl PrismaticBase {
    /// A stage along `direction` (any finite non-zero length; normalised here) with travel
    /// `[min, max]` mm; [`KinematicsError::InvalidTarget`] otherwise.
    pub fn new(direction: Vector3<f64>, min: f64, max: f64) -> Result<Self, KinematicsError> {
        let n = direction.norm();
        if !(n.is_finite() && n > 1e-12) {
            return Err(KinematicsError::InvalidTarget("the stage direction must be a finite, non-zero vector".into()));
        }
        if !(min.is_finite() && max.is_finite() && min <= max) {
            return Err(KinematicsError::InvalidTarget(format!("the stage travel [{min}, {max}] mm is not a range")));
        }
        Ok(Self { direction: Unit::new_unchecked(direction / n), min, max })
    }

    /// A base that does not move (travel [0, 0] along z).
    pub fn fixed() -> Self {
        Self { direction: Vector3::z_axis(), min: 0.0, max: 0.0 }
    }

    pub fn direction(&self) -> &Unit<Vector3<f64>> {
        &self.direction
    }

    /// The travel `(min, max)` (mm).
    pub fn range(&self) -> (f64, f64) {
        (self.min, self.max)
    }

    /// Whether the base can move (`min < max`).
    pub fn moves(&self) -> bool {
        self.max > self.min
    }

    /// The base at stage position `s` in the base frame at 0.
    pub fn base_from_moved_base(&self, s: f64) -> Isometry3<f64> {
        Isometry3::from_parts(Translation3::from(self.direction.into_inner() * s), Default::default())
    }
}

/// What [`refine`] aims at: a point on a frame fixed to the tip and, optionally, the frame's
/// z axis. Positions and directions in the base frame at stage position 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointTarget {
    /// The controlled frame in the tip frame (identity: the tip; `tip_from_tool`: the tool).
    pub tip_from_point: Isometry3<f64>,
    /// Where the frame's origin should be (mm).
    pub position: Vector3<f64>,
    /// Where its z axis should point, if anywhere.
    pub axis: Option<Unit<Vector3<f64>>>,
}

/// Settings of [`refine`]; the defaults are the guided paths' (continuation from a nearby
/// solution, iterated to rounding).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RefineOptions {
    /// Iteration budget, rejected steps included. Default 100.
    pub max_iterations: usize,
    /// Initial Marquardt damping μ, relative to diag(JᵀJ): small for a seed near the solution
    /// (nearly Gauss–Newton steps). Default 1e-3.
    pub initial_damping: f64,
    /// Weight of the axis residual (mm/rad); `None`: the robot's reach (straight length plus the
    /// point's offset from the tip), as the global solves use. Default `None`.
    pub axis_weight: Option<f64>,
    /// Stop when the position error is within this (mm)... Default 1e-9.
    pub position_tolerance: f64,
    /// ...and the axis within this (rad). Default 1e-11.
    pub axis_tolerance: f64,
    /// Stop when an accepted step lowers the cost by less than this fraction of it: the
    /// minimum of a problem with a non-zero residual, reached to rounding. Default 1e-15.
    pub min_relative_gain: f64,
}

impl Default for RefineOptions {
    fn default() -> Self {
        Self {
            max_iterations: 100,
            initial_damping: 1e-3,
            axis_weight: None,
            position_tolerance: 1e-9,
            axis_tolerance: 1e-11,
            min_relative_gain: 1e-15,
        }
    }
}

impl RefineOptions {
    /// The same settings with the axis weighted `weight` mm/rad.
    pub fn with_axis_weight(self, weight: f64) -> Self {
        Self { axis_weight: Some(weight), ..self }
    }
}

/// The end point of [`refine`].
#[derive(Debug, Clone, PartialEq)]
pub struct Refined {
    /// One angle per section (rad), within the limits.
    pub angles: Vec<f64>,
    /// Stage position (mm), within the travel (the seed's, clamped, for a fixed base).
    pub stage: f64,
    /// Distance of the point from the target (mm), by the public forward kinematics.
    pub position_error: f64,
    /// Angle of the frame's z axis from the target axis (rad), when there is one.
    pub axis_error: Option<f64>,
    /// Whether the tolerances of [`RefineOptions`] were met.
    pub converged: bool,
    /// Iterations taken.
    pub iterations: usize,
}

/// Minimises the residual of the module documentation from `seed_angles` (one per section) and
/// `seed_stage` (both clamped into their bounds); the stage is a variable only when `stage`
/// moves. Errors: [`KinematicsError::AngleCount`] for a wrong number of seed angles,
/// [`KinematicsError::NotFinite`] for a non-finite one, [`KinematicsError::InvalidTarget`] for a
/// non-finite target, seed stage or point frame, [`KinematicsError::InvalidOptions`] for bad
/// settings. Not meeting the tolerances is no error: see [`Refined::converged`].
pub fn refine(
    robot: &Robot,
    stage: &PrismaticBase,
    target: &PointTarget,
    options: &RefineOptions,
    seed_angles: &[f64],
    seed_stage: f64,
) -> Result<Refined, KinematicsError> {
    let n = robot.dof();
    if seed_angles.len() != n {
        return Err(KinematicsError::AngleCount { expected: n, got: seed_angles.len() });
    }
    if let Some(i) = seed_angles.iter().position(|a| !a.is_finite()) {
        return Err(KinematicsError::NotFinite { index: i + 1 });
    }
    let bad_target = |what: &str| Err(KinematicsError::InvalidTarget(what.into()));
    if !seed_stage.is_finite() {
        return bad_target("the seed stage position is not finite");
    }
    if !target.position.iter().all(|v| v.is_finite()) {
        return bad_target("the position is not finite");
    }
    let point = &target.tip_from_point;
    if !(point.translation.vector.iter().all(|v| v.is_finite()) && point.rotation.coords.iter().all(|v| v.is_finite()))
    {
        return bad_target("the point frame is not finite");
    }
    if target.axis.is_some_and(|a| !a.iter().all(|v| v.is_finite())) {
        return bad_target("the axis is not finite");
    }
    let bad = |what: &str| Err(KinematicsError::InvalidOptions(what.into()));
    if options.max_iterations == 0 {
        return bad("max_iterations must be at least 1");
    }
    if !(options.initial_damping.is_finite() && options.initial_damping > 0.0) {
        return bad("initial_damping must be a positive number");
    }
    if options.axis_weight.is_some_and(|w| !(w.is_finite() && w > 0.0)) {
        return bad("axis_weight must be a positive number of mm/rad");
    }
    let positive = |v: f64| v.is_finite() && v >= 0.0;
    if !(positive(options.position_tolerance) && positive(options.axis_tolerance)) {
        return bad("the tolerances must be finite and ≥ 0");
    }
    if !(positive(options.min_relative_gain) && options.min_relative_gain < 1.0) {
        return bad("min_relative_gain must be in [0, 1)");
    }

    let (lo, hi) = stage.range();
    let seed_stage = seed_stage.clamp(lo, hi);
    // A fixed base is a target moved by the (clamped) seed's stage offset, no extra variable.
    let base_shift = if stage.moves() { Vector3::zeros() } else { stage.direction().into_inner() * seed_stage };
    let mut problem = Problem::new(robot, target.tip_from_point, target.position - base_shift);
    problem.axis = target.axis.map(|a| (a.into_inner(), 0.0));
    if let Some(w) = options.axis_weight {
        problem.axis_scale = w;
    }
    if stage.moves() {
        problem.stage = Some((stage.direction().into_inner(), lo, hi));
    }
    let settings = Settings {
        max_iterations: options.max_iterations,
        initial_damping: options.initial_damping,
        position_goal: options.position_tolerance,
        axis_goal: options.axis_tolerance,
        stall: options.min_relative_gain,
        adapt_cone: false,
        stop_on_clamped_step: false,
    };
    let mut solver = Solver::new(&problem, settings);
    let mut start = seed_angles.to_vec();
    if stage.moves() {
        start.push(seed_stage);
    }
    solver.run_start(&start);
    let x = &solver.current.angles;
    let angles = x[..n].to_vec();
    let s = if stage.moves() { x[n] } else { seed_stage };
    let frame =
        stage.base_from_moved_base(s) * forward::base_from_tip_unchecked(robot, &angles) * target.tip_from_point;
    let position_error = (frame.translation.vector - target.position).norm();
    let axis_error = target.axis.map(|a| {
        let u = forward::z_axis(&frame);
        a.cross(&u).norm().atan2(a.dot(&u))
    });
    let converged =
        position_error <= options.position_tolerance && axis_error.is_none_or(|t| t <= options.axis_tolerance);
    Ok(Refined { angles, stage: s, position_error, axis_error, converged, iterations: solver.iterations })
}
