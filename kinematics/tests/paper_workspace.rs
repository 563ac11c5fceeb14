//! The seed paper's section 3.3 figures, run through the workspace analysis.
//!
//! Each figure gets one test. The expected value is computed here by hand from the paper's own
//! equations (35), (36), (41), (42) and (43)-(45), written out verbatim with R = S/α, at the
//! angles where the reasoning in the comments puts the extreme; the analysis must match that to
//! 1e-9 mm. The printed figure is then compared: where it agrees to its printed precision the test
//! asserts so; where it does not, the test asserts the MODEL's value and says why the print
//! differs (see also `kinematics/PAPER_FIGURES.md`).
//!
//! After the figures: properties of the bounds and cable ranges against dense random samples and
//! a finite-difference check of the optimality conditions, for both robot files (the CSV/SVG
//! output is tested with the program, `src/commands/workspace/`).

use std::path::Path;

use kinematics::cable_map::cable_length;
use kinematics::forward::base_from_tip;
use kinematics::workspace::{
    cable_ranges, point_bounds, random_points, sample_points, tip_bounds, tool_bounds, BoundsOptions, WorkspaceBounds,
    WorkspaceError,
};
use kinematics::Robot;
use nalgebra::{Isometry3, Point3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

// The paper's section 3.3 parameters.
const S: f64 = 50.0;
const D1: f64 = 10.0;
const D2: f64 = 14.0;
const R1: f64 = 15.0;
const R2: f64 = 15.0;
const LIMIT_DEG: f64 = 85.0;

/// Model (analysis) against hand computation from the paper's equations.
const EXACT: f64 = 1e-9;
/// A printed figure agrees when it is the model value rounded to its two decimals.
const PRINTED: f64 = 0.005 + 1e-9;

fn limit() -> f64 {
    LIMIT_DEG.to_radians()
}

fn robot(file: &str) -> Robot {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/robots").join(file);
    kinematics::load_robot(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn series_unit() -> Robot {
    robot("series-unit.yaml")
}

fn cruciform() -> Robot {
    robot("cruciform.yaml")
}

fn cable<'a>(ranges: &'a [kinematics::workspace::CableRange], name: &str) -> &'a kinematics::workspace::CableRange {
    ranges.iter().find(|c| c.name == name).unwrap_or_else(|| panic!("no cable {name}"))
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

// The paper's equations, verbatim (R = S/α, so α ≠ 0; the α → 0 limits are written out by hand
// where a test needs them).

/// Eq. (35): l1 = 2 (R1 − r1) sin(α1/2) + d1, with R1 = S/α1.
fn eq35(a1: f64, r1: f64) -> f64 {
    2.0 * (S / a1 - r1) * (a1 / 2.0).sin() + D1
}

/// Eq. (36): l2 = 2 (R1 + r1) sin(α1/2) + d1.
fn eq36(a1: f64, r1: f64) -> f64 {
    2.0 * (S / a1 + r1) * (a1 / 2.0).sin() + D1
}

/// Eq. (34): the chord of section 1, l0 = 2 R1 sin(α1/2) (the part of eq. (41)/(42) from section 1).
fn eq34(a1: f64) -> f64 {
    2.0 * (S / a1) * (a1 / 2.0).sin()
}

/// Eq. (41): l3 = 2 R1 sin(α1/2) + 2 (R2 − r2) sin(α2/2) + d1 + d2, given l0 = eq. (34) or its
/// α1 → 0 limit S.
fn eq41(l0: f64, a2: f64, r2: f64) -> f64 {
    l0 + 2.0 * (S / a2 - r2) * (a2 / 2.0).sin() + D1 + D2
}

/// Eq. (42): l4 = 2 R1 sin(α1/2) + 2 (R2 + r2) sin(α2/2) + d1 + d2.
fn eq42(l0: f64, a2: f64, r2: f64) -> f64 {
    l0 + 2.0 * (S / a2 + r2) * (a2 / 2.0).sin() + D1 + D2
}

/// Eq. (43): x = (S/α1)(1 − cos α1) + d1 sin α1 + (S/α2) sin α1 sin α2 + d2 sin α1 cos α2.
fn eq43(a1: f64, a2: f64) -> f64 {
    (S / a1) * (1.0 - a1.cos()) + D1 * a1.sin() + (S / a2) * a1.sin() * a2.sin() + D2 * a1.sin() * a2.cos()
}

/// Eq. (44): y = (S/α2)(1 − cos α2) + d2 sin α2.
fn eq44(a2: f64) -> f64 {
    (S / a2) * (1.0 - a2.cos()) + D2 * a2.sin()
}

/// Eq. (45): z = (S/α1) sin α1 + d1 cos α1 + (S/α2) sin α2 cos α1 + d2 cos α1 cos α2.
fn eq45(a1: f64, a2: f64) -> f64 {
    (S / a1) * a1.sin() + D1 * a1.cos() + (S / a2) * a2.sin() * a1.cos() + D2 * a1.cos() * a2.cos()
}

/// Checks a monotonicity claim used in the reasoning below on a fine grid of (0, 85°], so that
/// a slip in the hand analysis fails here rather than hiding in a matching wrong number.
fn strictly_monotone_on_half_range(f: impl Fn(f64) -> f64, increasing: bool) -> bool {
    let n = 2000;
    (1..n).all(|k| {
        let a = limit() * k as f64 / n as f64;
        let b = limit() * (k + 1) as f64 / n as f64;
        (f(b) > f(a)) == increasing
    })
}

fn assert_angles(got: &[f64], want_deg: &[f64], what: &str) {
    assert_eq!(got.len(), want_deg.len(), "{what}");
    for (g, w) in got.iter().zip(want_deg) {
        assert!((g.to_degrees() - w).abs() < 1e-6, "{what}: angles {:?}°, expected {want_deg:?}°", deg(got));
    }
}

fn deg(a: &[f64]) -> Vec<f64> {
    a.iter().map(|a| a.to_degrees()).collect()
}

#[test]
fn figure_cable_l1_l2_range() {
    let lim = limit();
    // Reasoning. Eq. (35) is l1(α) = S·sin(α/2)/(α/2) − 2 r1 sin(α/2) + d1: the first term is even
    // and falls with |α| (chord shorter than arc), the second is odd and falls with α, and its
    // slope r1 cos(α/2) ≥ 15 cos 42.5° = 11.1 mm/rad outweighs the first term's at most
    // S·|sinc'(α/2)|/2 ≤ 5.9 mm/rad: l1 falls strictly over [−85°, 85°] (checked below). So
    // l1 is shortest at α1 = +85° and longest at α1 = −85°. Eq. (36) is eq. (35) at −α1, so l2
    // has the same range with the ends swapped.
    assert!(strictly_monotone_on_half_range(|a| eq35(a, R1), false));
    assert!(strictly_monotone_on_half_range(|a| eq35(-a, R1), true));
    let l_min = eq35(lim, R1);
    let l_max = eq35(-lim, R1);
    assert!(close(eq36(-lim, R1), l_min, 1e-12) && close(eq36(lim, R1), l_max, 1e-12));

    let ranges = cable_ranges(&series_unit());
    let (l1, l2) = (cable(&ranges, "l1"), cable(&ranges, "l2"));
    for (c, range) in [(l1, [l_min, l_max]), (l2, [l_min, l_max])] {
        assert!(
            close(c.range[0], range[0], EXACT) && close(c.range[1], range[1], EXACT),
            "{}: analysis {:?}, eqs. (35)/(36) {range:?}",
            c.name,
            c.range
        );
    }
    assert_angles(&l1.argmin, &[85.0, 0.0], "l1 shortest");
    assert_angles(&l1.argmax, &[-85.0, 0.0], "l1 longest");
    assert_angles(&l2.argmin, &[-85.0, 0.0], "l2 shortest");
    assert_angles(&l2.argmax, &[85.0, 0.0], "l2 longest");

    // The print says 35.61-75.47 mm. DISAGREES: eqs. (35)/(36) at ±85° with r1 = 15 mm give
    // 35.27-75.81 mm. The print's midpoint (55.54) is the model's: the sum l1 + l2 = 2 S sinc(α/2)
    // + 2 d1 does not involve r1. Its width l2 − l1 = 4 r1 sin(α/2) is 39.86 mm instead of 40.54:
    // the printed pair is reproduced exactly by r1 = 14.75 mm (perhaps the cable's centre line,
    // 0.25 mm inside a 15 mm hole circle; the paper does not say). The model keeps r1 = 15 mm.
    let printed = [35.61, 75.47];
    assert!(close(l1.range[0], 35.27, PRINTED) && close(l1.range[1], 75.81, PRINTED), "model l1 {:?}", l1.range);
    assert!(
        (l1.range[0] - printed[0]).abs() > 0.3 && (l1.range[1] - printed[1]).abs() > 0.3,
        "the printed l1/l2 range {printed:?} is not eqs. (35)/(36) at ±85° with r = 15 mm ({:?}); the model \
         value is asserted",
        l1.range
    );
    assert!(close(eq35(lim, 14.75), printed[0], PRINTED) && close(eq35(-lim, 14.75), printed[1], PRINTED));
    assert!(close(0.5 * (l1.range[0] + l1.range[1]), 0.5 * (printed[0] + printed[1]), 0.01));
}

#[test]
fn figure_cable_l3_l4_range() {
    let lim = limit();
    // Reasoning. Eq. (41) separates: l3 = l0(α1) + [2 (R2 − r2) sin(α2/2)] + d1 + d2, with the
    // section-1 chord l0(α1) = 2 R1 sin(α1/2) = S sinc(α1/2) (eq. 34) and a section-2 term that is
    // eq. (35)'s chord term in α2. l0 is even and falls with |α1| from S at α1 = 0 (the α → 0
    // limit of 2 (S/α) sin(α/2)) to S sinc(42.5°) at ±85°. The section-2 term falls strictly with
    // α2 (as l1 does with α1). So l3 is shortest at (±85°, +85°) and longest at (0, −85°); l4
    // (eq. 42) is l3 with α2 → −α2.
    assert!(strictly_monotone_on_half_range(eq34, false));
    let l0_bent = eq34(lim);
    let l0_straight = S;
    let l_min = eq41(l0_bent, lim, R2);
    let l_max = eq41(l0_straight, -lim, R2);
    assert!(close(eq42(l0_bent, -lim, R2), l_min, 1e-12) && close(eq42(l0_straight, lim, R2), l_max, 1e-12));

    let ranges = cable_ranges(&series_unit());
    let (l3, l4) = (cable(&ranges, "l3"), cable(&ranges, "l4"));
    for c in [l3, l4] {
        assert!(
            close(c.range[0], l_min, EXACT) && close(c.range[1], l_max, EXACT),
            "{}: analysis {:?}, eqs. (41)/(42) [{l_min}, {l_max}]",
            c.name,
            c.range
        );
    }
    // Section 1 is at ±85° for the shortest cable (either sign: l0 is even) and straight for the
    // longest.
    assert!(close(l3.argmin[0].abs(), lim, 1e-12) && close(l3.argmin[1], lim, 1e-12), "{:?}", deg(&l3.argmin));
    assert!(l3.argmax[0].abs() < 1e-9 && close(l3.argmax[1], -lim, 1e-12), "{:?}", deg(&l3.argmax));
    assert!(close(l4.argmin[0].abs(), lim, 1e-12) && close(l4.argmin[1], -lim, 1e-12), "{:?}", deg(&l4.argmin));
    assert!(l4.argmax[0].abs() < 1e-9 && close(l4.argmax[1], lim, 1e-12), "{:?}", deg(&l4.argmax));

    // The print says 95.15-135.01 mm. DISAGREES at both ends: the model gives 94.81-139.81 mm.
    // The printed pair is exactly the printed l1/l2 range plus l0(85°) + d2 = 45.54 + 14 mm, i.e.
    // section 1 held at full bend for BOTH ends, with the same narrower width (r = 14.75 mm) as
    // the l1/l2 print. The longest l3 is with section 1 straight, whose chord is then the full
    // S = 50 mm, 4.46 mm longer than at 85°: that end is 4.8 mm beyond the print.
    let printed = [95.15, 135.01];
    assert!(close(l3.range[0], 94.81, PRINTED) && close(l3.range[1], 139.81, PRINTED), "model l3 {:?}", l3.range);
    assert!(
        (l3.range[0] - printed[0]).abs() > 0.3 && (l3.range[1] - printed[1]).abs() > 4.0,
        "the printed l3/l4 range {printed:?} holds section 1 at 85° and uses r = 14.75 mm; the model's exact \
         range over the box is {:?}",
        l3.range
    );
    assert!(close(eq41(l0_bent, lim, 14.75), printed[0], PRINTED));
    assert!(close(eq41(l0_bent, -lim, 14.75), printed[1], PRINTED));
    // With r = 15 mm and section 1 at 85°, the longest would be 135.35, still not the print.
    assert!(close(eq41(l0_bent, -lim, R2), 135.35, PRINTED));
}

#[test]
fn figure_tip_x_range() {
    let lim = limit();
    // Reasoning. Eq. (43) is x = a(α1) + sin α1 · w(α2), with a(α1) = (S/α1)(1 − cos α1) + d1 sin α1
    // (odd in α1) and w(α2) = (S/α2) sin α2 + d2 cos α2 > 0, section 2's reach along its base axis:
    // even, and falling with |α2| from its α2 → 0 limit S + d2 (checked below). For α1 ≥ 0 the
    // largest x therefore has α2 = 0, and x(α1, 0) = a(α1) + (S + d2) sin α1 rises with α1, so the
    // largest x is at (85°, 0). x is odd in α1: the smallest is its negative, at (−85°, 0).
    let w = |a2: f64| (S / a2) * a2.sin() + D2 * a2.cos();
    assert!(strictly_monotone_on_half_range(w, false) && w(lim) > 0.0);
    let x_along_alpha2_zero = |a1: f64| (S / a1) * (1.0 - a1.cos()) + D1 * a1.sin() + (S + D2) * a1.sin();
    assert!(strictly_monotone_on_half_range(x_along_alpha2_zero, true));
    let x_max = x_along_alpha2_zero(lim);
    // The same from eq. (43) itself, approaching α2 = 0.
    assert!(close(eq43(lim, 1e-7), x_max, 1e-9));

    let b = tip_bounds(&series_unit());
    assert!(close(b.x[1], x_max, EXACT) && close(b.x[0], -x_max, EXACT), "x {:?}, eq. (43) ±{x_max}", b.x);
    assert_angles(&b.argmax[0], &[85.0, 0.0], "x max");
    assert_angles(&b.argmin[0], &[-85.0, 0.0], "x min");
    assert!(b.kkt_residual < 1e-9, "KKT residual {}", b.kkt_residual);

    // The print says ±104.48 mm: AGREES (model 104.4844).
    assert!(close(b.x[1], 104.48, PRINTED) && close(b.x[0], -104.48, PRINTED), "x {:?}", b.x);
}

#[test]
fn figure_tip_y_range() {
    let lim = limit();
    // Reasoning. Eq. (44), y = (S/α2)(1 − cos α2) + d2 sin α2, does not involve α1 (section 1
    // bends about y), is odd in α2 and rises with it (checked below): y is largest at α2 = +85°
    // and smallest at α2 = −85°, for any α1.
    assert!(strictly_monotone_on_half_range(eq44, true));
    let y_max = eq44(lim);

    let b = tip_bounds(&series_unit());
    assert!(close(b.y[1], y_max, EXACT) && close(b.y[0], -y_max, EXACT), "y {:?}, eq. (44) ±{y_max}", b.y);
    assert!(close(b.argmax[1][1], lim, 1e-12) && close(b.argmin[1][1], -lim, 1e-12));
    for a in [&b.argmin[1], &b.argmax[1]] {
        assert!(a[0].abs() <= lim, "α1 is free for the y extremes but must stay within its limit");
    }

    // The print says ±44.71 mm: AGREES (model 44.7127).
    assert!(close(b.y[1], 44.71, PRINTED) && close(b.y[0], -44.71, PRINTED), "y {:?}", b.y);
}

#[test]
fn figure_tip_z_range() {
    let lim = limit();
    // Reasoning, largest z. Eq. (45) is z = (S/α1) sin α1 + d1 cos α1 + cos α1 · w(α2) with w as in
    // the x test (0 < w ≤ S + d2). On the box cos α1 > 0, and each term is at most its value at
    // α = 0 (sin α/α ≤ 1, cos ≤ 1, w ≤ S + d2): z ≤ 2S + d1 + d2 (eq. 13), reached at (0, 0).
    let z_max = 2.0 * S + D1 + D2;
    // Reasoning, smallest z. As cos α1 > 0, z is smallest where w is, at α2 = ±85°:
    // w_min = (S/α) sin α + d2 cos α at 85°. Then z(α1) = (S/α1) sin α1 + (d1 + w_min) cos α1 is even
    // and falls with |α1| (checked below): z is smallest with BOTH sections at full bend.
    let w_min = (S / lim) * lim.sin() + D2 * lim.cos();
    let z_of_alpha1 = |a1: f64| (S / a1) * a1.sin() + (D1 + w_min) * a1.cos();
    assert!(strictly_monotone_on_half_range(z_of_alpha1, false));
    let z_min = eq45(lim, lim);
    assert!(close(z_of_alpha1(lim), z_min, 1e-12));
    assert!(close(eq45(1e-7, 1e-7), z_max, 1e-9));

    let b = tip_bounds(&series_unit());
    assert!(close(b.z[1], z_max, EXACT) && close(b.z[0], z_min, EXACT), "z {:?}, eq. (45) [{z_min}, {z_max}]", b.z);
    assert_angles(&b.argmax[2], &[0.0, 0.0], "z max");
    assert!(b.argmin[2].iter().all(|a| close(a.abs(), lim, 1e-12)), "z min at {:?}°", deg(&b.argmin[2]));

    // The print says 40.03-124 mm. The top AGREES (124, the straight unit). The bottom DISAGREES:
    // the model's lowest tip is 37.48 mm, with both sections at ±85°. The printed 40.03 is the
    // lowest tip with section 2 straight, z(±85°, 0) = (S/α1) sin α1 + (d1 + S + d2) cos α1 =
    // 40.0247 mm (which rounds to 40.02, so the print is also 0.005 mm high; a sampled surface that
    // stops just short of 85° would give that). Bending section 2 as well shortens its reach
    // along section 1's end axis (tilted 85° from vertical) from S + d2 = 64 mm to w_min = 34.8 mm,
    // and z loses cos 85° of the difference: 2.55 mm lower.
    assert!(close(b.z[1], 124.0, PRINTED), "z max {}", b.z[1]);
    let printed_min = 40.03;
    let z_alpha2_straight = (S / lim) * lim.sin() + (D1 + S + D2) * lim.cos();
    assert!(close(z_alpha2_straight, printed_min, 0.01), "z(85°, 0) = {z_alpha2_straight}");
    assert!(close(b.z[0], 37.48, PRINTED), "model z min {}", b.z[0]);
    assert!(
        printed_min - b.z[0] > 2.5,
        "the printed z minimum {printed_min} is z(±85°, 0) = {z_alpha2_straight:.4}; with both sections at full \
         bend the tip reaches {:.4} mm, the model value asserted",
        b.z[0]
    );
}

/// Random angles uniform over the box of limits, from a fixed seed.
fn random_angles(robot: &Robot, count: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..count).map(|_| robot.sections().iter().map(|s| rng.random_range(-s.limit..=s.limit)).collect()).collect()
}

/// Every sample inside the bounds; the closest sample to each face within `approach` of it; the
/// reported angles within limits and reproducing each bound exactly through forward kinematics.
fn check_bounds_against_samples(
    robot: &Robot,
    tip_from_point: &Isometry3<f64>,
    bounds: &WorkspaceBounds,
    approach: f64,
) {
    let at =
        |a: &[f64]| -> Point3<f64> { (base_from_tip(robot, a).unwrap() * tip_from_point).translation.vector.into() };
    let mut gaps = [[f64::INFINITY; 2]; 3];
    for angles in random_angles(robot, 200_000, 0x00c0_ffee) {
        let p = at(&angles);
        assert!(bounds.contains(&p, 1e-9), "{}: sample {p} at {:?}° is outside {bounds:?}", robot.name, deg(&angles));
        for k in 0..3 {
            let [lo, hi] = bounds.axis(k);
            gaps[k] = [gaps[k][0].min(p[k] - lo), gaps[k][1].min(hi - p[k])];
        }
    }
    for k in 0..3 {
        for side in 0..2 {
            assert!(
                gaps[k][side] < approach,
                "{}: no sample within {approach} mm of face {k}/{side}: {gaps:?}",
                robot.name
            );
        }
        let [lo, hi] = bounds.axis(k);
        robot.check_angles(&bounds.argmin[k]).unwrap_or_else(|e| panic!("{e}"));
        robot.check_angles(&bounds.argmax[k]).unwrap_or_else(|e| panic!("{e}"));
        assert!(close(at(&bounds.argmin[k])[k], lo, 1e-12) && close(at(&bounds.argmax[k])[k], hi, 1e-12));
    }
}

/// The first-order conditions at every reported extreme, checked by central differences of the
/// forward kinematics (independent of the analysis' Jacobian): an angle inside its limits has a
/// zero partial derivative; one at a limit has the sign that pushes outward.
fn check_kkt_by_differences(robot: &Robot, tip_from_point: &Isometry3<f64>, bounds: &WorkspaceBounds) {
    let h = 1e-6;
    for k in 0..3 {
        for (angles, sign) in [(&bounds.argmin[k], 1.0), (&bounds.argmax[k], -1.0)] {
            // Minimising sign · p[k].
            for (i, s) in robot.sections().iter().enumerate() {
                let f = |a: f64| {
                    let mut v = angles.clone();
                    v[i] = a;
                    sign * (base_from_tip(robot, &v).unwrap() * tip_from_point).translation.vector[k]
                };
                let a = angles[i];
                let g = (f(a + h) - f(a - h)) / (2.0 * h);
                let what =
                    format!("{}: coordinate {k}, sign {sign}, angle {i}: ∂ = {g:e} at {:?}°", robot.name, deg(angles));
                if a <= -s.limit {
                    assert!(g > -1e-6, "{what}: at the lower limit the derivative must be ≥ 0");
                } else if a >= s.limit {
                    assert!(g < 1e-6, "{what}: at the upper limit the derivative must be ≤ 0");
                } else {
                    assert!(g.abs() < 1e-6, "{what}: inside the limits the derivative must vanish");
                }
            }
        }
    }
}

#[test]
fn series_unit_bounds_contain_samples_and_are_attained() {
    let robot = series_unit();
    let b = tip_bounds(&robot);
    check_bounds_against_samples(&robot, &Isometry3::identity(), &b, 0.1);
    check_kkt_by_differences(&robot, &Isometry3::identity(), &b);
}

#[test]
fn cruciform_tip_and_tool_bounds_contain_samples_and_are_attained() {
    let robot = cruciform();
    let b = tip_bounds(&robot);
    assert!(b.kkt_residual < 1e-9, "tip KKT residual {}", b.kkt_residual);
    check_bounds_against_samples(&robot, &Isometry3::identity(), &b, 2.0);
    check_kkt_by_differences(&robot, &Isometry3::identity(), &b);
    // The straight robot is the highest tip: 4 × 50 + 2 × (10 + 14) mm.
    assert!(close(b.z[1], 248.0, 1e-12));

    let tool = tool_bounds(&robot).unwrap_or_else(|e| panic!("{e}"));
    let tip_from_tool = *robot.tip_from_tool().expect("the cruciform file defines a tool");
    assert!(tool.kkt_residual < 1e-9, "tool KKT residual {}", tool.kkt_residual);
    check_bounds_against_samples(&robot, &tip_from_tool, &tool, 2.0);
    check_kkt_by_differences(&robot, &tip_from_tool, &tool);
    assert!(close(tool.z[1], 248.0 + 15.0, 1e-12));
    // The series unit has no tool.
    assert!(matches!(tool_bounds(&series_unit()), Err(WorkspaceError::Kinematics(_))));
}

#[test]
fn a_much_harder_search_finds_nothing_beyond_the_default_bounds() {
    // Many more candidates and starts: the default search must already have found the global
    // extremes (to 1e-9 mm), or this would report a wider box.
    let heavy = BoundsOptions { grid_levels: 15, max_candidates: 60_000, starts: 32 };
    for robot in [series_unit(), cruciform()] {
        let tip_from_tool = robot.tip_from_tool().copied().unwrap_or_else(Isometry3::identity);
        for point in [Isometry3::identity(), tip_from_tool] {
            let default = point_bounds(&robot, &point, &BoundsOptions::default());
            let thorough = point_bounds(&robot, &point, &heavy);
            for k in 0..3 {
                let (d, t) = (default.axis(k), thorough.axis(k));
                assert!(t[0] >= d[0] - EXACT && t[1] <= d[1] + EXACT, "{}: axis {k}: {d:?} vs {t:?}", robot.name);
            }
        }
    }
}

/// The largest of `f` over the box of `robot`'s limits by a method independent of the analysis
/// (no Jacobian, no Newton step): every node of a grid of `levels` per angle (which holds −limit,
/// 0 and +limit), then a compass search from the best node: try ±step along each angle (clamped
/// to the box), keep any gain, halve the step when none, down to 1e-10 rad. Returns the grid's
/// best value and the search's.
fn grid_then_compass(robot: &Robot, levels: usize, f: &dyn Fn(&[f64]) -> f64) -> (f64, f64) {
    let limits: Vec<f64> = robot.sections().iter().map(|s| s.limit).collect();
    let n = limits.len();
    let mut best = (f64::NEG_INFINITY, vec![0.0; n]);
    let mut node = vec![0usize; n];
    loop {
        let a: Vec<f64> =
            node.iter().zip(&limits).map(|(&k, &l)| -l + 2.0 * l * k as f64 / (levels - 1) as f64).collect();
        let v = f(&a);
        if v > best.0 {
            best = (v, a);
        }
        // The next node, the first angle counting fastest.
        let Some(j) = node.iter().position(|&k| k + 1 < levels) else { break };
        node[j] += 1;
        node[..j].iter_mut().for_each(|k| *k = 0);
    }
    let grid = best.0;
    let (mut value, mut a) = best;
    let mut step = 2.0 * limits[0] / (levels - 1) as f64;
    while step > 1e-10 {
        let mut gained = false;
        for j in 0..n {
            for sign in [1.0, -1.0] {
                let mut t = a.clone();
                t[j] = (t[j] + sign * step).clamp(-limits[j], limits[j]);
                let v = f(&t);
                if v > value {
                    (value, a, gained) = (v, t, true);
                }
            }
        }
        if !gained {
            step *= 0.5;
        }
    }
    (grid, value)
}

#[test]
fn cruciform_tip_bounds_agree_with_a_grid_and_compass_search() {
    // An independent expected side for the 4-section robot, which has no closed forms: no
    // configuration can be beyond an exact bound, so the grid and the search stay inside each
    // face (1e-9 mm); the search, from the grid's best node, reaches the face to 1e-6 mm.
    // The grid alone comes within a second-order estimate of each face: it holds the limits,
    // so an extreme's angles at a limit are on it and the others are within h/2 of a node,
    // where the first derivatives vanish; the tip's second derivatives along the angles are
    // at most of the order of the robot's length L, so the gap is about ½ L (N h/2)².
    let robot = cruciform();
    let b = tip_bounds(&robot);
    let levels = 17;
    let h = 2.0 * limit() / (levels - 1) as f64;
    let grid_tolerance = 0.5 * robot.straight_length() * (robot.dof() as f64 * h / 2.0).powi(2);
    for k in 0..3 {
        for (side, sign) in [(0, -1.0), (1, 1.0)] {
            let f = |a: &[f64]| sign * base_from_tip(&robot, a).unwrap().translation.vector[k];
            let (grid, search) = grid_then_compass(&robot, levels, &f);
            let face = sign * b.axis(k)[side];
            let what = format!("axis {k}, side {side}: bound {face}, grid {grid}, search {search}");
            assert!(grid <= face + 1e-9 && search <= face + 1e-9, "{what}: beyond the bound");
            assert!(face - grid < grid_tolerance, "{what}: the grid is not within {grid_tolerance} mm");
            assert!(face - search < 1e-6, "{what}: the search does not reach the bound");
        }
    }
}

#[test]
fn cable_ranges_contain_samples_and_are_attained() {
    for robot in [series_unit(), cruciform()] {
        let ranges = cable_ranges(&robot);
        assert_eq!(ranges.len(), robot.cables().len());
        let mut gaps = vec![[f64::INFINITY; 2]; ranges.len()];
        for angles in random_angles(&robot, 100_000, 7) {
            for (c, r) in ranges.iter().enumerate() {
                let l = cable_length(&robot, &angles, c).unwrap();
                assert!(
                    l >= r.range[0] - 1e-9 && l <= r.range[1] + 1e-9,
                    "{}: {} = {l} outside {:?}",
                    robot.name,
                    r.name,
                    r.range
                );
                gaps[c] = [gaps[c][0].min(l - r.range[0]), gaps[c][1].min(r.range[1] - l)];
            }
        }
        for (c, r) in ranges.iter().enumerate() {
            // Samples come close to both ends (within 5 % of the range: a cable that passes four
            // sections is extreme at a corner of the 4-D box, which uniform samples rarely near);
            // the ends are reached exactly at the reported angles.
            let approach = 0.05 * (r.range[1] - r.range[0]);
            assert!(gaps[c][0] < approach && gaps[c][1] < approach, "{}: {}: {:?}", robot.name, r.name, gaps[c]);
            robot.check_angles(&r.argmin).unwrap_or_else(|e| panic!("{e}"));
            robot.check_angles(&r.argmax).unwrap_or_else(|e| panic!("{e}"));
            assert!(close(cable_length(&robot, &r.argmin, c).unwrap(), r.range[0], 1e-12), "{}", r.name);
            assert!(close(cable_length(&robot, &r.argmax, c).unwrap(), r.range[1], 1e-12), "{}", r.name);
        }
        // The bounds carry the same ranges.
        assert_eq!(tip_bounds(&robot).cables, ranges);
    }
}

#[test]
fn point_clouds_too_large_are_refused_and_random_clouds_are_reproducible() {
    assert!(matches!(sample_points(&cruciform(), 100), Err(WorkspaceError::TooManyPoints { .. })));
    let ok = random_points(&cruciform(), &Isometry3::identity(), 10, 1).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(ok.len(), 10);
    assert_eq!(ok, random_points(&cruciform(), &Isometry3::identity(), 10, 1).unwrap_or_default());
}
