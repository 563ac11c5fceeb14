//! Path post-processing: bounded shortcutting and QP smoothing inside certified-free convex regions.
//!
//! Where to look:
//! - [`shortcut`](mod@shortcut): random or sweeping shortcuts, each proven with `motion_is_valid`;
//! - `resample`: path length, points along a path, resampling into knots by the metric;
//! - `regions`: axis-aligned boxes inside the certified weighted-L1 ball of a configuration;
//! - `cost`: the smoothness cost (squared second and third differences of the knots);
//! - `qp`: the clarabel problem over the knots;
//! - `pipeline`: shortcut, resample, regions, QP, re-check, shrink, fall back.
//!
//! Guarantee: every path this module returns has each of its segments either on a segment of the
//! input path or proven by `motion_is_valid`; the input is verified first unless told otherwise.

mod cost;
mod error;
mod pipeline;
mod qp;
mod regions;
mod resample;
pub mod shortcut;

pub use cost::{acceleration_cost, jerk_cost};
pub use error::SmoothingError;
pub use pipeline::{
    smooth_knots, smooth_path, FallbackReason, KnotSmoothing, SmoothingOutcome, SmoothingReport, SmoothingSettings,
};
pub use qp::{KnotQp, QpError, QpSettings, QpSettingsBuilder, QpSolution, QpStatus};
pub use regions::{build_regions, knot_bounds, CertifiedBox, KnotBounds, SegmentRegion};
pub use resample::{path_length, point_at, resample_path};
pub use shortcut::{shortcut, ShortcutOutcome, ShortcutSettings, ShortcutStrategy};

use crate::space::PlanningSpace;

/// Checks that a path is usable: non-empty, right dimension, finite, within the bounds; and that
/// the space itself has positive finite weights (the region construction divides by them).
pub(crate) fn check_path(space: &PlanningSpace, path: &[Vec<f64>]) -> Result<(), SmoothingError> {
    let dim = space.dim();
    if space.upper.len() != dim || space.weights.len() != dim {
        return Err(SmoothingError::BadSpace("lower, upper and weights differ in length".into()));
    }
    if let Some(j) = space.weights.iter().position(|w| !(w.is_finite() && *w > 0.0)) {
        return Err(SmoothingError::BadSpace(format!("weight {j} is not a positive finite number")));
    }
    if path.is_empty() {
        return Err(SmoothingError::EmptyPath);
    }
    for (index, q) in path.iter().enumerate() {
        if q.len() != dim {
            return Err(SmoothingError::Dimension { index, expected: dim, got: q.len() });
        }
        if q.iter().any(|v| !v.is_finite()) {
            return Err(SmoothingError::NonFinite { index });
        }
        if !space.contains(q) {
            return Err(SmoothingError::OutOfBounds { index });
        }
    }
    Ok(())
}
