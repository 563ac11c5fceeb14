//! Forward kinematics: the frames along the chain, backbone points and the Jacobian of a point
//! fixed to the tip.
//!
//! Every public function takes one angle per section (`robot.dof()` of them) and returns
//! [`KinematicsError::AngleCount`] for any other number: a chain walked over fewer angles than
//! sections would silently leave the distal sections out. The check is one comparison, so the
//! public functions are the checked ones; the crate's own solvers, which build their angle
//! vectors from `robot.dof()`, call the `pub(crate)` `*_unchecked` bodies (debug-asserted).
//! Limits are not enforced here, so that solvers may probe just past them: validate user input
//! with [`Robot::check_angles`](crate::Robot::check_angles).

use nalgebra::{Isometry3, Matrix3xX, Point3, Vector3};

use crate::error::KinematicsError;
use crate::robot::Robot;
use crate::section::{
    arc_end_derivative, arc_point, bending_axis, section_pose, section_pose_with, start_from_arc_point,
};

/// The frames of one section in the robot's base frame.
#[derive(Debug, Clone, Copy)]
pub struct SectionFrames {
    /// The section's base (the previous connector's distal face, or the robot base).
    pub base_from_start: Isometry3<f64>,
    /// The sheet's distal end, where the connector starts.
    pub base_from_arc_end: Isometry3<f64>,
    /// The connector's distal face, the next section's base.
    pub base_from_end: Isometry3<f64>,
}

/// The tip frame (distal face of the last connector) in the base frame.
pub fn base_from_tip(robot: &Robot, angles: &[f64]) -> Result<Isometry3<f64>, KinematicsError> {
    robot.check_angle_count(angles)?;
    Ok(base_from_tip_unchecked(robot, angles))
}

/// [`base_from_tip`] for angles known to be one per section.
#[inline]
pub(crate) fn base_from_tip_unchecked(robot: &Robot, angles: &[f64]) -> Isometry3<f64> {
    debug_assert_eq!(angles.len(), robot.dof());
    let mut base_from_end = Isometry3::identity();
    for (j, (section, &a)) in robot.sections().iter().zip(angles).enumerate() {
        base_from_end *= section_pose_with(section, robot.plane_sin_cos(j), a).start_from_end;
    }
    base_from_end
}

/// The tool frame in the base frame; [`KinematicsError::NoTool`] when the robot defines no tool.
pub fn base_from_tool(robot: &Robot, angles: &[f64]) -> Result<Isometry3<f64>, KinematicsError> {
    let tip_from_tool = robot.tip_from_tool().ok_or(KinematicsError::NoTool)?;
    Ok(base_from_tip(robot, angles)? * tip_from_tool)
}

/// The frames of every section, base to tip.
pub fn section_frames(robot: &Robot, angles: &[f64]) -> Result<Vec<SectionFrames>, KinematicsError> {
    robot.check_angle_count(angles)?;
    Ok(section_frames_unchecked(robot, angles))
}

fn section_frames_unchecked(robot: &Robot, angles: &[f64]) -> Vec<SectionFrames> {
    let mut out = Vec::with_capacity(robot.dof());
    let mut base_from_start = Isometry3::identity();
    for (j, (section, &a)) in robot.sections().iter().zip(angles).enumerate() {
        let pose = section_pose_with(section, robot.plane_sin_cos(j), a);
        let frames = SectionFrames {
            base_from_start,
            base_from_arc_end: base_from_start * pose.start_from_arc_end,
            base_from_end: base_from_start * pose.start_from_end,
        };
        base_from_start = frames.base_from_end;
        out.push(frames);
    }
    out
}

/// Position of the backbone at arc length `s` from the base, counting sheets and connectors;
/// clamped to [0, straight length].
pub fn backbone_point(robot: &Robot, angles: &[f64], s: f64) -> Result<Point3<f64>, KinematicsError> {
    Ok(base_from_backbone(robot, angles, s)?.translation.vector.into())
}

