//! Workspace analysis: exact reachable bounds of the tip and cable-length ranges.
//!
//! - [`tip_bounds`], [`tool_bounds`], [`point_bounds`]: the smallest axis-aligned box (base frame)
//!   holding every position a point fixed to the tip can reach over the box of angle limits, with
//!   the angles where each face is touched. Candidates on a grid (which holds all 3^N
//!   combinations of {−limit, 0, +limit}) seed a box-constrained projected-Newton refinement on
//!   the exact Jacobian, run to the first-order (KKT) conditions; every extreme reports its KKT
//!   residual so the caller can see that it is a true constrained optimum. The refinement is
//!   local: an extreme is global when some candidate lies in its basin, which the default grid
//!   (21 levels per angle for 2 sections, 11 for 4) gives for the robot files here; the tests
//!   compare it with a search of several times the effort.
//! - [`cable_ranges`]: each cable's exact length range. A cable's length is a sum of 1-D functions,
//!   one per section it passes, so its extremes are sums of per-section 1-D extremes (endpoints and
//!   interior critical points found by bracketing and bisection on the exact derivative).
//! - [`sample_points`], [`grid_points`], [`random_points`]: a deterministic point cloud (its CSV
//!   and SVG plot are written by the program, `swabplan workspace`).
//!
//! Units: millimetres and radians.

use nalgebra::{DMatrix, DVector, Isometry3, Point3};
use thiserror::Error;

use crate::error::KinematicsError;
use crate::forward::{base_from_tip_unchecked, point_jacobian_unchecked};
use crate::robot::{Robot, Section};
use crate::section::{cable_span_derivative, cable_span_length};

/// Failures of the workspace analysis.
#[derive(Debug, Error)]
pub enum WorkspaceError {
    #[error("{what} is more than the {max} points allowed")]
    TooManyPoints { what: String, max: usize },
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
}

/// Largest point cloud [`grid_points`] and [`random_points`] build (memory guard).
pub const MAX_SAMPLE_POINTS: usize = 10_000_000;

/// One extreme of one coordinate: the value, where it occurs, and how well the optimality
/// conditions hold there.
#[derive(Debug, Clone, PartialEq)]
pub struct Extreme {
    /// The coordinate's value (mm).
    pub value: f64,
    /// The angles at which it occurs (rad, one per section).
    pub angles: Vec<f64>,
    /// Largest violation of the first-order conditions of the box-constrained problem (mm/rad):
    /// |∂/∂αᵢ| for an angle strictly inside its limits, the wrong-signed part of ∂/∂αᵢ for one at
    /// a limit. Near zero (≲ 1e-9) at a true constrained optimum.
    pub kkt_residual: f64,
}

/// The exact range of one cable's length over the box of angle limits.
#[derive(Debug, Clone, PartialEq)]
pub struct CableRange {
    pub name: String,
    /// Shortest and longest length (mm).
    pub range: [f64; 2],
    /// Angles at which the cable is shortest (rad; sections the cable does not pass are 0).
    pub argmin: Vec<f64>,
    /// Angles at which the cable is longest (rad; sections the cable does not pass are 0).
    pub argmax: Vec<f64>,
}

/// Reachable bounds of a point fixed to the tip, in the base frame, and the cable ranges.
#[derive(Debug, Clone, PartialEq)]
pub struct WorkspaceBounds {
    /// [min, max] of x (mm).
    pub x: [f64; 2],
    /// [min, max] of y (mm).
    pub y: [f64; 2],
    /// [min, max] of z (mm).
    pub z: [f64; 2],
    /// Angles at which x, y and z are smallest (rad).
    pub argmin: [Vec<f64>; 3],
    /// Angles at which x, y and z are largest (rad).
    pub argmax: [Vec<f64>; 3],
    /// Worst first-order-condition residual over the six extremes (mm/rad); see [`Extreme`].
    pub kkt_residual: f64,
    /// Every cable's length range, in the robot's cable order.
    pub cables: Vec<CableRange>,
}

impl WorkspaceBounds {
    /// [min, max] of coordinate `axis` (0 = x, 1 = y, 2 = z). Panics on another index, a
    /// programming error.
    pub fn axis(&self, axis: usize) -> [f64; 2] {
        [self.x, self.y, self.z][axis]
    }

