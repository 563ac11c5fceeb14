//! The cable map: pass-through coupling, the analytic Jacobian and the inverse map.

mod support;

use kinematics::{cable_map, KinematicsError};
use support::{cruciform, grid, series_unit};

#[test]
fn cable_on_a_neutral_plane_is_still_shortened_to_the_chord() {
    // domain.md: with one span at α = 85°, a cable on the neutral plane (δ = 0) is
    // 2 (S/α) sin(α/2) − S = 4.46 mm shorter than S. Cable l3 passes section 1 so.
    let robot = series_unit();
    let a = 85f64.to_radians();
    let d = cable_map::cable_deltas(&robot, &[a, 0.0]).unwrap();
    let expected = 2.0 * 50.0 / a * (a / 2.0).sin() - 50.0;
    assert!((expected + 4.46).abs() < 0.01, "hand value {expected}");
    assert!((d[2] - expected).abs() < 1e-12 && (d[3] - expected).abs() < 1e-12);
}

#[test]
fn distal_cables_of_the_cruciform_couple_to_proximal_angles() {
    // Cable c5 (θ = 45°) passes sections 1 and 2 off their neutral planes: its length changes
    // with α1 by the chord formula with δ = 15 cos 45°.
    let robot = cruciform();
    let a = 0.6;
    let l = cable_map::cable_length(&robot, &[a, 0.0, 0.0, 0.0], 4).unwrap();
    let delta = 15.0 * std::f64::consts::FRAC_PI_4.cos();
    let section1 = 2.0 * (50.0 / a - delta) * (a / 2.0).sin() + 10.0;
    assert!((l - (section1 + 64.0 + 60.0)).abs() < 1e-12);
}

#[test]
fn jacobian_matches_central_differences() {
    let robot = cruciform();
    let g = grid(80f64.to_radians(), 5);
    for &a in &g {
        let q = [a, -0.7 * a, 0.3, a * 0.5];
        let jac = cable_map::cable_jacobian(&robot, &q).unwrap();
        for j in 0..4 {
            let h = 1e-6;
            let mut qp = q;
            let mut qm = q;
            qp[j] += h;
            qm[j] -= h;
            let lp = cable_map::cable_lengths(&robot, &qp).unwrap();
            let lm = cable_map::cable_lengths(&robot, &qm).unwrap();
            for c in 0..8 {
                let fd = (lp[c] - lm[c]) / (2.0 * h);
                assert!((jac[(c, j)] - fd).abs() < 1e-6, "cable {c} section {j}");
            }
        }
    }
}

#[test]
fn lengths_to_angles_round_trip() {
    for robot in [series_unit(), cruciform()] {
        let lim = 85f64.to_radians();
        let g = grid(lim, 7);
        let n = robot.dof();
        for k in 0..g.len().pow(n as u32) {
            let q: Vec<f64> = (0..n).map(|j| g[(k / g.len().pow(j as u32)) % g.len()]).collect();
            let lengths = cable_map::cable_lengths(&robot, &q).unwrap();
            let back = cable_map::angles_from_lengths(&robot, &lengths, 0.05).expect("consistent lengths");
            for (a, b) in q.iter().zip(&back.angles) {
                assert!((a - b).abs() < 1e-9, "{q:?} -> {:?}", back.angles);
            }
            assert!(back.residual < 1e-9);
        }
    }
}

#[test]
fn slack_pair_is_rejected_and_named() {
    // Both cables of section 2 paid out by 0.3 mm: no shape makes both that long.
    let robot = series_unit();
    let mut lengths = cable_map::cable_lengths(&robot, &[0.4, 0.0]).unwrap();
    lengths[2] += 0.3;
    lengths[3] += 0.3;
    match cable_map::angles_from_lengths(&robot, &lengths, 0.05) {
        Err(KinematicsError::InconsistentCables { cable, section, excess, state, .. }) => {
            assert!(cable == "l3" || cable == "l4", "{cable}");
            assert_eq!(section, 2);
            assert!(excess > 0.05 && state.starts_with("slack"), "{excess} {state}");
        }
        other => panic!("expected an inconsistency, got {other:?}"),
    }
    // Within tolerance it passes and reports the residual.
    let mut lengths = cable_map::cable_lengths(&robot, &[0.4, 0.0]).unwrap();
    lengths[0] += 0.01;
    let ok = cable_map::angles_from_lengths(&robot, &lengths, 0.05).expect("within tolerance");
    assert!(ok.residual > 0.0 && ok.residual <= 0.01);
}

#[test]
fn over_tight_pair_is_rejected() {
    let robot = series_unit();
    let mut lengths = cable_map::cable_lengths(&robot, &[0.0, 0.0]).unwrap();
    lengths[0] -= 0.5;
    lengths[1] -= 0.5;
    match cable_map::angles_from_lengths(&robot, &lengths, 0.05) {
        Err(KinematicsError::InconsistentCables { state, section, .. }) => {
            assert_eq!(section, 1);
            assert!(state.starts_with("over-tight"), "{state}");
        }
        other => panic!("expected an inconsistency, got {other:?}"),
    }
}

#[test]
fn lengths_asking_beyond_the_limit_are_named_so() {
    let robot = series_unit();
    // Consistent lengths of a 95° bend of section 1: geometrically fine, but past the 85° limit.
    let unlimited = kinematics::Robot::new(
        "wide",
        robot
            .sections()
            .iter()
            .cloned()
            .map(|mut s| {
                s.limit = 120f64.to_radians();
                s
            })
            .collect(),
        robot.cables().to_vec(),
        None,
    )
    .unwrap();
    let lengths = cable_map::cable_lengths(&unlimited, &[95f64.to_radians(), 0.0]).unwrap();
    match cable_map::angles_from_lengths(&robot, &lengths, 0.05) {
        Err(KinematicsError::CablesBeyondLimit { section: 1, angle_deg, .. }) => {
            assert!((angle_deg - 95.0).abs() < 1e-6)
        }
        other => panic!("expected beyond-limit, got {other:?}"),
    }
}

#[test]
fn wrong_counts_and_bad_numbers_are_errors() {
    let robot = series_unit();
    assert!(matches!(
        cable_map::angles_from_lengths(&robot, &[60.0, 60.0], 0.05),
        Err(KinematicsError::CableCount { expected: 4, got: 2 })
    ));
    assert!(matches!(
        cable_map::angles_from_lengths(&robot, &[60.0, f64::NAN, 124.0, 124.0], 0.05),
        Err(KinematicsError::BadCableLength { index: 2 })
    ));
}
