//! `forward::lever_arms` bounds the speed of every robot point: checked against central
//! differences of body-surface points and of points attached to the tip.

mod support;

use kinematics::forward;
use nalgebra::{Isometry3, Translation3, Vector3};
use proptest::prelude::*;

const TIP_REACH: f64 = 170.0;

/// Points on the body surface along the whole backbone and points out to `TIP_REACH` beyond
/// the tip, as functions of the angles.
fn sample_points(robot: &kinematics::Robot, q: &[f64]) -> Vec<Vector3<f64>> {
    let mut out = Vec::new();
    let r = robot.max_body_radius();
    let n = 60;
    for k in 0..=n {
        let s = robot.straight_length() * k as f64 / n as f64;
        let f = forward::base_from_backbone(robot, q, s).unwrap();
        for (dx, dy) in [(0.0, 0.0), (r, 0.0), (-r, 0.0), (0.0, r), (0.0, -r)] {
            out.push((f * nalgebra::Point3::new(dx, dy, 0.0)).coords);
        }
    }
    let tip = forward::base_from_tip(robot, q).unwrap();
    for p in [
        Vector3::new(0.0, 0.0, TIP_REACH),
        Vector3::new(TIP_REACH * 0.6, 0.0, TIP_REACH * 0.8),
        Vector3::new(0.0, -TIP_REACH, 0.0),
    ] {
        out.push((tip * Isometry3::from_parts(Translation3::from(p), Default::default())).translation.vector);
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn no_point_moves_faster_than_its_lever_arm(q in prop::array::uniform4(-1.48f64..1.48)) {
        let robot = support::cruciform();
        let arms = forward::lever_arms(&robot, TIP_REACH);
        let h = 1e-6;
        for j in 0..4 {
            let mut qp = q;
            let mut qm = q;
            qp[j] += h;
            qm[j] -= h;
            let (a, b) = (sample_points(&robot, &qp), sample_points(&robot, &qm));
            let fastest = a.iter().zip(&b).map(|(p, m)| (p - m).norm() / (2.0 * h)).fold(0.0, f64::max);
            prop_assert!(fastest <= arms[j] + 1e-6, "section {}: {} > arm {}", j + 1, fastest, arms[j]);
        }
    }
}

#[test]
fn arms_are_the_distal_lengths_worked_by_hand() {
    // Cruciform: sections 50+10, 50+14, 50+10, 50+14; arm_j = S/2 + d_j + distal + reach.
    let robot = support::cruciform();
    let arms = forward::lever_arms(&robot, 100.0);
    let expected = [
        25.0 + 10.0 + 64.0 + 60.0 + 64.0 + 100.0,
        25.0 + 14.0 + 124.0 + 100.0,
        25.0 + 10.0 + 64.0 + 100.0,
        25.0 + 14.0 + 100.0,
    ];
    for (a, e) in arms.iter().zip(expected) {
        assert!((a - e).abs() < 1e-12);
    }
    // Without a tool the body radius is the reach beyond the backbone.
    assert!((forward::lever_arms(&robot, 0.0)[3] - (39.0 + 21.0)).abs() < 1e-12);
}

/// Points rigidly attached to the tip, out to `TIP_REACH`, as functions of the angles.
fn tip_points(robot: &kinematics::Robot, q: &[f64]) -> Vec<Vector3<f64>> {
    let tip = forward::base_from_tip(robot, q).unwrap();
    [
        Vector3::zeros(),
        Vector3::new(0.0, 0.0, TIP_REACH),
        Vector3::new(TIP_REACH * 0.6, 0.0, TIP_REACH * 0.8),
        Vector3::new(0.0, -TIP_REACH, 0.0),
        Vector3::new(-TIP_REACH * 0.48, TIP_REACH * 0.6, -TIP_REACH * 0.64),
    ]
    .iter()
    .map(|p| (tip * nalgebra::Point3::from(*p)).coords)
    .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    /// `rigid_path_curvature` bounds the second differences of tip-attached points along
    /// straight motions in angle space, and with it the displacement between any two times
    /// is within `|t − s| (chord + W)`.
    #[test]
    fn a_tip_point_path_curves_no_more_than_the_bound(
        q in prop::array::uniform4(-1.48f64..1.48),
        delta in prop::array::uniform4(-0.6f64..0.6),
    ) {
        let robot = support::cruciform();
        let w = forward::rigid_path_curvature(&robot, TIP_REACH, &delta).unwrap();
        let at = |t: f64| -> Vec<Vector3<f64>> {
            let a: Vec<f64> = q.iter().zip(&delta).map(|(a, d)| a + t * d).collect();
            tip_points(&robot, &a)
        };
        let h = 1e-3;
        let n = 20;
        let path: Vec<Vec<Vector3<f64>>> = (0..=n).map(|k| at(k as f64 / n as f64)).collect();
        for (k, c) in path.iter().enumerate() {
            let t = k as f64 / n as f64;
            let (m, p) = (at(t - h), at(t + h));
            for ((m, c), p) in m.iter().zip(c).zip(&p) {
                let second = (p - 2.0 * c + m).norm() / (h * h);
                prop_assert!(second <= w * (1.0 + 1e-4) + 1e-6, "t {}: {} > bound {}", t, second, w);
            }
        }
        for i in 0..path[0].len() {
            let chord = (path[n][i] - path[0][i]).norm();
            for (a, from) in path.iter().enumerate() {
                for (b, to) in path.iter().enumerate().skip(a + 1) {
                    let dt = (b - a) as f64 / n as f64;
                    let moved = (to[i] - from[i]).norm();
                    prop_assert!(moved <= dt * (chord + w) + 1e-9, "point {}: {} > {}", i, moved, dt * (chord + w));
                }
            }
        }
    }
}

#[test]
fn the_curvature_bound_worked_by_hand() {
    // Only the last section turns, by Δ: W = (S/3 + d + reach) Δ² (no distal speed).
    let robot = support::cruciform();
    let w = forward::rigid_path_curvature(&robot, 100.0, &[0.0, 0.0, 0.0, 0.5]).unwrap();
    assert!((w - (50.0 / 3.0 + 14.0 + 100.0) * 0.25).abs() < 1e-12);
    // The third and the fourth: W = (S/3 + d + 64 + 100) Δ₃² + 2 |Δ₃| V₄ + W₄,
    // V₄ = (25 + 14 + 100) |Δ₄|.
    let (d3, d4) = (0.2, -0.5);
    let w4 = (50.0 / 3.0 + 14.0 + 100.0) * d4 * d4;
    let expected = (50.0 / 3.0 + 10.0 + 64.0 + 100.0) * d3 * d3 + 2.0 * d3 * (139.0 * 0.5) + w4;
    let got = forward::rigid_path_curvature(&robot, 100.0, &[0.0, 0.0, d3, d4]).unwrap();
    assert!((got - expected).abs() < 1e-12, "{got} vs {expected}");
    assert!(forward::rigid_path_curvature(&robot, 100.0, &[0.0; 3]).is_err());
}
