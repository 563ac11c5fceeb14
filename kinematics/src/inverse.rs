//! Inverse kinematics: tool or tip position targets, optionally with an axis cone.
//!
//! The solver is a bounded Levenberg–Marquardt iteration on the position residual (mm) plus,
//! when a tool-axis cone is given, an axis residual scaled to mm by the robot's length: first
//! `u − a` (aim at the target axis: a zero-residual problem for targets the robot meets
//! exactly), then, if that stalls, the axis's angle beyond the cone, weighted up tenfold at
//! each further stall. Box constraints (the section limits) are handled by
//! projection with an active set: a section at its limit whose gradient pushes further out is
//! held there for the step. The Jacobian is the analytic one of
//! [`forward::point_jacobian`](crate::forward::point_jacobian), evaluated here into buffers
//! allocated once per solve so that the iteration itself does not allocate.
//!
//! Starts are deterministic: the caller's seed (for [`solve_from`]), then the straight robot,
//! then points of a Halton sequence over the limit box. Nothing depends on the clock or on
//! threads, so the same input gives the same output bit for bit.
//!
//! ```
//! # use kinematics::{forward, inverse::{solve, IkFrame, IkOptions, IkTarget}};
//! # let robot = kinematics::parse_robot(include_str!("../../scenes/robots/cruciform.yaml"),
//! #     std::path::Path::new("cruciform.yaml")).unwrap();
//! // A reachable tool pose, and its axis with a 5° cone.
//! let pose = forward::base_from_tool(&robot, &[0.3, -0.5, 0.8, 0.2]).unwrap();
//! let target = IkTarget::position(pose.translation.vector, IkFrame::Tool)
//!     .with_axis(forward::z_axis(&pose), 5f64.to_radians());
//! let solution = solve(&robot, &target, &IkOptions::default()).unwrap();
//! assert!(solution.position_error <= 1e-6);
//! assert!(solution.axis_error.unwrap() <= 5f64.to_radians() + 1e-9);
//! ```

use nalgebra::{Isometry3, Vector3};

use crate::error::KinematicsError;
use crate::forward;
use crate::robot::Robot;
use crate::small_angle::{sinc, sinc_derivative, versine_ratio, versine_ratio_derivative};

/// Which frame of the robot the target is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IkFrame {
    /// The tip frame (distal face of the last connector).
    Tip,
    /// The tool frame, `tip · tip_from_tool`; the robot must define a tool.
    Tool,
}

/// What the frame should reach.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkTarget {
    /// Position of the frame's origin in the base frame (mm).
    pub position: Vector3<f64>,
    pub frame: IkFrame,
    /// Optional direction for the frame's z axis (any non-zero length) and the half-angle of
    /// the cone around it that the solution's axis must lie in (rad, ≥ 0).
    pub axis: Option<(Vector3<f64>, f64)>,
}

impl IkTarget {
    /// A position-only target.
    pub fn position(position: Vector3<f64>, frame: IkFrame) -> Self {
        Self { position, frame, axis: None }
    }

    /// The same target with an axis cone of half-angle `cone` (rad) around `axis`.
    pub fn with_axis(self, axis: Vector3<f64>, cone: f64) -> Self {
        Self { axis: Some((axis, cone)), ..self }
    }
}

/// Solver settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkOptions {
    /// Largest accepted position error (mm).
    pub position_tolerance: f64,
    /// Slack on the axis cone (rad): the axis is accepted within `cone + axis_tolerance`, so
    /// that a zero cone (exact axis) can be met in floating point.
    pub axis_tolerance: f64,
    /// Iterations per start.
    pub max_iterations: usize,
    /// Number of generated starts: the straight robot, then `starts − 1` Halton points.
    pub starts: usize,
}

impl Default for IkOptions {
    fn default() -> Self {
        Self { position_tolerance: 1e-6, axis_tolerance: 1e-9, max_iterations: 100, starts: 48 }
    }
}

/// A configuration that meets the target.
#[derive(Debug, Clone, PartialEq)]
pub struct IkSolution {
    /// One angle per section (rad), within the limits.
    pub angles: Vec<f64>,
    /// Distance of the frame's origin from the target position (mm).
    pub position_error: f64,
    /// Angle between the frame's z axis and the target axis (rad), when an axis was given.
    pub axis_error: Option<f64>,
}