    /// Whether `p` is inside the box, each face pushed out by `tolerance` (mm).
    pub fn contains(&self, p: &Point3<f64>, tolerance: f64) -> bool {
        (0..3).all(|k| {
            let [lo, hi] = self.axis(k);
            p[k] >= lo - tolerance && p[k] <= hi + tolerance
        })
    }
}

/// How hard [`point_bounds`] searches.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoundsOptions {
    /// Levels per angle of the candidate grid; made odd and at least 3 so that the grid holds
    /// −limit, 0 and +limit. Lowered (in steps of 2) while levels^N exceeds `max_candidates`.
    pub grid_levels: usize,
    /// Most candidate configurations evaluated. When even 3^N exceeds it, a deterministic
    /// pseudo-random selection of that many corner/zero combinations and interior points is
    /// used instead of the full grid (the search is then no longer exhaustive over 3^N).
    pub max_candidates: usize,
    /// Local refinements per extreme, started from the best mutually distinct candidates.
    pub starts: usize,
}

impl Default for BoundsOptions {
    fn default() -> Self {
        Self { grid_levels: 21, max_candidates: 20_000, starts: 8 }
    }
}

/// Bounds of the tip (the distal face of the last connector) and the cable ranges.
pub fn tip_bounds(robot: &Robot) -> WorkspaceBounds {
    point_bounds(robot, &Isometry3::identity(), &BoundsOptions::default())
}

/// Bounds of the tool frame's origin (the robot file's `tip_from_tool`) and the cable ranges.
pub fn tool_bounds(robot: &Robot) -> Result<WorkspaceBounds, WorkspaceError> {
    let tip_from_tool = robot.tip_from_tool().ok_or(KinematicsError::NoTool)?;
    Ok(point_bounds(robot, tip_from_tool, &BoundsOptions::default()))
}

/// Bounds of the origin of `tip_from_point` (a frame fixed to the tip) over the box of angle
/// limits, with the cable ranges.
pub fn point_bounds(robot: &Robot, tip_from_point: &Isometry3<f64>, options: &BoundsOptions) -> WorkspaceBounds {
    let limits: Vec<f64> = robot.sections().iter().map(|s| s.limit).collect();
    let (candidates, spacing) = candidates(&limits, options);
    let positions: Vec<Point3<f64>> = candidates.iter().map(|a| position(robot, tip_from_point, a)).collect();
    let mut argmin: [Vec<f64>; 3] = Default::default();
    let mut argmax: [Vec<f64>; 3] = Default::default();
    let mut bounds = [[0.0; 2]; 3];
    let mut kkt_residual = 0.0f64;
    for axis in 0..3 {
        for (side, sign) in [(0, 1.0), (1, -1.0)] {
            let objective = Objective { robot, tip_from_point, axis, sign, limits: &limits };
            let starts = pick_starts(&candidates, &positions, &objective, spacing, options.starts.max(1));
            let best = starts
                .iter()
                .map(|&i| objective.refine(&candidates[i]))
                // Strictly better only, so that ties keep the earlier (better-seeded) result.
                .reduce(|best, e| if sign * e.value < sign * best.value - 1e-12 { e } else { best });
            // `starts` is never empty (there is always at least one candidate); fall back to the
            // straight robot rather than panic should that ever change.
            let best = best.unwrap_or_else(|| objective.refine(&vec![0.0; limits.len()]));
            bounds[axis][side] = best.value;
            kkt_residual = kkt_residual.max(best.kkt_residual);
            if side == 0 {
                argmin[axis] = best.angles;
            } else {
                argmax[axis] = best.angles;
            }
        }
    }
    WorkspaceBounds {
        x: bounds[0],
        y: bounds[1],
        z: bounds[2],
        argmin,
        argmax,
        kkt_residual,
        cables: cable_ranges(robot),
    }
}

/// Position of the origin of `tip_from_point` at `angles`, in the base frame.
#[inline]
fn position(robot: &Robot, tip_from_point: &Isometry3<f64>, angles: &[f64]) -> Point3<f64> {
    (base_from_tip_unchecked(robot, angles) * tip_from_point).translation.vector.into()
}

