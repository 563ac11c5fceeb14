//! One bending section under the constant-curvature model.
//!
//! Convention: the section maps its base frame to its end frame by `Rz(φ) · arc(α) · Rz(−φ)`
//! followed by the connector along the new z, where `arc(α)` bends a length-S arc in the x-z
//! plane toward +x, ending rotated by Ry(α). Frames carry no twist.

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};

use crate::robot::Section;
use crate::small_angle::{sinc, sinc_derivative, versine_ratio, versine_ratio_derivative};

/// Everything about one section at one angle that the chain and cable map reuse.
#[derive(Debug, Clone, Copy)]
pub struct SectionPose {
    /// The sheet's distal end (before the connector) in the section's base frame.
    pub start_from_arc_end: Isometry3<f64>,
    /// The connector's distal face in the section's base frame.
    pub start_from_end: Isometry3<f64>,
}

/// Unit axis, in the section's base frame, about which a positive α rotates the end.
#[inline]
pub fn bending_axis(section: &Section) -> Vector3<f64> {
    let (s, c) = section.plane.sin_cos();
    Vector3::new(-s, c, 0.0)
}

/// Unit direction, in the section's base frame, toward which a positive α moves the end.
#[inline]
pub fn bending_direction(section: &Section) -> Vector3<f64> {
    let (s, c) = section.plane.sin_cos();
    Vector3::new(c, s, 0.0)
}

/// Rotation of the sheet's frame after bending by `angle`.
#[inline]
fn arc_rotation(section: &Section, angle: f64) -> UnitQuaternion<f64> {
    let (sh, ch) = (0.5 * angle).sin_cos();
    let (sp, cp) = section.plane.sin_cos();
    // Rotation by `angle` about (−sin φ, cos φ, 0).
    UnitQuaternion::new_unchecked(Quaternion::new(ch, -sp * sh, cp * sh, 0.0))
}

/// Position of the backbone at arc length `s` ∈ [0, S] of the sheet, in the section's base frame.
#[inline]
pub fn arc_point(section: &Section, angle: f64, s: f64) -> Vector3<f64> {
    let a = angle * s / section.arc_length;
    let radial = s * versine_ratio(a);
    let (sp, cp) = section.plane.sin_cos();
    Vector3::new(radial * cp, radial * sp, s * sinc(a))
}

/// Frame of the backbone at arc length `s` ∈ [0, S] of the sheet, in the section's base frame.
#[inline]
pub fn start_from_arc_point(section: &Section, angle: f64, s: f64) -> Isometry3<f64> {
    let a = angle * s / section.arc_length;
    Isometry3::from_parts(Translation3::from(arc_point(section, angle, s)), arc_rotation(section, a))
}

/// The pose of a section at bending angle `angle` (rad).
#[inline]
pub fn section_pose(section: &Section, angle: f64) -> SectionPose {
    section_pose_with(section, section.plane.sin_cos(), angle)
}

/// [`section_pose`] with the plane's (sin φ, cos φ) given, as the robot caches them.
#[inline]
pub fn section_pose_with(section: &Section, (sp, cp): (f64, f64), angle: f64) -> SectionPose {
    // One sin_cos of α/2 and one of φ give everything: sin α = 2 sh ch, cos α = 1 − 2 sh²,
    // sinc α = ch · sinc(α/2), (1 − cos α)/α = (α/2) sinc²(α/2).
    let half = 0.5 * angle;
    let (sh, ch) = half.sin_cos();
    let h = if half.abs() < 1e-3 { sinc(half) } else { sh / half };
    let s = section.arc_length;
    let radial = s * half * h * h;
    let along = s * ch * h;
    let (sa, ca) = (2.0 * sh * ch, 1.0 - 2.0 * sh * sh);
    let rot = UnitQuaternion::new_unchecked(Quaternion::new(ch, -sp * sh, cp * sh, 0.0));
    let arc_end = Vector3::new(radial * cp, radial * sp, along);
    let d = section.connector;
    let end = arc_end + Vector3::new(sa * cp * d, sa * sp * d, ca * d);
    SectionPose {
        start_from_arc_end: Isometry3::from_parts(Translation3::from(arc_end), rot),
        start_from_end: Isometry3::from_parts(Translation3::from(end), rot),
    }
}

/// d/dα of the sheet's end position in the section's base frame.
#[inline]
pub fn arc_end_derivative(section: &Section, angle: f64) -> Vector3<f64> {
    let s = section.arc_length;
    let radial = s * versine_ratio_derivative(angle);
    let (sp, cp) = section.plane.sin_cos();
    Vector3::new(radial * cp, radial * sp, s * sinc_derivative(angle))
}

