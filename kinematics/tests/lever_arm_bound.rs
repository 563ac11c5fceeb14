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