/// The candidate configurations, and the grid spacing as a fraction of each limit (used to tell
/// distinct starts apart).
fn candidates(limits: &[f64], options: &BoundsOptions) -> (Vec<Vec<f64>>, f64) {
    let n = limits.len();
    let max = options.max_candidates.max(1);
    let fits = |levels: usize| u32::try_from(n).ok().and_then(|n| levels.checked_pow(n)).is_some_and(|c| c <= max);
    let mut levels = options.grid_levels.max(3) | 1;
    while levels > 3 && !fits(levels) {
        levels -= 2;
    }
    if fits(levels) {
        let count = levels.pow(n as u32);
        let out = (0..count)
            .map(|index| {
                let mut rest = index;
                limits
                    .iter()
                    .map(|&lim| {
                        let k = rest % levels;
                        rest /= levels;
                        grid_value(lim, k, levels)
                    })
                    .collect()
            })
            .collect();
        return (out, 2.0 / (levels - 1) as f64);
    }
    // Too many sections for 3^N: half corner/zero combinations, half interior points, from a
    // fixed seed so that the result is reproducible; the straight robot first.
    let mut rng = SplitMix64(0x5eed_0fb0_0d5e);
    let mut out = vec![vec![0.0; n]];
    while out.len() < max {
        let corner = out.len() % 2 == 1;
        out.push(
            limits
                .iter()
                .map(|&lim| if corner { grid_value(lim, (rng.next() % 3) as usize, 3) } else { rng.uniform(lim) })
                .collect(),
        );
    }
    (out, 0.25)
}

/// Level `k` of `levels` equally spaced values over [−limit, limit]: exact ±limit at the ends and
/// exact 0 in the middle (odd `levels`), since the numerator is an integer.
#[inline]
fn grid_value(limit: f64, k: usize, levels: usize) -> f64 {
    if levels < 2 {
        return 0.0;
    }
    let m = (levels - 1) as f64;
    limit * (2.0 * k as f64 - m) / m
}

/// Indices of the best candidates for `objective`, skipping any within `spacing` (as a fraction
/// of the limits, per angle) of one already picked: each start should seed its own basin.
fn pick_starts(
    candidates: &[Vec<f64>],
    positions: &[Point3<f64>],
    objective: &Objective<'_>,
    spacing: f64,
    count: usize,
) -> Vec<usize> {
    let mut order: Vec<usize> = (0..candidates.len()).collect();
    let key = |i: usize| objective.sign * positions[i][objective.axis];
    // Stable sort with a total order: deterministic, NaN (should it ever occur) last.
    order.sort_by(|&a, &b| key(a).total_cmp(&key(b)));
    let mut picked: Vec<usize> = Vec::with_capacity(count);
    for i in order {
        if !key(i).is_finite() {
            continue;
        }
        let distinct = picked.iter().all(|&j| {
            candidates[i]
                .iter()
                .zip(&candidates[j])
                .zip(objective.limits)
                .any(|((a, b), lim)| (a - b).abs() > 1.5 * spacing * lim)
        });
        if distinct {
            picked.push(i);
            if picked.len() == count {
                break;
            }
        }
    }
    if picked.is_empty() && !candidates.is_empty() {
        picked.push(0);
    }
    picked
}

/// Minimise `sign · p[axis]` of the tracked point over the box of limits.
struct Objective<'a> {
    robot: &'a Robot,
    tip_from_point: &'a Isometry3<f64>,
    axis: usize,
    sign: f64,
    limits: &'a [f64],
}

/// Refinement stops when the projected gradient is below this (mm/rad): the value is then within
/// ~g²/(2·curvature) ≪ 1e-12 mm of the local optimum.
const GRADIENT_TOLERANCE: f64 = 1e-11;
/// An angle this close to a limit, with the gradient pushing outward, is put on the limit (rad).
const SNAP: f64 = 1e-10;
/// Step for the Hessian, a central difference of the exact gradient (rad): its error is ~h² of
/// the third derivatives, which slows Newton's last digits at most, never the gradient test.
const HESSIAN_STEP: f64 = 1e-5;
const MAX_ITERATIONS: usize = 200;

