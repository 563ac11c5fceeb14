//! The problem the iteration works on (the chain, its controlled frame, the optional stage and
//! the target), the state at one configuration, its forward kinematics and Jacobian
//! ([`evaluate`]) and the residual ([`residual`]).
//!
//! The variables are the section angles, then the stage position when the base moves: a stage
//! translates the whole robot by `s · direction` in the base frame, so it adds `s · direction`
//! to the point, nothing to the axis, and a constant Jacobian column `direction`.

use nalgebra::{Isometry3, Vector3};

use crate::robot::Robot;
use crate::small_angle::{sinc, sinc_derivative, versine_ratio, versine_ratio_derivative};

/// The checked problem.
pub(super) struct Problem<'a> {
    pub robot: &'a Robot,
    pub tip_from_point: Isometry3<f64>,
    pub links: Vec<Link>,
    /// The frame's origin and z axis in the tip frame.
    pub tool_offset: Vector3<f64>,
    pub tool_axis: Vector3<f64>,
    /// Target position in the base frame (at stage position 0).
    pub target: Vector3<f64>,
    /// Unit axis and cone half-angle.
    pub axis: Option<(Vector3<f64>, f64)>,
    /// Scale of the axis residual (mm/rad).
    pub axis_scale: f64,
    /// Unit direction and travel `[min, max]` of a moving stage (absent when the base is fixed).
    pub stage: Option<(Vector3<f64>, f64, f64)>,
}

impl<'a> Problem<'a> {
    pub fn new(robot: &'a Robot, tip_from_point: Isometry3<f64>, target: Vector3<f64>) -> Self {
        let links = robot
            .sections()
            .iter()
            .map(|s| Link { arc_length: s.arc_length, connector: s.connector, plane: s.plane.sin_cos() })
            .collect();
        Self {
            robot,
            tip_from_point,
            links,
            tool_offset: tip_from_point.translation.vector,
            tool_axis: tip_from_point.rotation * Vector3::z(),
            target,
            axis: None,
            axis_scale: robot.straight_length() + tip_from_point.translation.vector.norm(),
            stage: None,
        }
    }

    /// Number of variables: one per section, plus the stage.
    pub fn columns(&self) -> usize {
        self.links.len() + usize::from(self.stage.is_some())
    }

    /// Lower and upper bounds of the variables.
    pub fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        let mut hi: Vec<f64> = self.robot.sections().iter().map(|s| s.limit).collect();
        let mut lo: Vec<f64> = hi.iter().map(|h| -h).collect();
        if let Some((_, min, max)) = self.stage {
            lo.push(min);
            hi.push(max);
        }
        (lo, hi)
    }
}

/// The frame's position and axis with their Jacobians, and the residual built from them.
#[derive(Clone)]
pub(super) struct State {
    /// The variables: angles (rad), then the stage position (mm) when there is one.
    pub angles: Vec<f64>,
    pub position: Vector3<f64>,
    pub axis: Vector3<f64>,
    /// ∂position/∂x_j.
    pub jp: Vec<Vector3<f64>>,
    /// ∂axis/∂x_j.
    pub ju: Vec<Vector3<f64>>,
    /// Position residual (mm).
    pub rp: Vector3<f64>,
    /// Axis residual (mm-scaled) and its columns ∂/∂x_j: the vector `w (u − a)` when aiming at
    /// the target axis `a`, else the angle beyond the slack in the first component.
    pub ra: Vector3<f64>,
    pub ja: Vec<Vector3<f64>>,
    pub position_error: f64,
    pub axis_error: Option<f64>,
    pub cost: f64,
}

impl State {
    pub fn new(n: usize) -> Self {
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
pub(super) struct Link {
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
pub(super) fn evaluate(problem: &Problem, state: &mut State) {
    // The base-frame columns of the current section's base rotation.
    let (mut r0, mut r1, mut r2) = (Vector3::x(), Vector3::y(), Vector3::z());
    let mut pos = Vector3::zeros();
    let n = problem.links.len();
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
    // The rotation columns are about points of the robot, so they use the point before the
    // stage moves it (a rotation about w through e maps p − e whichever frame both are in).
    for (jp, ju) in state.jp[..n].iter_mut().zip(state.ju[..n].iter_mut()) {
        *jp += ju.cross(&p);
        *ju = ju.cross(&u);
    }
    state.position = p;
    if let Some((direction, _, _)) = problem.stage {
        state.position += direction * state.angles[n];
        state.jp[n] = direction;
        state.ju[n] = Vector3::zeros();
    }
    state.axis = u;
}

/// Residual and cost of `state` for the axis weight `weight` (mm/rad), penalising the axis's
/// angle beyond `slack` (rad) from the target axis.
pub(super) fn residual(problem: &Problem, state: &mut State, weight: f64, slack: f64) {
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
