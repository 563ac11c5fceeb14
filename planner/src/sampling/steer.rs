//! The extension step: how far a tree may reach from a node toward a target.
//!
//! With clearance-aware steps a node with free radius `c` may reach up to `max(step, c)`: every
//! configuration within `c` of it is valid, so a long move there is cheap to certify, while the
//! base step keeps progress going near obstacles. The step only proposes; every edge is still
//! accepted by `motion_is_valid` alone.

use crate::space::PlanningSpace;

use super::query::PlanError;

/// Fraction of the space's metric diameter used as the base step when none is given.
pub const DEFAULT_STEP_FRACTION: f64 = 0.1;

/// Metric diameter of the space's box: the distance between opposite corners.
pub fn diameter(space: &PlanningSpace) -> f64 {
    space.distance(&space.lower, &space.upper)
}

/// The base step to use: `step` if given (must be positive and finite), otherwise
/// [`DEFAULT_STEP_FRACTION`] of the diameter.
pub(crate) fn base_step(space: &PlanningSpace, step: Option<f64>) -> Result<f64, PlanError> {
    let s = step.unwrap_or_else(|| DEFAULT_STEP_FRACTION * diameter(space));
    if s.is_finite() && s > 0.0 {
        Ok(s)
    } else {
        Err(PlanError::BadQuery(format!("the extension step must be positive and finite, got {s}")))
    }
}

/// How far a node with free radius `radius` may reach.
#[inline]
pub(crate) fn reach(base: f64, radius: f64, clearance_aware: bool) -> f64 {
    if clearance_aware {
        base.max(radius)
    } else {
        base
    }
}

/// Writes into `out` the point at most `reach` (metric) from `from` toward `to`, whose distance
/// from `from` is `dist`. Returns whether `out` is `to` itself (copied exactly, so trees can
/// meet bit for bit).
#[inline]
pub(crate) fn steer(from: &[f64], to: &[f64], dist: f64, reach: f64, out: &mut [f64]) -> bool {
    if dist <= reach {
        out.copy_from_slice(to);
        true
    } else {
        let t = reach / dist;
        for ((o, a), b) in out.iter_mut().zip(from).zip(to) {
            *o = a + (b - a) * t;
        }
        false
    }
}