/// Solves from the built-in starts; returns the first configuration found that meets the target.
///
/// Errors: [`KinematicsError::NoTool`] for a tool target on a robot without tool,
/// [`KinematicsError::InvalidTarget`] for non-finite or degenerate targets,
/// [`KinematicsError::InvalidOptions`] for bad settings, and [`KinematicsError::Unreachable`]
/// when no start meets the target. Its `distance` is the position error of `best_angles`: the
/// end points of all starts are ranked by position error plus cone violation (in mm), the best
/// few are iterated to convergence with the cone nearly hard, and the closest one that meets
/// the cone is reported; when none meets it (`what` then says so), the closest of all. It is
/// the best found, not a proven minimum distance to the workspace.
pub fn solve(robot: &Robot, target: &IkTarget, options: &IkOptions) -> Result<IkSolution, KinematicsError> {
    run(robot, target, options, None, false).map(|mut v| v.swap_remove(0))
}

/// As [`solve`], but tries `seed_angles` (clamped into the limits) before the built-in starts,
/// so that a solution near the current configuration is preferred.
pub fn solve_from(
    robot: &Robot,
    target: &IkTarget,
    options: &IkOptions,
    seed_angles: &[f64],
) -> Result<IkSolution, KinematicsError> {
    run(robot, target, options, Some(seed_angles), false).map(|mut v| v.swap_remove(0))
}

/// Every distinct solution found from all built-in starts, in the order of the starts; two
/// solutions are distinct when their angles differ by more than [`DISTINCT_ANGLES`] rad in
/// the max norm. Fails as [`solve`] does when no start meets the target.
pub fn solve_all(robot: &Robot, target: &IkTarget, options: &IkOptions) -> Result<Vec<IkSolution>, KinematicsError> {
    run(robot, target, options, None, true)
}

/// Max-norm distance (rad) below which [`solve_all`] treats two solutions as the same.
pub const DISTINCT_ANGLES: f64 = 1e-3;

/// The checked problem.
struct Problem<'a> {
    robot: &'a Robot,
    tip_from_point: Isometry3<f64>,
    links: Vec<Link>,
    /// The frame's origin and z axis in the tip frame.
    tool_offset: Vector3<f64>,
    tool_axis: Vector3<f64>,
    target: Vector3<f64>,
    /// Unit axis and cone half-angle.
    axis: Option<(Vector3<f64>, f64)>,
    /// Scale of the axis residual (mm/rad): the robot's reach, so that a radian of axis weighs
    /// about as much as the tip's motion it takes.
    axis_scale: f64,
}

fn check<'a>(robot: &'a Robot, target: &IkTarget, options: &IkOptions) -> Result<Problem<'a>, KinematicsError> {
    let tip_from_point = match target.frame {
        IkFrame::Tip => Isometry3::identity(),
        IkFrame::Tool => *robot.tip_from_tool().ok_or(KinematicsError::NoTool)?,
    };
    if !target.position.iter().all(|v| v.is_finite()) {
        return Err(KinematicsError::InvalidTarget("the position is not finite".into()));
    }
    let axis = match target.axis {
        None => None,
        Some((a, cone)) => {
            let n = a.norm();
            if !(n.is_finite() && n > 1e-12) {
                return Err(KinematicsError::InvalidTarget("the axis must be a finite, non-zero vector".into()));
            }
            if !(cone.is_finite() && cone >= 0.0) {
                return Err(KinematicsError::InvalidTarget("the axis cone must be a finite angle ≥ 0".into()));
            }
            Some((a / n, cone))
        }
    };
    let bad = |what: &str| Err(KinematicsError::InvalidOptions(what.into()));
    if !(options.position_tolerance.is_finite() && options.position_tolerance > 0.0) {
        return bad("position_tolerance must be a positive number of mm");
    }
    if !(options.axis_tolerance.is_finite() && options.axis_tolerance >= 0.0) {
        return bad("axis_tolerance must be a finite angle ≥ 0");
    }
    if options.max_iterations == 0 || options.starts == 0 {
        return bad("max_iterations and starts must be at least 1");
    }
    let axis_scale = robot.straight_length() + tip_from_point.translation.vector.norm();
    let links = robot
        .sections()
        .iter()
        .map(|s| Link { arc_length: s.arc_length, connector: s.connector, plane: s.plane.sin_cos() })
        .collect();
    Ok(Problem {
        robot,
        tip_from_point,
        links,
        tool_offset: tip_from_point.translation.vector,
        tool_axis: tip_from_point.rotation * Vector3::z(),
        target: target.position,
        axis,
        axis_scale,
    })
}