impl Objective<'_> {
    fn value(&self, a: &[f64]) -> f64 {
        self.sign * position(self.robot, self.tip_from_point, a)[self.axis]
    }

    /// Value and exact gradient (from the chain's geometric Jacobian).
    fn value_gradient(&self, a: &[f64]) -> (f64, DVector<f64>) {
        let jac = point_jacobian_unchecked(self.robot, a, self.tip_from_point);
        let value = self.sign * jac.base_from_point.translation.vector[self.axis];
        let grad = DVector::from_iterator(a.len(), jac.position.row(self.axis).iter().map(|g| self.sign * g));
        (value, grad)
    }

    /// Projected Newton with an active set (Bertsekas): angles at a limit whose gradient pushes
    /// outward are held there; Newton on the rest, projected onto the box, with backtracking.
    fn refine(&self, start: &[f64]) -> Extreme {
        let n = start.len();
        let mut a: Vec<f64> = start.iter().zip(self.limits).map(|(v, l)| v.clamp(-l, *l)).collect();
        let (mut f, mut g) = self.value_gradient(&a);
        for _ in 0..MAX_ITERATIONS {
            let mut snapped = false;
            let mut free = Vec::with_capacity(n);
            for i in 0..n {
                let lim = self.limits[i];
                if a[i] <= -lim + SNAP && g[i] > 0.0 {
                    snapped |= a[i] != -lim;
                    a[i] = -lim;
                } else if a[i] >= lim - SNAP && g[i] < 0.0 {
                    snapped |= a[i] != lim;
                    a[i] = lim;
                } else {
                    free.push(i);
                }
            }
            if snapped {
                (f, g) = self.value_gradient(&a);
            }
            let projected = free.iter().map(|&i| g[i].abs()).fold(0.0, f64::max);
            if projected < GRADIENT_TOLERANCE {
                break;
            }
            let step = self.newton_step(&a, &g, &free);
            // Backtracking on the projected path; Armijo with a strict decrease.
            let mut t = 1.0;
            let mut accepted = None;
            for _ in 0..60 {
                let trial = self.project(&a, &step, t);
                let slope: f64 = trial.iter().zip(&a).zip(g.iter()).map(|((x, y), gi)| (x - y) * gi).sum();
                let ft = self.value(&trial);
                if ft < f && ft <= f + 1e-4 * slope.min(0.0) {
                    accepted = Some((trial, ft));
                    break;
                }
                t *= 0.5;
            }
            // Near the optimum the decrease (~g²/H) drops below the rounding of f while the
            // gradient is still well above the tolerance: then take the full Newton step if f
            // stays within rounding and the projected gradient shrinks (Newton on ∇f = 0).
            let accepted = accepted.or_else(|| {
                let trial = self.project(&a, &step, 1.0);
                let ft = self.value(&trial);
                let (_, gt) = self.value_gradient(&trial);
                let rounding = 64.0 * f64::EPSILON * f.abs().max(1.0);
                (ft <= f + rounding && self.projected_gradient(&trial, &gt) < 0.5 * projected).then_some((trial, ft))
            });
            // Neither: converged as far as f64 allows.
            let Some((trial, _)) = accepted else { break };
            let moved = trial.iter().zip(&a).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
            a = trial;
            (f, g) = self.value_gradient(&a);
            if moved < 1e-15 {
                break;
            }
        }
        let kkt_residual = (0..n)
            .map(|i| {
                let lim = self.limits[i];
                if a[i] <= -lim {
                    (-g[i]).max(0.0)
                } else if a[i] >= lim {
                    g[i].max(0.0)
                } else {
                    g[i].abs()
                }
            })
            .fold(0.0, f64::max);
        Extreme { value: self.sign * f, angles: a, kkt_residual }
    }

    /// `a + t·step`, clamped to the limits.
    fn project(&self, a: &[f64], step: &[f64], t: f64) -> Vec<f64> {
        a.iter().zip(step).zip(self.limits).map(|((ai, di), lim)| (ai + t * di).clamp(-lim, *lim)).collect()
    }

    /// Largest |∂f/∂αᵢ| over the angles not held at a limit by an outward gradient.
    fn projected_gradient(&self, a: &[f64], g: &DVector<f64>) -> f64 {
        (0..a.len())
            .filter(|&i| {
                let lim = self.limits[i];
                !((a[i] <= -lim + SNAP && g[i] > 0.0) || (a[i] >= lim - SNAP && g[i] < 0.0))
            })
            .map(|i| g[i].abs())
            .fold(0.0, f64::max)
    }

    /// Newton direction on the free angles (zero on the others). The Hessian is regularised until
    /// it is positive definite, so the direction always descends; steepest descent as a last
    /// resort.
    fn newton_step(&self, a: &[f64], g: &DVector<f64>, free: &[usize]) -> Vec<f64> {
        let m = free.len();
        let mut h = DMatrix::zeros(m, m);
        let mut probe = a.to_vec();
        for (r, &i) in free.iter().enumerate() {
            probe[i] = a[i] + HESSIAN_STEP;
            let (_, gp) = self.value_gradient(&probe);
            probe[i] = a[i] - HESSIAN_STEP;
            let (_, gm) = self.value_gradient(&probe);
            probe[i] = a[i];
            for (c, &j) in free.iter().enumerate() {
                h[(r, c)] = (gp[j] - gm[j]) / (2.0 * HESSIAN_STEP);
            }
        }
        let h = (&h + h.transpose()) * 0.5;
        let rhs = DVector::from_iterator(m, free.iter().map(|&i| -g[i]));
        let scale = (0..m).map(|k| h[(k, k)].abs()).fold(1.0, f64::max);
        let mut step = vec![0.0; a.len()];
        let mut mu = 0.0;
        for _ in 0..16 {
            let shifted = &h + DMatrix::identity(m, m) * mu;
            if let Some(chol) = shifted.cholesky() {
                let d = chol.solve(&rhs);
                if d.iter().all(|v| v.is_finite()) {
                    for (k, &i) in free.iter().enumerate() {
                        step[i] = d[k];
                    }
                    return step;
                }
            }
            mu = if mu == 0.0 { 1e-9 * scale } else { mu * 10.0 };
        }
        for (k, &i) in free.iter().enumerate() {
            step[i] = rhs[k] / scale;
        }
        step
    }
}

