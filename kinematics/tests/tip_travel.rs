//! The travel of the tip along a configuration path against the paper's closed form: bending
//! section 1 of the straight series unit from 0 to α moves the tip along the curve of eqs.
//! (43)-(45) with α2 = 0, x = (S/α)(1 − cos α) + L sin α, z = (S/α) sin α + L cos α with
//! L = d1 + S + d2 (the rest of the robot, straight), whose length is integrated here by
//! Simpson's rule on the analytic speed |dp/dα|.

mod support;

use kinematics::forward::base_from_tip;
use kinematics::travel::point_travel;
use nalgebra::Point3;
use support::series_unit;

const S: f64 = 50.0;
const L: f64 = 10.0 + 50.0 + 14.0;

/// |d(x, z)/dα| of the closed form; at α = 0 its limit S/2 + L.
fn speed(a: f64) -> f64 {
    if a.abs() < 1e-6 {
        return S / 2.0 + L;
    }
    let dx = S * (a * a.sin() - (1.0 - a.cos())) / (a * a) + L * a.cos();
    let dz = S * (a * a.cos() - a.sin()) / (a * a) - L * a.sin();
    dx.hypot(dz)
}

fn simpson(a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let inner: f64 = (1..n).map(|k| speed(a + k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 }).sum();
    h / 3.0 * (speed(a) + inner + speed(b))
}

fn tip(q: &[f64]) -> Point3<f64> {
    static ROBOT: std::sync::OnceLock<kinematics::Robot> = std::sync::OnceLock::new();
    base_from_tip(ROBOT.get_or_init(series_unit), q).unwrap() * Point3::origin()
}

#[test]
fn bending_section_one_moves_the_tip_along_the_closed_form_curve() {
    for deg in [10.0_f64, 45.0, 85.0, -60.0] {
        let a = deg.to_radians();
        let expected = simpson(0.0, a.abs(), 20_000);
        let got = point_travel(&[vec![0.0, 0.0], vec![a, 0.0]], 1e-6, tip);
        assert!(((got - expected) / expected).abs() < 1e-6, "α = {deg}°: travel {got} mm, closed form {expected} mm");
        // Far from the chord: the curve is measured, not the straight distance between its ends.
        let chord = (tip(&[a, 0.0]) - tip(&[0.0, 0.0])).norm();
        assert!(got > chord * 1.0001 || deg.abs() < 20.0, "{got} vs chord {chord}");
    }
}

#[test]
fn splitting_a_segment_does_not_change_the_travel() {
    let a = 70f64.to_radians();
    let whole = point_travel(&[vec![0.0, 0.0], vec![a, 0.0]], 1e-9, tip);
    let parts = point_travel(&[vec![0.0, 0.0], vec![0.3 * a, 0.0], vec![a, 0.0]], 1e-9, tip);
    assert!((whole - parts).abs() < 1e-6 * whole, "{whole} vs {parts}");
}

#[test]
fn a_straight_robot_that_does_not_move_travels_nothing() {
    assert_eq!(point_travel(&[vec![0.0, 0.0], vec![0.0, 0.0]], 1e-6, tip), 0.0);
    assert_eq!(point_travel::<Vec<f64>, _>(&[], 1e-6, tip), 0.0);
}