/// The end point of one start.
#[derive(Clone)]
struct Candidate {
    angles: Vec<f64>,
    position_error: f64,
    axis_error: Option<f64>,
    meets_cone: bool,
    solved: bool,
}

fn run(
    robot: &Robot,
    target: &IkTarget,
    options: &IkOptions,
    seed: Option<&[f64]>,
    all: bool,
) -> Result<Vec<IkSolution>, KinematicsError> {
    let problem = check(robot, target, options)?;
    let n = robot.dof();
    if let Some(seed) = seed {
        if seed.len() != n {
            return Err(KinematicsError::AngleCount { expected: n, got: seed.len() });
        }
        if let Some(i) = seed.iter().position(|a| !a.is_finite()) {
            return Err(KinematicsError::NotFinite { index: i + 1 });
        }
    }
    let mut solver = Solver::new(&problem, options);
    let halton = Halton::new(n);
    let mut start = vec![0.0; n];
    let mut solutions: Vec<IkSolution> = Vec::new();
    let mut ends: Vec<Candidate> = Vec::new();
    let total = options.starts + usize::from(seed.is_some());
    for k in 0..total {
        match (seed, k) {
            (Some(s), 0) => start.copy_from_slice(s),
            _ => {
                let index = k - usize::from(seed.is_some());
                if index == 0 {
                    start.fill(0.0);
                } else {
                    halton.point(index, &mut start);
                    for (a, s) in start.iter_mut().zip(robot.sections()) {
                        *a = (2.0 * *a - 1.0) * s.limit;
                    }
                }
            }
        }
        let c = solver.run_start(&start);
        if c.solved {
            let distinct = solutions.iter().all(|s| max_norm_distance(&s.angles, &c.angles) > DISTINCT_ANGLES);
            if distinct {
                solutions.push(IkSolution {
                    angles: c.angles.clone(),
                    position_error: c.position_error,
                    axis_error: c.axis_error,
                });
            }
            if !all {
                return Ok(solutions);
            }
        }
        if solutions.is_empty() {
            ends.push(c);
        }
    }
    if !solutions.is_empty() {
        return Ok(solutions);
    }
    // Starts give up when they crawl, and with a cone they trade it against the position.
    // Polish the most promising end points (position error plus the cone violation in mm) with
    // the cone nearly hard and no giving up, then report the closest one that meets the cone.
    let cone = problem.axis.map_or(0.0, |(_, c)| c);
    let merit = |c: &Candidate| c.position_error + problem.axis_scale * (c.axis_error.unwrap_or(0.0) - cone).max(0.0);
    ends.sort_by(|a, b| merit(a).total_cmp(&merit(b)));
    ends.truncate(POLISHED_ENDS);
    solver.polish = true;
    let mut best: Option<Candidate> = None;
    for end in &ends {
        let polished = solver.run_start(&end.angles);
        if polished.solved {
            return Ok(vec![IkSolution {
                angles: polished.angles,
                position_error: polished.position_error,
                axis_error: polished.axis_error,
            }]);
        }
        for c in [polished, end.clone()] {
            let key = |c: &Candidate| (c.meets_cone, -c.position_error);
            if best.as_ref().is_none_or(|b| key(&c) > key(b)) {
                best = Some(c);
            }
        }
    }
    let best = best.ok_or_else(|| KinematicsError::InvalidOptions("no starts".into()))?;
    let p = target.position;
    let frame = match target.frame {
        IkFrame::Tip => "tip",
        IkFrame::Tool => "tool",
    };
    let mut what = format!("{frame} position [{:.3}, {:.3}, {:.3}] mm", p.x, p.y, p.z);
    if let Some((_, cone)) = problem.axis {
        what += &format!(" with its axis within {:.3}° of the target axis", cone.to_degrees());
        if !best.meets_cone {
            what += " (no configuration found meets the axis cone)";
        }
    }
    Err(KinematicsError::Unreachable { what, distance: best.position_error, best_angles: best.angles })
}

fn max_norm_distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