/// The extremes of one section's span of one cable over [−limit, limit].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpanExtremes {
    /// Shortest span (mm) and the angle where it occurs (rad).
    pub min: (f64, f64),
    /// Longest span (mm) and the angle where it occurs (rad).
    pub max: (f64, f64),
}

/// Intervals the derivative is scanned on for sign changes. The span is a smooth function with
/// at most a couple of critical points on (−π, π); two of them inside one interval of ~0.3° would
/// be a min and a max within a hair of each other, changing the extremes by less than rounding.
const SPAN_SCAN: usize = 512;

/// Exact extremes of [`cable_span_length`] for a cable at `offset` over the section's limits:
/// the endpoints and every interior root of [`cable_span_derivative`], bracketed on a grid and
/// bisected to the last bit.
pub fn span_extremes(section: &Section, offset: f64) -> SpanExtremes {
    let lim = section.limit;
    let df = |a: f64| cable_span_derivative(section, a, offset);
    let mut points = vec![-lim, lim];
    let grid = |k: usize| grid_value(lim, k, SPAN_SCAN + 1);
    let mut prev = (grid(0), df(grid(0)));
    for k in 1..=SPAN_SCAN {
        let a = grid(k);
        let d = df(a);
        if d == 0.0 {
            points.push(a);
        } else if prev.1 != 0.0 && (prev.1 < 0.0) != (d < 0.0) {
            points.push(bisect_root(&df, prev.0, a, prev.1));
        }
        prev = (a, d);
    }
    let value = |a: f64| cable_span_length(section, a, offset);
    let mut min = (value(points[0]), points[0]);
    let mut max = min;
    for &a in &points[1..] {
        let v = value(a);
        if v < min.0 {
            min = (v, a);
        }
        if v > max.0 {
            max = (v, a);
        }
    }
    SpanExtremes { min, max }
}

