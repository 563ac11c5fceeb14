//! Inverse kinematics: tool or tip position targets, optionally with an axis cone (the global
//! solves [`solve`], [`solve_from`], [`solve_all`]), and the local [`refine`] of a point and
//! axis from a seed over the angles and an optional prismatic base axis ([`PrismaticBase`]).
//!
//! In this module: `chain` (the problem, forward kinematics and Jacobian, residuals),
//! `iteration` (the bounded Levenberg–Marquardt iteration every solve shares),
//! `multistart` (the global solves' starts and unreachable report), `refine`
//! (the local solve and the stage).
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
//! # let robot = kinematics::parse_robot(include_str!("../../../scenes/robots/cruciform.yaml"),
//! #     std::path::Path::new("cruciform.yaml")).unwrap();
//! // A reachable tool pose, and its axis with a 5° cone.
//! let pose = forward::base_from_tool(&robot, &[0.3, -0.5, 0.8, 0.2]).unwrap();
//! let target = IkTarget::position(pose.translation.vector, IkFrame::Tool)
//!     .with_axis(forward::z_axis(&pose), 5f64.to_radians());
//! let solution = solve(&robot, &target, &IkOptions::default()).unwrap();
//! assert!(solution.position_error <= 1e-6);
//! assert!(solution.axis_error.unwrap() <= 5f64.to_radians() + 1e-9);
//! ```

mod chain;
mod iteration;
mod multistart;
mod refine;

use nalgebra::Vector3;

use crate::error::KinematicsError;
use crate::robot::Robot;
use multistart::run;
pub use refine::{refine, PointTarget, PrismaticBase, RefineOptions, Refined};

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
    /// Iterations per start (rejected steps included). Default 100.
    pub max_iterations: usize,
    /// Number of generated starts: the straight robot, then `starts − 1` Halton points.
    /// Default 48.
    pub starts: usize,
    /// Initial Marquardt damping μ of each start, relative to diag(JᵀJ). Default 0.1.
    pub initial_damping: f64,
}

impl Default for IkOptions {
    /// Position within 1e-6 mm, axis within the cone plus 1e-9 rad.
    fn default() -> Self {
        Self { position_tolerance: 1e-6, axis_tolerance: 1e-9, max_iterations: 100, starts: 48, initial_damping: 0.1 }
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

#[cfg(test)]
mod tests {
    use nalgebra::Isometry3;

    use super::chain::{evaluate, residual, State};
    use super::multistart::{check, Halton};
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