/// The frame's position and axis with their Jacobians, and the residual built from them.
#[derive(Clone)]
struct State {
    angles: Vec<f64>,
    position: Vector3<f64>,
    axis: Vector3<f64>,
    /// ∂position/∂α_j.
    jp: Vec<Vector3<f64>>,
    /// ∂axis/∂α_j.
    ju: Vec<Vector3<f64>>,
    /// Position residual (mm).
    rp: Vector3<f64>,
    /// Axis residual (mm-scaled) and its columns ∂/∂α_j: the vector `u − a` when aiming at
    /// the target axis `a`, else the angle beyond the slack in the first component.
    ra: Vector3<f64>,
    ja: Vec<Vector3<f64>>,
    position_error: f64,
    axis_error: Option<f64>,
    cost: f64,
}

impl State {
    fn new(n: usize) -> Self {
        Self {
            angles: vec![0.0; n],
            position: Vector3::zeros(),
            axis: Vector3::z(),
            jp: vec![Vector3::zeros(); n],
            ju: vec![Vector3::zeros(); n],
            rp: Vector3::zeros(),
            ra: Vector3::zeros(),
            ja: vec![Vector3::zeros(); n],
            position_error: 0.0,
            axis_error: None,
            cost: 0.0,
        }
    }
}

/// One section's constants for [`evaluate`].
struct Link {
    arc_length: f64,
    connector: f64,
    /// sin φ, cos φ of the bending plane.
    plane: (f64, f64),
}

/// Below this |α| the arc ratios come from the series in [`small_angle`](crate::small_angle).
const SERIES_BELOW: f64 = 1e-3;

/// Forward kinematics and Jacobian of `problem`'s frame into `state` at `state.angles`: the
/// formulas of [`section`](crate::section) and
/// [`forward::point_jacobian`](crate::forward::point_jacobian) (they agree to rounding, see the
/// tests), with one `sin_cos` per section and rotation matrices instead of quaternions, and no
/// allocation.
fn evaluate(problem: &Problem, state: &mut State) {
    // The base-frame columns of the current section's base rotation.
    let (mut r0, mut r1, mut r2) = (Vector3::x(), Vector3::y(), Vector3::z());
    let mut pos = Vector3::zeros();
    for (j, (link, &a)) in problem.links.iter().zip(&state.angles).enumerate() {
        let (sp, cp) = link.plane;
        let (sh, ch) = (0.5 * a).sin_cos();
        let (sin, vers) = (2.0 * sh * ch, 2.0 * sh * sh); // sin α, 1 − cos α
        let cos = 1.0 - vers;
        // sin α / α, (1 − cos α) / α and their derivatives.
        let (sinc, vr, dsinc, dvr) = if a.abs() < SERIES_BELOW {
            (sinc(a), versine_ratio(a), sinc_derivative(a), versine_ratio_derivative(a))
        } else {
            let inv = 1.0 / a;
            (sin * inv, vers * inv, (a * cos - sin) * inv * inv, (a * sin - vers) * inv * inv)
        };
        let s = link.arc_length;
        // Bending direction d = R (cos φ, sin φ, 0) and axis w = R (−sin φ, cos φ, 0).
        let d = r0 * cp + r1 * sp;
        let w = r1 * cp - r0 * sp;
        let e = pos + d * (s * vr) + r2 * (s * sinc);
        state.ju[j] = w;
        // The column is R·ė + w × (p − e); p is not known yet, so keep R·ė − w × e.
        state.jp[j] = d * (s * dvr) + r2 * (s * dsinc) - w.cross(&e);
        // R · Rot(k, α) with k = (−sin φ, cos φ, 0), column by column (Rodrigues: I + sin α [k]×
        // + (1 − cos α)(k kᵀ − I)).
        let n0 = r0 * cos - r2 * (sin * cp) - w * (vers * sp);
        let n1 = r1 * cos - r2 * (sin * sp) + w * (vers * cp);
        let n2 = r2 * cos + d * sin;
        (r0, r1, r2) = (n0, n1, n2);
        pos = e + r2 * link.connector;
    }
    let t = problem.tool_offset;
    let p = pos + r0 * t.x + r1 * t.y + r2 * t.z;
    let k = problem.tool_axis;
    let u = r0 * k.x + r1 * k.y + r2 * k.z;
    for (jp, ju) in state.jp.iter_mut().zip(state.ju.iter_mut()) {
        *jp += ju.cross(&p);
        *ju = ju.cross(&u);
    }
    state.position = p;
    state.axis = u;
}

