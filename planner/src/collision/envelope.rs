//! The robot body as a chain of capsules that provably covers it.
//!
//! **Body model.** The body of section `i` is the tube of radius `body_radius` around its
//! backbone (sheet arc, then connector), i.e. every point `backbone(s) + ρ·n` with `n` normal to
//! the tangent and `ρ ≤ body_radius`; the tool (suction cup and camera) is a capsule of radius
//! `tool_radius` from the tip face centre to the tool origin.
//!
//! **Envelope.** Each sheet is split into `k` equal chords. A chord of an arc of radius
//! `R = S/|α|` spanning `Δθ = |α|/k` (arc length `Δs = S/k`) is at most the sagitta
//! `h = R (1 − cos(Δθ/2)) = (c/2)·tan(Δθ/4) ≤ κ Δs² / 8 = |α| S / (8 k²)` from the arc
//! (`c` = chord length, `κ = |α|/S`). By the triangle inequality every body point
//! `backbone(s) + ρ n` is within `h + body_radius` of the chord that spans `s`, so the capsule
//! of radius `body_radius + h` over each chord covers the tube over its arc piece. The radius
//! uses `h` at the current angle (exactly `body_radius` when straight); `k` is fixed per section
//! from its limit so that the excess never exceeds `max_excess`:
//!
//! > `k = ⌈√(limit · S / (8 · max_excess))⌉`, so `h ≤ limit · S / (8 k²) ≤ max_excess`.
//!
//! For the cruciform robot (S = 50 mm, limit 85°) and the default `max_excess = 0.25 mm`,
//! `k = 7` and `h ≤ 0.19 mm`. Connectors are capsules of `body_radius` along their axis (they
//! cover the connector cylinder); caps reach `radius` beyond each piece, which only adds volume.
//! `tests/collision_envelope.rs` checks the cover numerically on random configurations.

use nalgebra::{Isometry3, Point3, Quaternion, UnitQuaternion, Vector3};

use kinematics::Robot;

use super::parts::PartId;
use super::CollisionError;

/// One capsule of the envelope, in the frame the envelope was posed in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyCapsule {
    pub part: PartId,
    pub a: Point3<f64>,
    pub b: Point3<f64>,
    pub radius: f64,
}

/// Per-section constants of the chord subdivision.
#[derive(Debug, Clone)]
struct SectionChords {
    chords: usize,
    arc_length: f64,
    connector: f64,
    body_radius: f64,
    plane_sin: f64,
    plane_cos: f64,
}

/// The capsule envelope of a robot: fixed chord counts and the tool capsule.
#[derive(Debug, Clone)]
pub struct Envelope {
    sections: Vec<SectionChords>,
    max_excess: f64,
    tool_radius: f64,
    tip_from_tool: Isometry3<f64>,
    has_tool: bool,
}

impl Envelope {
    /// Default largest radius excess of a sheet capsule over the body radius (mm).
    pub const DEFAULT_MAX_EXCESS: f64 = 0.25;
    /// Default radius of the tool capsule (suction cup and camera) (mm).
    pub const DEFAULT_TOOL_RADIUS: f64 = 10.0;

    /// Builds the envelope of `robot`. `tool_radius` (mm) is the radius of the tool capsule;
    /// `max_excess` (mm) bounds the sagitta added to the body radius.
    pub fn new(robot: &Robot, tool_radius: f64, max_excess: f64) -> Result<Self, CollisionError> {
        if !(tool_radius.is_finite() && tool_radius > 0.0) {
            return Err(CollisionError::BadParameter(format!("tool_radius must be positive mm, got {tool_radius}")));
        }
        if !(max_excess.is_finite() && max_excess > 0.0) {
            return Err(CollisionError::BadParameter(format!("max_excess must be positive mm, got {max_excess}")));
        }
        let sections = robot
            .sections()
            .iter()
            .map(|s| {
                let (plane_sin, plane_cos) = s.plane.sin_cos();
                SectionChords {
                    chords: chords_for(s.arc_length, s.limit, max_excess),
                    arc_length: s.arc_length,
                    connector: s.connector,
                    body_radius: s.body_radius,
                    plane_sin,
                    plane_cos,
                }
            })
            .collect();
        let (tip_from_tool, has_tool) = match robot.tip_from_tool() {
            Some(t) => (*t, true),
            None => (Isometry3::identity(), false),
        };
        Ok(Self { sections, max_excess, tool_radius, tip_from_tool, has_tool })
    }

    /// Number of chords of each section's sheet.
    pub fn chords(&self) -> Vec<usize> {
        self.sections.iter().map(|s| s.chords).collect()
    }

    /// The largest sagitta excess allowed when the envelope was built (mm).
    pub fn max_excess(&self) -> f64 {
        self.max_excess
    }

    /// Radius of the tool capsule (mm).
    pub fn tool_radius(&self) -> f64 {
        self.tool_radius
    }

    /// The tool frame in the tip frame (identity when the robot defines no tool).
    pub fn tip_from_tool(&self) -> &Isometry3<f64> {
        &self.tip_from_tool
    }

    /// Number of capsules per posed robot (sheets' chords, connectors, tool), without a swab.
    pub fn capsule_count(&self) -> usize {
        self.sections.iter().map(|s| s.chords + 1).sum::<usize>() + usize::from(self.has_tool)
    }

    /// Largest distance of any envelope point of the tool from the tip origin (mm); 0 without
    /// a tool.
    pub fn tool_reach(&self) -> f64 {
        if self.has_tool {
            self.tip_from_tool.translation.vector.norm() + self.tool_radius
        } else {
            0.0
        }
    }

