//! What a reported head pose may be off by, and the margin it adds to a certification against
//! that report.
//!
//! A camera reports the head frame's pose with an error of at most `position_mm` at the head
//! frame's origin (the mouth opening's centre) and `angle_deg` of rotation about it, and with a
//! latency: by the time a motion is certified against the report, the head has moved on by at
//! most `head_speed × latency` (a bound on the speed of every head point). A rotation error `δ`
//! about the origin moves a head point at distance `ρ` from it by `2ρ·sin(δ/2) ≤ ρ·δ`, so every
//! head point the robot can come near lies within
//!
//! > `widening = position_mm + lever · angle + head_speed · latency`
//!
//! of where the report puts it, `lever` the largest `ρ` of those points: the corridor's length
//! to the posterior wall (the deepest point the swab reaches; the lips, teeth, tongue, palate,
//! tonsils and the face around the mouth are nearer the origin). A motion certified with the
//! margin widened by that much keeps the margin against the head wherever it really is.
//! scenes/README.md says how this adds to the scene's margin.

use files::values::NonNegative;
use schemars::JsonSchema;
use serde::Deserialize;

/// Default position error of a reported head pose (mm): about what a depth camera's face
/// tracking gives at half a metre; an assumption, not a measurement of ours.
pub const DEFAULT_POSITION_ERROR_MM: f64 = 1.0;
/// Default orientation error of a reported head pose (degrees); an assumption likewise.
pub const DEFAULT_ANGLE_ERROR_DEG: f64 = 1.0;

/// The head block's `uncertainty`: the error of the pose it reports.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct PoseUncertainty {
    /// Largest error of the head frame's origin (mm); 1 (assumed).
    pub position_mm: NonNegative,
    /// Largest rotation error about it (degrees); 1 (assumed).
    pub angle_deg: NonNegative,
}

impl Default for PoseUncertainty {
    fn default() -> Self {
        Self { position_mm: NonNegative(DEFAULT_POSITION_ERROR_MM), angle_deg: NonNegative(DEFAULT_ANGLE_ERROR_DEG) }
    }
}

impl PoseUncertainty {
    /// A report known exactly (no position or angle error): what a simulation that knows its
    /// true head reports, and the zero of the widening.
    pub fn exact() -> Self {
        Self { position_mm: NonNegative(0.0), angle_deg: NonNegative(0.0) }
    }

    /// A report's uncertainty: `position_mm` and `angle_deg` must be finite and ≥ 0.
    pub fn new(position_mm: f64, angle_deg: f64) -> Option<Self> {
        let ok = |v: f64| v.is_finite() && v >= 0.0;
        (ok(position_mm) && ok(angle_deg))
            .then_some(Self { position_mm: NonNegative(position_mm), angle_deg: NonNegative(angle_deg) })
    }

    /// How far (mm) a head point within `lever_mm` of the head frame's origin can be from where
    /// the report puts it, the head moving at most `head_speed_mm_s` during `latency_s` (see
    /// the module documentation). The inputs count by their size (a sign cannot make it
    /// smaller); a NaN gives NaN, which a certification refuses (`CertifyError::BadWidening`).
    pub fn widening(&self, lever_mm: f64, head_speed_mm_s: f64, latency_s: f64) -> f64 {
        self.position_mm.0 + lever_mm.abs() * self.angle_deg.0.to_radians() + head_speed_mm_s.abs() * latency_s.abs()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Worked by hand: 1 mm + 98 mm · 1° (1.710 mm) + 30 mm/s · 0.043 s (1.29 mm) = 4.000 mm.
    #[test]
    fn widening_adds_position_rotation_and_latency() {
        let u = PoseUncertainty::default();
        let w = u.widening(98.0, 30.0, 0.043);
        assert!((w - (1.0 + 98.0 * std::f64::consts::PI / 180.0 + 1.29)).abs() < 1e-12, "{w}");
        assert!((w - 4.0004).abs() < 1e-3, "{w}");
        let none = PoseUncertainty { position_mm: NonNegative(0.0), angle_deg: NonNegative(0.0) };
        assert_eq!(none.widening(98.0, 0.0, 0.0), 0.0);
        assert!(u.widening(f64::NAN, 0.0, 0.0).is_nan());
    }
}