/// Residual and cost of `state` for the axis weight `weight` (mm/rad), penalising the axis's
/// angle beyond `slack` (rad) from the target axis.
fn residual(problem: &Problem, state: &mut State, weight: f64, slack: f64) {
    state.rp = state.position - problem.target;
    state.position_error = state.rp.norm();
    state.ra = Vector3::zeros();
    state.ja.fill(Vector3::zeros());
    state.axis_error = None;
    if let Some((a, _)) = problem.axis {
        let u = state.axis;
        let c = a.cross(&u);
        let s = c.norm();
        let theta = s.atan2(a.dot(&u));
        state.axis_error = Some(theta);
        if slack <= 0.0 {
            // Aiming at the axis: u − a, of length 2 sin(θ/2), rises monotonically over [0, π]
            // (|a × u| = sin θ would pull an axis past 90° toward −a) and is smooth through
            // θ = 0, where a scalar angle residual is not (its gradient direction spins there).
            state.ra = weight * (u - a);
            for (ja, ju) in state.ja.iter_mut().zip(&state.ju) {
                *ja = weight * ju;
            }
        } else if theta > slack {
            // dθ = tᵀ du with t the unit tangent at u pointing away from a.
            let t = if s > 1e-12 {
                c.cross(&u) / s
            } else {
                // Antiparallel: every direction leads back toward a; take one.
                let o = if u.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
                u.cross(&o).normalize()
            };
            state.ra = Vector3::new(weight * (theta - slack), 0.0, 0.0);
            for (ja, ju) in state.ja.iter_mut().zip(&state.ju) {
                *ja = Vector3::new(weight * t.dot(ju), 0.0, 0.0);
            }
        }
    }
    state.cost = 0.5 * (state.rp.norm_squared() + state.ra.norm_squared());
}

/// One solve's buffers and settings.
struct Solver<'a> {
    problem: &'a Problem<'a>,
    options: &'a IkOptions,
    lo: Vec<f64>,
    hi: Vec<f64>,
    current: State,
    trial: State,
    gradient: Vec<f64>,
    normal: Vec<f64>,
    step: Vec<f64>,
    free: Vec<bool>,
    /// Axis residual weight (mm/rad) and the slack (rad) it applies beyond.
    weight: f64,
    /// Iterate to convergence, without giving up on a slow start (for the unreachable report).
    polish: bool,
    slack: f64,
    /// The free sections, their damped matrix's Cholesky factor and the solved step.
    index: Vec<usize>,
    factor: Vec<f64>,
    solution: Vec<f64>,
}

/// Initial Marquardt damping.
const MU_START: f64 = 0.1;

/// Smallest factor by which a good step shrinks the damping.
const MU_SHRINK: f64 = 0.1;

/// Relative cost decrease of an accepted step below which a start counts as stalled.
const STALL: f64 = 1e-4;

/// End points polished for the report of an unreachable target.
const POLISHED_ENDS: usize = 8;

/// Axis weight of a polish, as a multiple of the base weight.
const POLISH_WEIGHT: f64 = 1e3;

/// Largest axis weight, as a multiple of the base weight: past it the cone is as hard as the
/// solver needs for the unreachable report.
const MAX_WEIGHT_GROWTH: f64 = 1e6;

impl<'a> Solver<'a> {
    fn new(problem: &'a Problem<'a>, options: &'a IkOptions) -> Self {
        let n = problem.robot.dof();
        let hi: Vec<f64> = problem.robot.sections().iter().map(|s| s.limit).collect();
        Self {
            problem,
            options,
            lo: hi.iter().map(|h| -h).collect(),
            hi,
            current: State::new(n),
            trial: State::new(n),
            gradient: vec![0.0; n],
            normal: vec![0.0; n * n],
            step: vec![0.0; n],
            free: vec![true; n],
            weight: problem.axis_scale,
            polish: false,
            slack: 0.0,
            index: Vec::with_capacity(n),
            factor: vec![0.0; n * n],
            solution: vec![0.0; n],
        }
    }

    /// Stops the iteration with half the tolerances as margin: the result is judged on the
    /// public forward kinematics, which agree with [`evaluate`] only to rounding.
    fn solved(&self, s: &State) -> bool {
        s.position_error <= 0.5 * self.options.position_tolerance && self.meets_cone(s.axis_error, 0.5)
    }