    /// The capsules of the robot at `angles` (one per section), posed by `frame_from_base`.
    /// Angles are not checked against limits here.
    pub fn capsules(&self, angles: &[f64], frame_from_base: &Isometry3<f64>) -> Vec<BodyCapsule> {
        let mut out = Vec::with_capacity(self.capsule_count());
        self.for_each_capsule(angles, frame_from_base, |part, a, b, radius| {
            out.push(BodyCapsule { part, a: a.into(), b: b.into(), radius })
        });
        out
    }

    /// Calls `sink(part, a, b, radius)` for each capsule, base to tip (sheet chords of link 1,
    /// connector 1, ..., connector N, tool), and returns `frame_from_tip`.
    ///
    /// Chord end points come from rotating the chord direction by Δθ per chord (two sin_cos per
    /// section), not from one arc evaluation per point: this is the hot path of every query.
    pub(crate) fn for_each_capsule(
        &self,
        angles: &[f64],
        frame_from_base: &Isometry3<f64>,
        mut sink: impl FnMut(PartId, Vector3<f64>, Vector3<f64>, f64),
    ) -> Isometry3<f64> {
        let mut rot = frame_from_base.rotation;
        let mut p = frame_from_base.translation.vector;
        for (i, (sec, &alpha)) in self.sections.iter().zip(angles).enumerate() {
            let k = sec.chords as f64;
            let ds = sec.arc_length / k;
            let half = 0.5 * alpha / k;
            let (sh, ch) = half.sin_cos();
            let chord = ds * sinc_from(half, sh);
            // Sagitta (c/2)·tan(Δθ/4) = (c/2)·|sin(Δθ/2)| / (1 + cos(Δθ/2)): no division by α.
            let radius = sec.body_radius + 0.5 * chord * sh.abs() / (1.0 + ch);
            // Bending direction and axis of this section, in the posing frame.
            let e = rot * Vector3::new(sec.plane_cos, sec.plane_sin, 0.0);
            let z = rot * Vector3::z();
            // Chord j points at angle (j + ½)Δθ from the section's axis toward e.
            let (sd, cd) = (2.0 * sh * ch, ch * ch - sh * sh);
            let (mut s, mut c) = (sh, ch);
            for _ in 0..sec.chords {
                let next = p + (e * s + z * c) * chord;
                sink(PartId::Section(i + 1), p, next, radius);
                p = next;
                (s, c) = (s * cd + c * sd, c * cd - s * sd);
            }
            // Rotation by α about (−sin φ, cos φ, 0), the convention of kinematics::section.
            let (sa, ca) = (0.5 * alpha).sin_cos();
            let q = UnitQuaternion::new_unchecked(Quaternion::new(ca, -sec.plane_sin * sa, sec.plane_cos * sa, 0.0));
            rot *= q;
            let end = p + rot * Vector3::z() * sec.connector;
            sink(PartId::Connector(i + 1), p, end, sec.body_radius);
            p = end;
        }
        let frame_from_tip = Isometry3::from_parts(p.into(), rot);
        if self.has_tool {
            let tool = frame_from_tip * self.tip_from_tool;
            sink(PartId::Tool, p, tool.translation.vector, self.tool_radius);
        }
        frame_from_tip
    }
}

/// Chords per sheet so that the sagitta at the limit is at most `max_excess`:
/// `k = ⌈√(limit · S / (8 · max_excess))⌉` (at least 1).
pub fn chords_for(arc_length: f64, limit: f64, max_excess: f64) -> usize {
    let k = (limit.abs() * arc_length / (8.0 * max_excess)).sqrt().ceil();
    // Finite and positive by the robot's and the caller's validation; cap absurd requests.
    (k as usize).clamp(1, 10_000)
}

/// The sagitta of one chord of a sheet of arc length `arc_length` bent by `angle` and split into
/// `chords` chords: `R (1 − cos(Δθ/2))` with `Δθ = |angle| / chords` (mm).
pub fn sagitta(arc_length: f64, angle: f64, chords: usize) -> f64 {
    let k = chords.max(1) as f64;
    let half = 0.5 * angle / k;
    let (sh, ch) = half.sin_cos();
    0.5 * (arc_length / k) * sinc_from(half, sh) * sh.abs() / (1.0 + ch)
}

/// sin(x)/x given sin(x), with the series near zero.
#[inline]
fn sinc_from(x: f64, sin_x: f64) -> f64 {
    if x.abs() < 1e-4 {
        1.0 - x * x / 6.0
    } else {
        sin_x / x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chord_count_for_the_cruciform_sheet() {
        let k = chords_for(50.0, 85f64.to_radians(), 0.25);
        assert_eq!(k, 7);
        let h = sagitta(50.0, 85f64.to_radians(), k);
        assert!(h <= 0.25 && h > 0.18, "{h}");
        // The bound κΔs²/8 dominates the exact sagitta.
        assert!(h <= 85f64.to_radians() * 50.0 / (8.0 * 49.0));
    }

    #[test]
    fn sagitta_matches_the_radius_form() {
        let (s, a, k) = (50.0, 1.2, 5);
        let r = s / a;
        let exact = r * (1.0 - (a / k as f64 / 2.0).cos());
        assert!((sagitta(s, a, k) - exact).abs() < 1e-12);
        assert_eq!(sagitta(s, 0.0, k), 0.0);
    }
}