/// Length of a cable over the sheet and connector of a section, for a cable offset `offset`
/// (δ = r cos(θ − φ)) toward the bending direction: N chords `2N (S/α − δ) sin(α/2N)`, written
/// as `(S − δα) · sinc(α/2N)` so that it is exact at α = 0, plus the connector thickness.
#[inline]
pub fn cable_span_length(section: &Section, angle: f64, offset: f64) -> f64 {
    let n = f64::from(section.spans);
    (section.arc_length - offset * angle) * sinc(angle / (2.0 * n)) + section.connector
}

/// d/dα of [`cable_span_length`].
#[inline]
pub fn cable_span_derivative(section: &Section, angle: f64, offset: f64) -> f64 {
    let n2 = 2.0 * f64::from(section.spans);
    let u = angle / n2;
    -offset * sinc(u) + (section.arc_length - offset * angle) * sinc_derivative(u) / n2
}

#[cfg(test)]
mod tests {
    use super::*;

    fn section(plane_deg: f64, spans: u32) -> Section {
        Section {
            arc_length: 50.0,
            connector: 10.0,
            plane: plane_deg.to_radians(),
            limit: 85f64.to_radians(),
            spans,
            sheet_thickness: 0.3,
            sheet_width: 10.0,
            body_radius: 21.0,
        }
    }

    #[test]
    fn pose_agrees_with_the_arc_point_and_rotation_forms() {
        // section_pose uses half-angle identities; arc_point/start_from_arc_point do not.
        for &a in &[-1.48, -0.3, -2e-4, 0.0, 7e-4, 0.9, 1.48] {
            let s = section(30.0, 1);
            let p = section_pose(&s, a);
            let f = start_from_arc_point(&s, a, s.arc_length);
            assert!((p.start_from_arc_end.translation.vector - f.translation.vector).norm() < 1e-12);
            assert!(p.start_from_arc_end.rotation.angle_to(&f.rotation) < 1e-12);
            let z = f.rotation * Vector3::z();
            assert!((p.start_from_end.translation.vector - (f.translation.vector + z * s.connector)).norm() < 1e-12);
        }
    }

    #[test]
    fn straight_section_is_a_translation_along_z() {
        let p = section_pose(&section(37.0, 1), 0.0);
        assert!((p.start_from_end.translation.vector - Vector3::new(0.0, 0.0, 60.0)).norm() < 1e-15);
        assert!(p.start_from_end.rotation.angle() < 1e-15);
    }

    #[test]
    fn quarter_turn_ends_at_radius_by_radius() {
        // α = 90° over S: R = 2S/π; the sheet ends at (R, 0, R) pointing along +x.
        let s = section(0.0, 1);
        let a = std::f64::consts::FRAC_PI_2;
        let r = s.arc_length / a;
        let p = section_pose(&s, a);
        let end = p.start_from_arc_end.translation.vector;
        assert!((end - Vector3::new(r, 0.0, r)).norm() < 1e-12);
        let z = p.start_from_end.rotation * Vector3::z();
        assert!((z - Vector3::x()).norm() < 1e-12);
        assert!((p.start_from_end.translation.vector - Vector3::new(r + 10.0, 0.0, r)).norm() < 1e-12);
    }

    #[test]
    fn positive_angle_moves_toward_the_plane_direction() {
        let s = section(90.0, 1);
        let p = section_pose(&s, 0.5);
        let e = p.start_from_end.translation.vector;
        assert!(e.y > 1.0 && e.x.abs() < 1e-12);
    }

    #[test]
    fn chord_cable_matches_the_papers_radius_form() {
        // Eq. (35): l1 = 2 (R − r) sin(α/2) + d.
        let s = section(0.0, 1);
        for &a in &[-1.4_f64, -0.2, 0.3, 1.48] {
            let r = s.arc_length / a;
            let paper = 2.0 * (r - 15.0) * (a / 2.0).sin() + 10.0;
            assert!((cable_span_length(&s, a, 15.0) - paper).abs() < 1e-12);
        }
    }

    #[test]
    fn spans_approach_the_arc_model() {
        // N chords tend to the arc length S − δα as N grows.
        let a = 85f64.to_radians();
        let arc = 50.0 - 15.0 * a + 10.0;
        let e1 = arc - cable_span_length(&section(0.0, 1), a, 15.0);
        let e3 = arc - cable_span_length(&section(0.0, 3), a, 15.0);
        let e10 = arc - cable_span_length(&section(0.0, 10), a, 15.0);
        assert!(e1 > e3 && e3 > e10 && e10 > 0.0 && e10 < 0.05);
    }

    #[test]
    fn span_derivative_matches_central_difference() {
        for spans in [1, 3] {
            let s = section(0.0, spans);
            for &a in &[-1.4, -1e-5, 0.0, 0.4, 1.48] {
                let h = 1e-6;
                let fd = (cable_span_length(&s, a + h, 15.0) - cable_span_length(&s, a - h, 15.0)) / (2.0 * h);
                assert!((cable_span_derivative(&s, a, 15.0) - fd).abs() < 1e-7);
            }
        }
    }
}