    fn meets_cone(&self, axis_error: Option<f64>, margin: f64) -> bool {
        match (self.problem.axis, axis_error) {
            (Some((_, cone)), Some(theta)) => theta <= cone + margin * self.options.axis_tolerance,
            _ => true,
        }
    }

    fn run_start(&mut self, start: &[f64]) -> Candidate {
        let n = start.len();
        for (i, a) in self.current.angles.iter_mut().enumerate() {
            *a = start[i].clamp(self.lo[i], self.hi[i]);
        }
        // Aim at the target axis itself first: for a target the robot can meet exactly this is
        // a zero-residual problem, which converges fast; only if that stalls is the cone's
        // slack given. A polish starts from a stalled end point, so it keeps the cone's slack
        // and a heavy weight: the closest point that meets the cone is what it is after.
        self.weight = self.problem.axis_scale;
        self.slack = 0.0;
        if self.polish {
            if let Some((_, cone)) = self.problem.axis {
                // A hair inside the cone, so that the penalty's equilibrium (a violation of
                // about 1e-7 rad at this weight) still meets it.
                self.slack = (cone - 1e-6).max(0.0);
                self.weight *= POLISH_WEIGHT;
            }
        }
        evaluate(self.problem, &mut self.current);
        residual(self.problem, &mut self.current, self.weight, self.slack);
        // Marquardt damping μ·diag(A): dimensionless, so it survives changes of the axis weight.
        let mut mu = MU_START;
        let mut nu = 2.0;
        for _ in 0..self.options.max_iterations {
            if self.solved(&self.current) {
                break;
            }
            let c = &self.current;
            // Gradient and Gauss–Newton matrix of the cost.
            for i in 0..n {
                self.gradient[i] = c.jp[i].dot(&c.rp) + c.ja[i].dot(&c.ra);
                for k in 0..=i {
                    let v = c.jp[i].dot(&c.jp[k]) + c.ja[i].dot(&c.ja[k]);
                    self.normal[i * n + k] = v;
                    self.normal[k * n + i] = v;
                }
            }
            // Active set: a section at its limit whose descent direction points out stays put.
            let mut any_free = false;
            let mut gmax: f64 = 0.0;
            for i in 0..n {
                let g = self.gradient[i];
                let a = c.angles[i];
                self.free[i] = !((a >= self.hi[i] && g < 0.0) || (a <= self.lo[i] && g > 0.0));
                if self.free[i] {
                    any_free = true;
                    gmax = gmax.max(g.abs());
                }
            }
            let dmax = (0..n).map(|i| self.normal[i * n + i]).fold(0.0, f64::max);
            // Stationary (a local minimum, or a saddle such as the straight robot below a
            // target on its axis): tighten the cone if it is what is not met, else give up.
            let stationary = !any_free || gmax <= 1e-14 * (1.0 + dmax) * (1.0 + c.cost.sqrt());
            if stationary {
                if self.tighten(&mut mu) {
                    continue;
                }
                break;
            }
            if !self.lm_step(mu, dmax) {
                mu *= nu;
                nu *= 2.0;
                continue;
            }
            // Predicted decrease from the linear model with the clamped step.
            let c = &self.current;
            let mut moved: f64 = 0.0;
            for i in 0..n {
                let a = (c.angles[i] + self.step[i]).clamp(self.lo[i], self.hi[i]);
                self.step[i] = a - c.angles[i];
                self.trial.angles[i] = a;
                moved = moved.max(self.step[i].abs());
            }
            let mut lp = c.rp;
            let mut la = c.ra;
            for i in 0..n {
                lp += c.jp[i] * self.step[i];
                la += c.ja[i] * self.step[i];
            }
            let predicted = c.cost - 0.5 * (lp.norm_squared() + la.norm_squared());
            if moved <= 1e-15 || predicted.is_nan() || predicted <= 0.0 {
                // The step vanishes or cannot reduce the cost: converged as far as it goes.
                if self.tighten(&mut mu) {
                    continue;
                }
                break;
            }
            evaluate(self.problem, &mut self.trial);
            residual(self.problem, &mut self.trial, self.weight, self.slack);
            let rho = (c.cost - self.trial.cost) / predicted;
            if rho > 0.0 {
                let gain = c.cost - self.trial.cost;
                let stalled = gain < STALL * c.cost;
                std::mem::swap(&mut self.current, &mut self.trial);
                mu *= (1.0 - (2.0 * rho - 1.0).powi(3)).max(MU_SHRINK);
                mu = mu.max(1e-15);
                nu = 2.0;
                // A zero-residual solve gains fast; a crawl means a local minimum (or a cone
                // against the position): change the problem or try the next start.
                if stalled && !self.polish && !self.solved(&self.current) {
                    if self.tighten(&mut mu) {
                        continue;
                    }
                    break;
                }
            } else {
                mu *= nu;
                nu *= 2.0;
                if mu > 1e20 {
                    if self.tighten(&mut mu) {
                        continue;
                    }
                    break;
                }
            }
        }
        let angles = self.current.angles.clone();
        let frame = forward::base_from_tip_unchecked(self.problem.robot, &angles) * self.problem.tip_from_point;
        let position_error = (frame.translation.vector - self.problem.target).norm();
        let axis_error = self.problem.axis.map(|(a, _)| {
            let u = forward::z_axis(&frame);
            a.cross(&u).norm().atan2(a.dot(&u))
        });
        let meets_cone = self.meets_cone(axis_error, 1.0);
        Candidate {
            angles,
            position_error,
            axis_error,
            meets_cone,
            solved: meets_cone && position_error <= self.options.position_tolerance,
        }
    }

