//! The series unit against the seed paper's closed forms, evaluated independently here:
//! tip position eqs. (43)-(45) (= (10)-(12) with R = S/α) and cable lengths eqs. (35)-(42).

mod support;

use kinematics::{cable_map, forward};
use support::{grid, series_unit};

const S: f64 = 50.0;
const D1: f64 = 10.0;
const D2: f64 = 14.0;
const R1: f64 = 15.0;
const R2: f64 = 15.0;

/// Eqs. (43)-(45); valid for α1, α2 ≠ 0 as the paper states.
fn paper_tip(a1: f64, a2: f64) -> [f64; 3] {
    let x = (S / a1) * (1.0 - a1.cos()) + D1 * a1.sin() + (S / a2) * a1.sin() * a2.sin() + D2 * a1.sin() * a2.cos();
    let y = (S / a2) * (1.0 - a2.cos()) + D2 * a2.sin();
    let z = (S / a1) * a1.sin() + D1 * a1.cos() + (S / a2) * a2.sin() * a1.cos() + D2 * a1.cos() * a2.cos();
    [x, y, z]
}

/// Eqs. (35), (36), (41), (42) with R = S/α.
fn paper_cables(a1: f64, a2: f64) -> [f64; 4] {
    let (rr1, rr2) = (S / a1, S / a2);
    let (h1, h2) = ((a1 / 2.0).sin(), (a2 / 2.0).sin());
    [
        2.0 * (rr1 - R1) * h1 + D1,
        2.0 * (rr1 + R1) * h1 + D1,
        2.0 * rr1 * h1 + 2.0 * (rr2 - R2) * h2 + D1 + D2,
        2.0 * rr1 * h1 + 2.0 * (rr2 + R2) * h2 + D1 + D2,
    ]
}

/// Many configurations over the whole range, skipping |α| < 1e-3 where the paper's forms
/// divide by nearly zero and lose their own precision.
fn configurations() -> Vec<(f64, f64)> {
    let g = grid(85f64.to_radians(), 36);
    let mut out = Vec::new();
    for &a1 in &g {
        for &a2 in &g {
            if a1.abs() > 1e-3 && a2.abs() > 1e-3 {
                out.push((a1, a2));
            }
        }
    }
    assert!(out.len() > 1000);
    out
}

#[test]
fn tip_matches_equations_43_to_45() {
    let robot = series_unit();
    for (a1, a2) in configurations() {
        let tip = forward::base_from_tip(&robot, &[a1, a2]).unwrap().translation.vector;
        let paper = paper_tip(a1, a2);
        for k in 0..3 {
            assert!((tip[k] - paper[k]).abs() < 1e-9, "axis {k} at ({a1}, {a2}): model {} paper {}", tip[k], paper[k]);
        }
    }
}

#[test]
fn cables_match_equations_35_to_42() {
    let robot = series_unit();
    for (a1, a2) in configurations() {
        let lengths = cable_map::cable_lengths(&robot, &[a1, a2]).unwrap();
        let paper = paper_cables(a1, a2);
        for k in 0..4 {
            assert!((lengths[k] - paper[k]).abs() < 1e-9, "cable {} at ({a1}, {a2})", k + 1);
        }
    }
}

#[test]
fn cable_deltas_match_equations_19_to_24() {
    // Eqs. (19)-(22): Δl = l − (straight length); eqs. (23)/(24) for the first pair.
    let robot = series_unit();
    for (a1, a2) in configurations() {
        let deltas = cable_map::cable_deltas(&robot, &[a1, a2]).unwrap();
        let dl1 = 2.0 * (S / a1 - R1) * (a1 / 2.0).sin() - S;
        let dl2 = 2.0 * (S / a1 + R1) * (a1 / 2.0).sin() - S;
        assert!((deltas[0] - dl1).abs() < 1e-9 && (deltas[1] - dl2).abs() < 1e-9);
        // Eqs. (26)-(33): Δl3 = Δl0 + Δl32 with Δl0 the chord's shortening.
        let dl0 = 2.0 * S / a1 * (a1 / 2.0).sin() - S;
        let dl32 = 2.0 * (S / a2 - R2) * (a2 / 2.0).sin() - S;
        assert!((deltas[2] - (dl0 + dl32)).abs() < 1e-9);
    }
}

#[test]
fn straight_unit_matches_equation_13() {
    let robot = series_unit();
    let tip = forward::base_from_tip(&robot, &[0.0, 0.0]).unwrap();
    assert_eq!(tip.translation.vector, nalgebra::Vector3::new(0.0, 0.0, 2.0 * S + D1 + D2));
    assert_eq!(
        cable_map::cable_lengths(&robot, &[0.0, 0.0]).unwrap(),
        vec![S + D1, S + D1, 2.0 * S + D1 + D2, 2.0 * S + D1 + D2]
    );
}

#[test]
fn tip_is_continuous_through_zero() {
    // The model has no 1/α: values just off zero, at zero and on both sides of the series
    // switch agree to first order, with no NaN anywhere.
    let robot = series_unit();
    let at_zero = forward::base_from_tip(&robot, &[0.0, 0.0]).unwrap().translation.vector;
    for &a in &[1e-12, -1e-9, 1e-6, -1e-4, 0.999_999e-3, 1.000_001e-3] {
        for cfg in [[a, 0.0], [0.0, a], [a, -a]] {
            let tip = forward::base_from_tip(&robot, &cfg).unwrap().translation.vector;
            assert!(tip.iter().all(|v| v.is_finite()));
            // |dp/dα| ≤ 124 mm/rad (lever arm of the whole unit), so the tip moves ≤ 2·124·|a|.
            assert!((tip - at_zero).norm() <= 2.0 * 124.0 * a.abs() + 1e-12, "{cfg:?}");
            let cables = cable_map::cable_lengths(&robot, &cfg).unwrap();
            assert!(cables.iter().all(|v| v.is_finite()));
        }
    }
    // Across the switch between series and closed form the value is continuous to 1e-12.
    let e = 1e-3;
    let below = forward::base_from_tip(&robot, &[e * (1.0 - 1e-12), e]).unwrap().translation.vector;
    let above = forward::base_from_tip(&robot, &[e * (1.0 + 1e-12), e]).unwrap().translation.vector;
    assert!((below - above).norm() < 1e-12);
    // And at small angles the model agrees with the paper's forms where they are still accurate.
    let paper = paper_tip(2e-3, -3e-3);
    let tip = forward::base_from_tip(&robot, &[2e-3, -3e-3]).unwrap().translation.vector;
    assert!((tip - nalgebra::Vector3::from(paper)).norm() < 1e-9);
}

#[test]
fn cruciform_reduces_to_the_series_unit_when_unit_two_is_straight() {
    // With α3 = α4 = 0 the second unit is a straight 124 mm extension along the tip axis.
    let unit = series_unit();
    let robot = support::cruciform();
    for (a1, a2) in configurations().into_iter().step_by(37) {
        let unit_tip = forward::base_from_tip(&unit, &[a1, a2]).unwrap();
        let tip = forward::base_from_tip(&robot, &[a1, a2, 0.0, 0.0]).unwrap();
        let expected = unit_tip.translation.vector + unit_tip.rotation * nalgebra::Vector3::z() * 124.0;
        assert!((tip.translation.vector - expected).norm() < 1e-9);
    }
}
