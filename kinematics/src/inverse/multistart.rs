//! The global solves ([`solve`](super::solve), [`solve_from`](super::solve_from),
//! [`solve_all`](super::solve_all)): the fixed-base iteration from deterministic starts, and
//! the report of an unreachable target.

use nalgebra::{Isometry3, Vector3};

use super::chain::Problem;
use super::iteration::{Settings, Solver};
use super::{IkFrame, IkOptions, IkSolution, IkTarget, DISTINCT_ANGLES};
use crate::error::KinematicsError;
use crate::forward;
use crate::robot::Robot;

/// Relative cost decrease of an accepted step below which a start counts as stalled.
const STALL: f64 = 1e-4;

/// End points polished for the report of an unreachable target.
const POLISHED_ENDS: usize = 8;

pub(super) fn check<'a>(
    robot: &'a Robot,
    target: &IkTarget,
    options: &IkOptions,
) -> Result<Problem<'a>, KinematicsError> {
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
    if !(options.initial_damping.is_finite() && options.initial_damping > 0.0) {
        return bad("initial_damping must be a positive number");
    }
    let mut problem = Problem::new(robot, tip_from_point, target.position);
    problem.axis = axis;
    Ok(problem)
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

/// Judges the solver's end point on the public forward kinematics, which agree with the
/// iteration's own only to rounding (hence the iteration's goals at half the tolerances).
fn candidate(solver: &Solver, options: &IkOptions) -> Candidate {
    let problem = solver.problem;
    let angles = solver.current.angles.clone();
    let frame = forward::base_from_tip_unchecked(problem.robot, &angles) * problem.tip_from_point;
    let position_error = (frame.translation.vector - problem.target).norm();
    let axis_error = problem.axis.map(|(a, _)| {
        let u = forward::z_axis(&frame);
        a.cross(&u).norm().atan2(a.dot(&u))
    });
    let meets_cone = solver.meets_cone(axis_error, options.axis_tolerance);
    Candidate {
        angles,
        position_error,
        axis_error,
        meets_cone,
        solved: meets_cone && position_error <= options.position_tolerance,
    }
}

pub(super) fn run(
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
    let settings = Settings {
        max_iterations: options.max_iterations,
        initial_damping: options.initial_damping,
        position_goal: 0.5 * options.position_tolerance,
        axis_goal: 0.5 * options.axis_tolerance,
        stall: STALL,
        adapt_cone: true,
        stop_on_clamped_step: true,
    };
    let mut solver = Solver::new(&problem, settings);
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
        solver.run_start(&start);
        let c = candidate(&solver, options);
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
        solver.run_start(&end.angles);
        let polished = candidate(&solver, options);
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
    Err(unreachable(target, &problem, best))
}

fn unreachable(target: &IkTarget, problem: &Problem, best: Candidate) -> KinematicsError {
    let p: Vector3<f64> = target.position;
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
    KinematicsError::Unreachable { what, distance: best.position_error, best_angles: best.angles }
}

fn max_norm_distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

/// The Halton sequence in one prime base per dimension: evenly spread, fixed starts.
pub(super) struct Halton {
    pub bases: Vec<u64>,
}

impl Halton {
    pub fn new(dims: usize) -> Self {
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
    pub fn point(&self, index: usize, out: &mut [f64]) {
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