    /// When a start stalls short of the target: first lets the axis use the cone's slack, then
    /// weighs a violated cone ten times more at each stall, so that the start moves toward the
    /// closest point that meets it; false when there is nothing left to change.
    fn tighten(&mut self, mu: &mut f64) -> bool {
        let Some((_, cone)) = self.problem.axis else { return false };
        if self.slack < cone {
            self.slack = cone;
        } else if self.meets_cone(self.current.axis_error, 1.0)
            || self.weight >= self.problem.axis_scale * MAX_WEIGHT_GROWTH
        {
            return false;
        } else {
            self.weight *= 10.0;
        }
        residual(self.problem, &mut self.current, self.weight, self.slack);
        *mu = MU_START;
        true
    }

    /// Solves (A + μ (diag A + ε)) δ = −g over the free sections into `step` (zero for the
    /// held ones) by a dense Cholesky factorisation; false when the damped matrix is not
    /// positive definite.
    fn lm_step(&mut self, mu: f64, dmax: f64) -> bool {
        let n = self.step.len();
        self.index.clear();
        self.index.extend((0..n).filter(|&i| self.free[i]));
        let (idx, m, l) = (&self.index, self.index.len(), &mut self.factor);
        for (a, &i) in idx.iter().enumerate() {
            for (b, &k) in idx.iter().enumerate() {
                l[a * m + b] = self.normal[i * n + k];
            }
            // ε keeps a section with no effect (a zero column) from making A singular.
            l[a * m + a] += mu * (self.normal[i * n + i] + 1e-9 * dmax + 1e-300);
        }
        for a in 0..m {
            for b in 0..=a {
                let mut s = l[a * m + b];
                for k in 0..b {
                    s -= l[a * m + k] * l[b * m + k];
                }
                if a == b {
                    if s.is_nan() || s <= 0.0 {
                        return false;
                    }
                    // The diagonal holds 1/L_aa: multiplications instead of divisions later.
                    l[a * m + a] = 1.0 / s.sqrt();
                } else {
                    l[a * m + b] = s * l[b * m + b];
                }
            }
        }
        let y = &mut self.solution;
        for a in 0..m {
            let mut s = -self.gradient[idx[a]];
            for k in 0..a {
                s -= l[a * m + k] * y[k];
            }
            y[a] = s * l[a * m + a];
        }
        for a in (0..m).rev() {
            let mut s = y[a];
            for k in a + 1..m {
                s -= l[k * m + a] * y[k];
            }
            y[a] = s * l[a * m + a];
        }
        self.step.fill(0.0);
        for (a, &i) in idx.iter().enumerate() {
            self.step[i] = y[a];
        }
        true
    }
}

/// The Halton sequence in one prime base per dimension: evenly spread, fixed starts.
struct Halton {
    bases: Vec<u64>,
}

impl Halton {
    fn new(dims: usize) -> Self {
        let mut bases = Vec::with_capacity(dims);
        let mut candidate = 2u64;
        while bases.len() < dims {
            if (2..candidate).take_while(|d| d * d <= candidate).all(|d| candidate % d != 0) {
                bases.push(candidate);
            }
            candidate += 1;
        }
        Self { bases }
    }