/// Frame of the backbone at arc length `s` from the base (z along the backbone's tangent);
/// clamped to [0, straight length].
pub fn base_from_backbone(robot: &Robot, angles: &[f64], s: f64) -> Result<Isometry3<f64>, KinematicsError> {
    robot.check_angle_count(angles)?;
    let mut remaining = s.max(0.0);
    let mut base_from_start = Isometry3::identity();
    let n = robot.dof();
    for (i, (section, &a)) in robot.sections().iter().zip(angles).enumerate() {
        let pose = section_pose(section, a);
        if remaining <= section.arc_length {
            return Ok(base_from_start * start_from_arc_point(section, a, remaining));
        }
        remaining -= section.arc_length;
        if remaining <= section.connector || i + 1 == n {
            let along = remaining.min(section.connector);
            let mut f = base_from_start * pose.start_from_arc_end;
            f.translation.vector += f.rotation * Vector3::z() * along;
            return Ok(f);
        }
        remaining -= section.connector;
        base_from_start *= pose.start_from_end;
    }
    Ok(base_from_start)
}

/// A point fixed to the tip frame with its derivatives with respect to the angles.
#[derive(Debug, Clone)]
pub struct PointJacobian {
    /// The frame `tip_from_point` composed onto the tip, in the base frame.
    pub base_from_point: Isometry3<f64>,
    /// ∂position/∂α, 3 × dof (mm/rad).
    pub position: Matrix3xX<f64>,
    /// ∂(frame z axis)/∂α, 3 × dof (1/rad).
    pub axis: Matrix3xX<f64>,
}

/// Jacobian of the frame `tip_from_point` attached to the tip, from the chain's geometry: a
/// section's angle moves every distal point by the sheet end's own motion plus a rotation about
/// the section's bending axis through the sheet end.
pub fn point_jacobian(
    robot: &Robot,
    angles: &[f64],
    tip_from_point: &Isometry3<f64>,
) -> Result<PointJacobian, KinematicsError> {
    robot.check_angle_count(angles)?;
    Ok(point_jacobian_unchecked(robot, angles, tip_from_point))
}

/// [`point_jacobian`] for angles known to be one per section.
pub(crate) fn point_jacobian_unchecked(
    robot: &Robot,
    angles: &[f64],
    tip_from_point: &Isometry3<f64>,
) -> PointJacobian {
    debug_assert_eq!(angles.len(), robot.dof());
    let n = robot.dof();
    let frames = section_frames_unchecked(robot, angles);
    let base_from_point = frames.last().map_or(Isometry3::identity(), |f| f.base_from_end) * tip_from_point;
    let p = base_from_point.translation.vector;
    let u = base_from_point.rotation * Vector3::z();
    let mut position = Matrix3xX::zeros(n);
    let mut axis = Matrix3xX::zeros(n);
    for (j, (section, f)) in robot.sections().iter().zip(&frames).enumerate() {
        let r = f.base_from_start.rotation;
        let w = r * bending_axis(section);
        let e = f.base_from_arc_end.translation.vector;
        let dp = r * arc_end_derivative(section, angles[j]) + w.cross(&(p - e));
        position.set_column(j, &dp);
        axis.set_column(j, &w.cross(&u));
    }
    PointJacobian { base_from_point, position, axis }
}

/// For each angle, a bound on how fast (mm per radian) any point of the robot can move: points of
/// the body within `body radius` of the backbone, and points of anything rigidly attached to the
/// tip within `tip_reach` of the tip's origin (tool, held swab).
///
/// Proof sketch for section j (arc length S, connector d). The sheet's end is
/// `a(α) = ∫₀^S (sin(αt/S), 0, cos(αt/S)) dt` (rotated by φ), so `|a'(α)| ≤ ∫₀^S t/S dt = S/2`.
/// A point distal to the sheet moves by `a'(α) + ω × (p − e)` with |ω| = 1 and `e` the sheet's end,
/// and |p − e| is at most the backbone length from `e` to the tip (a chord is never longer than its
/// arc) plus the point's distance from the backbone (≤ body radius) or from the tip (≤ tip_reach).
/// A point on the sheet itself at arc length s moves by at most s²/(2S) + radius ≤ S/2 + radius.
/// Hence `arm_j = S_j/2 + d_j + Σ_{k>j} (S_k + d_k) + max(tip_reach, body radius)`; along a
/// straight-line motion in angle space any point moves at most `Σ_j arm_j |Δα_j|`.
/// `tests/lever_arm_bound.rs` checks the bound against finite differences.
pub fn lever_arms(robot: &Robot, tip_reach: f64) -> Vec<f64> {
    let offset = tip_reach.max(robot.max_body_radius());
    let mut arms = vec![0.0; robot.dof()];
    let mut distal = 0.0;
    for (j, s) in robot.sections().iter().enumerate().rev() {
        arms[j] = 0.5 * s.arc_length + s.connector + distal + offset;
        distal += s.straight_length();
    }
    arms
}