/// A root of `f` in [lo, hi], where `f(lo) = f_lo` and `f(hi)` have opposite signs, bisected
/// until the interval cannot shrink in f64.
fn bisect_root(f: &impl Fn(f64) -> f64, mut lo: f64, mut hi: f64, f_lo: f64) -> f64 {
    let lo_negative = f_lo < 0.0;
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        let v = f(mid);
        if v == 0.0 {
            return mid;
        }
        if (v < 0.0) == lo_negative {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Exact length range of every cable, in the robot's cable order. Sections are independent terms
/// of the sum, so the joint extreme is the sum of each section's own extreme.
pub fn cable_ranges(robot: &Robot) -> Vec<CableRange> {
    let n = robot.dof();
    robot
        .cables()
        .iter()
        .enumerate()
        .map(|(c, cable)| {
            let mut argmin = vec![0.0; n];
            let mut argmax = vec![0.0; n];
            // Summed from 0.0 in section order, as `cable_map::cable_length` does, so that the
            // range equals the cable map at argmin/argmax to the last bit.
            let (mut lo, mut hi) = (0.0, 0.0);
            for (j, section) in robot.sections()[..=cable.section].iter().enumerate() {
                let e = span_extremes(section, robot.offset(c, j));
                lo += e.min.0;
                hi += e.max.0;
                argmin[j] = e.min.1;
                argmax[j] = e.max.1;
            }
            CableRange { name: cable.name.clone(), range: [lo, hi], argmin, argmax }
        })
        .collect()
}

/// One sampled configuration and the position it puts the tracked point at.
#[derive(Debug, Clone, PartialEq)]
pub struct WorkspacePoint {
    /// Base-frame position (mm).
    pub position: Point3<f64>,
    /// Angles (rad, one per section).
    pub angles: Vec<f64>,
}

/// Tip positions on a grid of `per_axis` equally spaced angles per section (limits included;
/// 1 = the straight robot only).
pub fn sample_points(robot: &Robot, per_axis: usize) -> Result<Vec<WorkspacePoint>, WorkspaceError> {
    grid_points(robot, &Isometry3::identity(), per_axis)
}

/// Positions of the origin of `tip_from_point` on a grid of `per_axis` angles per section.
pub fn grid_points(
    robot: &Robot,
    tip_from_point: &Isometry3<f64>,
    per_axis: usize,
) -> Result<Vec<WorkspacePoint>, WorkspaceError> {
    let n = robot.dof();
    let count = u32::try_from(n).ok().and_then(|e| per_axis.checked_pow(e)).filter(|&c| c <= MAX_SAMPLE_POINTS);
    let Some(count) = count else {
        let what = format!("a grid of {per_axis} angles per section over {n} sections");
        return Err(WorkspaceError::TooManyPoints { what, max: MAX_SAMPLE_POINTS });
    };
    let limits: Vec<f64> = robot.sections().iter().map(|s| s.limit).collect();
    Ok((0..count)
        .map(|index| {
            let mut rest = index;
            let angles: Vec<f64> = limits
                .iter()
                .map(|&lim| {
                    let k = rest % per_axis;
                    rest /= per_axis;
                    grid_value(lim, k, per_axis)
                })
                .collect();
            WorkspacePoint { position: position(robot, tip_from_point, &angles), angles }
        })
        .collect())
}

/// `count` positions of the origin of `tip_from_point` at angles drawn uniformly over the box of
/// limits from `seed` (SplitMix64: the same seed gives the same points on every platform).
pub fn random_points(
    robot: &Robot,
    tip_from_point: &Isometry3<f64>,
    count: usize,
    seed: u64,
) -> Result<Vec<WorkspacePoint>, WorkspaceError> {
    if count > MAX_SAMPLE_POINTS {
        return Err(WorkspaceError::TooManyPoints { what: format!("{count} random points"), max: MAX_SAMPLE_POINTS });
    }
    let mut rng = SplitMix64(seed);
    Ok((0..count)
        .map(|_| {
            let angles: Vec<f64> = robot.sections().iter().map(|s| rng.uniform(s.limit)).collect();
            WorkspacePoint { position: position(robot, tip_from_point, &angles), angles }
        })
        .collect())
}

/// SplitMix64 (Steele, Lea, Flood 2014): tiny, portable and good enough for sampling; keeps the
/// library free of a random-number dependency.
struct SplitMix64(u64);

impl SplitMix64 {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in [−limit, limit).
    fn uniform(&mut self, limit: f64) -> f64 {
        let u = (self.next() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
        limit * (2.0 * u - 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_values_hit_the_limits_and_zero_exactly() {
        assert_eq!(grid_value(1.3, 0, 7), -1.3);
        assert_eq!(grid_value(1.3, 3, 7), 0.0);
        assert_eq!(grid_value(1.3, 6, 7), 1.3);
        assert_eq!(grid_value(1.3, 0, 1), 0.0);
    }

    #[test]
    fn bisection_finds_a_simple_root() {
        let r = bisect_root(&|x: f64| x * x - 2.0, 0.0, 2.0, -2.0);
        assert!((r - 2f64.sqrt()).abs() < 1e-15);
    }

    #[test]
    fn splitmix_is_reproducible_and_in_range() {
        let mut a = SplitMix64(7);
        let mut b = SplitMix64(7);
        for _ in 0..1000 {
            let u = a.uniform(2.0);
            assert_eq!(u, b.uniform(2.0));
            assert!((-2.0..2.0).contains(&u));
        }
    }
}