    /// Point `index` (≥ 1) in the unit cube.
    fn point(&self, index: usize, out: &mut [f64]) {
        for (o, &b) in out.iter_mut().zip(&self.bases) {
            let mut i = index as u64;
            let mut f = 1.0;
            let mut r = 0.0;
            while i > 0 {
                f /= b as f64;
                r += f * (i % b) as f64;
                i /= b;
            }
            *o = r;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::forward;
    use crate::robot::Section;

    fn robot(tool: bool) -> Robot {
        let section = |plane: f64, connector: f64| Section {
            arc_length: 50.0,
            connector,
            plane,
            limit: 85f64.to_radians(),
            spans: 1,
            sheet_thickness: 0.3,
            sheet_width: 16.0,
            body_radius: 21.0,
        };
        let sections = vec![section(0.0, 10.0), section(1.2, 14.0), section(0.3, 10.0)];
        let cables = (0..3)
            .map(|i| crate::robot::Cable {
                name: format!("c{i}"),
                section: i,
                angle: sections[i].plane,
                radius: 15.0,
                drive: None,
            })
            .collect();
        let tool = tool.then(|| {
            Isometry3::from_parts(
                nalgebra::Translation3::new(1.0, -2.0, 15.0),
                nalgebra::UnitQuaternion::from_euler_angles(0.2, -0.1, 0.4),
            )
        });
        Robot::new("test", sections, cables, tool).unwrap()
    }

    #[test]
    fn internal_jacobian_matches_forward_point_jacobian() {
        let r = robot(true);
        let tool = *r.tip_from_tool().unwrap();
        let target = IkTarget::position(Vector3::zeros(), IkFrame::Tool).with_axis(Vector3::z(), 0.0);
        let problem = check(&r, &target, &IkOptions::default()).unwrap();
        let mut s = State::new(3);
        for angles in [[0.0, 0.0, 0.0], [0.4, -1.1, 1.4], [-1.48, 1e-5, -0.2]] {
            s.angles.copy_from_slice(&angles);
            evaluate(&problem, &mut s);
            let reference = forward::point_jacobian(&r, &angles, &tool).unwrap();
            // Different but equivalent formulas: equal to rounding.
            assert!((s.position - reference.base_from_point.translation.vector).norm() < 1e-12);
            assert!((s.axis - forward::z_axis(&reference.base_from_point)).norm() < 1e-14);
            for j in 0..3 {
                let dp = (s.jp[j] - reference.position.column(j)).norm();
                let du = (s.ju[j] - reference.axis.column(j)).norm();
                assert!(dp < 1e-11 && du < 1e-14, "column {j}: {dp} {du}");
            }
        }
    }

    #[test]
    fn axis_residual_gradient_matches_central_difference() {
        let r = robot(false);
        let target = IkTarget::position(Vector3::zeros(), IkFrame::Tip).with_axis(Vector3::new(1.0, 0.2, 0.1), 0.1);
        let problem = check(&r, &target, &IkOptions::default()).unwrap();
        let base = [0.3, -0.7, 0.5];
        let mut s = State::new(3);
        s.angles.copy_from_slice(&base);
        evaluate(&problem, &mut s);
        residual(&problem, &mut s, 2.0, 0.1);
        assert!(s.ra.x > 0.0);
        let h = 1e-6;
        for j in 0..3 {
            let f = |d: f64| {
                let mut t = State::new(3);
                t.angles.copy_from_slice(&base);
                t.angles[j] += d;
                evaluate(&problem, &mut t);
                residual(&problem, &mut t, 2.0, 0.1);
                t.ra.x
            };
            let fd = (f(h) - f(-h)) / (2.0 * h);
            assert!((fd - s.ja[j].x).abs() < 1e-7, "{j}: {fd} vs {}", s.ja[j].x);
        }
    }

    #[test]
    fn halton_is_the_radical_inverse() {
        let h = Halton::new(3);
        assert_eq!(h.bases, vec![2, 3, 5]);
        let mut p = [0.0; 3];
        h.point(6, &mut p);
        // 6 = 110₂ → 0.011₂ = 3/8; 6 = 20₃ → 0.02₃ = 2/9; 6 = 11₅ → 0.11₅ = 6/25.
        for (got, want) in p.iter().zip([3.0 / 8.0, 2.0 / 9.0, 6.0 / 25.0]) {
            assert!((got - want).abs() < 1e-15);
        }
    }
}