/// A bound (mm) on the second derivative of the path of any point rigidly attached to the tip
/// within `tip_reach` of the tip's origin (tool, held swab) along the straight-line motion in
/// angle space `α(t) = α₀ + t·Δ`, `t ∈ [0, 1]`: `|d²p/dt²| ≤` the value, whatever `α₀`.
///
/// With it a rigid part's displacement between two states is bounded from their end poses:
/// `f(t) = p(t) − p(0) − t (p(1) − p(0))` vanishes at both ends, so `f′` vanishes somewhere in
/// between and `|f′| ≤ W`: every point moves at most `|t − s| (|p(1) − p(0)| + W)` from `s` to
/// `t`, which for opposed bends (the chord short, the lever arms' sum long) is far less than
/// [`lever_arms`]' bound.
///
/// Proof sketch. The point is `y₁`, with `y_j = t_j(α_j) + R_j(α_j) y_{j+1}` and `y_{n+1} = x`
/// (`|x| ≤ tip_reach`): `R_j` turns by α_j about an axis fixed in the section's start frame, so
/// `|R′v|, |R″v| ≤ |v|`; the section's end
/// `t_j = S ∫₀¹ (sin(αu) e + cos(αu) z) du + d (sin α e + cos α z)` has `|t′| ≤ S/2 + d` and
/// `|t″| ≤ S/3 + d`. Differentiating along the motion,
/// `y_j″ = t_j″Δ_j² + R_j″Δ_j² y_{j+1} + 2 R_j′Δ_j y_{j+1}′ + R_j y_{j+1}″`; with `Y_j ≥ |y_j|`
/// (`Σ_{k≥j} (S_k + d_k) + tip_reach`: a chord is never longer than its arc),
/// `V_j = Σ_{k≥j} |Δ_k| (S_k/2 + d_k + Y_{k+1}) ≥ |y_j′|` (the lever arms) and
/// `W_j = (S_j/3 + d_j + Y_{j+1}) Δ_j² + 2 |Δ_j| V_{j+1} + W_{j+1} ≥ |y_j″|`; the value is `W₁`.
/// The insertion stage moves every point linearly in `t`: it adds nothing. `tests/lever_arm_bound.rs`
/// checks the bound against second differences.
pub fn rigid_path_curvature(robot: &Robot, tip_reach: f64, deltas: &[f64]) -> Result<f64, KinematicsError> {
    robot.check_angle_count(deltas)?;
    let (mut reach, mut speed, mut curvature) = (tip_reach, 0.0, 0.0);
    for (s, d) in robot.sections().iter().zip(deltas).rev() {
        let d = d.abs();
        // `reach` is Y_{j+1}, `speed` V_{j+1}, `curvature` W_{j+1} here.
        curvature += (s.arc_length / 3.0 + s.connector + reach) * d * d + 2.0 * d * speed;
        speed += d * (0.5 * s.arc_length + s.connector + reach);
        reach += s.straight_length();
    }
    Ok(curvature)
}

/// Unit z axis of a frame.
#[inline]
pub fn z_axis(frame: &Isometry3<f64>) -> Vector3<f64> {
    frame.rotation * Vector3::z()
}

/// Position of the backbone in a section's own frame; exposed for the collision envelope.
pub fn section_arc_point(robot: &Robot, section: usize, angle: f64, s: f64) -> Option<Vector3<f64>> {
    robot.sections().get(section).map(|sec| arc_point(sec, angle, s))
}
