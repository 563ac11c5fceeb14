//! Inverse kinematics against independently computed expectations: targets come from forward
//! kinematics of seeded random angles within the limits, solutions are checked with the public
//! forward kinematics, and unreachable distances against geometric bounds.

use std::path::Path;

use kinematics::forward;
use kinematics::inverse::{solve, solve_all, solve_from, IkFrame, IkOptions, IkSolution, IkTarget, DISTINCT_ANGLES};
use kinematics::{KinematicsError, Robot};
use nalgebra::{Isometry3, Rotation3, Unit, Vector3};
use proptest::prelude::*;

fn load(name: &str) -> Robot {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/robots").join(name);
    kinematics::load_robot(&file).expect("robot file")
}

fn cruciform() -> Robot {
    load("cruciform.yaml")
}

fn series_unit() -> Robot {
    load("series-unit.yaml")
}

/// SplitMix64: a fixed stream of uniform numbers in [0, 1).
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }

    fn angles(&mut self, robot: &Robot) -> Vec<f64> {
        robot.sections().iter().map(|s| (2.0 * self.next() - 1.0) * s.limit).collect()
    }
}

/// The frame a target refers to, by the public forward kinematics.
fn frame(robot: &Robot, angles: &[f64], which: IkFrame) -> Isometry3<f64> {
    match which {
        IkFrame::Tip => forward::base_from_tip(robot, angles).unwrap(),
        IkFrame::Tool => forward::base_from_tool(robot, angles).expect("robot has a tool"),
    }
}

/// Angle between two directions, by the cosine (a different formula from the solver's).
fn angle_between(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    (a.dot(b) / (a.norm() * b.norm())).clamp(-1.0, 1.0).acos()
}

/// Checks a solution against the target with the public FK; returns its position error.
fn check_solution(robot: &Robot, target: &IkTarget, s: &IkSolution) -> f64 {
    robot.check_angles(&s.angles).expect("angles within limits");
    let f = frame(robot, &s.angles, target.frame);
    let err = (f.translation.vector - target.position).norm();
    assert!(err <= 1e-6, "position error {err} mm");
    assert!((err - s.position_error).abs() < 1e-9, "reported {} vs {err}", s.position_error);
    if let Some((axis, cone)) = target.axis {
        let theta = angle_between(&forward::z_axis(&f), &axis);
        // acos loses precision near 0; 1e-7 rad covers it and is far below any cone in use.
        assert!(theta <= cone + 1e-7, "axis {}° outside the {}° cone", theta.to_degrees(), cone.to_degrees());
        let reported = s.axis_error.expect("axis error reported");
        assert!((reported - theta).abs() < 1e-7);
    } else {
        assert!(s.axis_error.is_none());
    }
    err
}

fn round_trip(robot: &Robot, which: IkFrame, cone_deg: Option<f64>, count: usize, seed: u64) {
    let mut rng = SplitMix(seed);
    let options = IkOptions::default();
    for i in 0..count {
        let q = rng.angles(robot);
        let f = frame(robot, &q, which);
        let mut target = IkTarget::position(f.translation.vector, which);
        if let Some(c) = cone_deg {
            target = target.with_axis(forward::z_axis(&f), c.to_radians());
        }
        match solve(robot, &target, &options) {
            Ok(s) => {
                check_solution(robot, &target, &s);
            }
            Err(e) => panic!("target {i} from angles {q:?}: {e}"),
        }
    }
}

#[test]
fn cruciform_tool_position_round_trip() {
    round_trip(&cruciform(), IkFrame::Tool, None, 1000, 1);
}

#[test]
fn cruciform_tip_position_round_trip() {
    round_trip(&cruciform(), IkFrame::Tip, None, 300, 2);
}

#[test]
fn series_unit_tip_position_round_trip() {
    // 2 DOF for 3 coordinates: FK targets are reachable exactly, so the error must still vanish.
    round_trip(&series_unit(), IkFrame::Tip, None, 1000, 3);
}

#[test]
fn cruciform_tool_position_and_axis_cone_round_trip() {
    round_trip(&cruciform(), IkFrame::Tool, Some(5.0), 1000, 4);
}

#[test]
fn series_unit_position_and_axis_cone_round_trip() {
    round_trip(&series_unit(), IkFrame::Tip, Some(5.0), 300, 5);
}

#[test]
fn exact_axis_with_a_zero_cone() {
    let robot = cruciform();
    let mut rng = SplitMix(6);
    for _ in 0..200 {
        let q = rng.angles(&robot);
        let f = frame(&robot, &q, IkFrame::Tool);
        let target = IkTarget::position(f.translation.vector, IkFrame::Tool).with_axis(forward::z_axis(&f), 0.0);
        let s = solve(&robot, &target, &IkOptions::default()).unwrap();
        check_solution(&robot, &target, &s);
        assert!(s.axis_error.unwrap() <= IkOptions::default().axis_tolerance);
    }
}

#[test]
fn binding_cone_is_respected() {
    // The target axis is the FK axis tilted by 4°, the cone 5°: the generating angles meet it,
    // but a solution at the cone's edge must not spill over it.
    let robot = cruciform();
    let mut rng = SplitMix(7);
    for _ in 0..300 {
        let q = rng.angles(&robot);
        let f = frame(&robot, &q, IkFrame::Tool);
        let z = forward::z_axis(&f);
        let side = Unit::new_normalize(z.cross(&Vector3::new(rng.next() - 0.5, rng.next() - 0.5, 1.0)));
        let tilted = Rotation3::from_axis_angle(&side, 4f64.to_radians()) * z;
        assert!((angle_between(&tilted, &z) - 4f64.to_radians()).abs() < 1e-9);
        let target = IkTarget::position(f.translation.vector, IkFrame::Tool).with_axis(tilted, 5f64.to_radians());
        let s = solve(&robot, &target, &IkOptions::default()).unwrap();
        check_solution(&robot, &target, &s);
    }
}

#[test]
fn targets_at_the_limits_are_solved_within_them() {
    let robot = cruciform();
    let lim: Vec<f64> = robot.sections().iter().map(|s| s.limit).collect();
    for signs in [[1.0, 1.0, 1.0, 1.0], [-1.0, 1.0, -1.0, 1.0], [1.0, -1.0, -1.0, -1.0], [1.0, 0.0, -1.0, 0.5]] {
        let q: Vec<f64> = signs.iter().zip(&lim).map(|(s, l)| s * l).collect();
        let f = frame(&robot, &q, IkFrame::Tool);
        for target in [
            IkTarget::position(f.translation.vector, IkFrame::Tool),
            IkTarget::position(f.translation.vector, IkFrame::Tool).with_axis(forward::z_axis(&f), 0.05),
        ] {
            let s = solve(&robot, &target, &IkOptions::default()).unwrap_or_else(|e| panic!("{q:?}: {e}"));
            check_solution(&robot, &target, &s);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, ..ProptestConfig::default() })]

    #[test]
    fn fk_of_any_angles_within_limits_is_solved(
        u in proptest::array::uniform4(-1.0f64..=1.0),
        with_axis in any::<bool>(),
    ) {
        let robot = cruciform();
        let q: Vec<f64> = u.iter().zip(robot.sections()).map(|(u, s)| u * s.limit).collect();
        let f = frame(&robot, &q, IkFrame::Tool);
        let mut target = IkTarget::position(f.translation.vector, IkFrame::Tool);
        if with_axis {
            target = target.with_axis(forward::z_axis(&f), 3f64.to_radians());
        }
        let s = solve(&robot, &target, &IkOptions::default());
        prop_assert!(s.is_ok(), "{:?}", s);
        check_solution(&robot, &target, &s.unwrap());
    }
}

/// The farthest any tool point can be from the base: the straight length plus the tool offset.
fn max_reach(robot: &Robot) -> f64 {
    robot.straight_length() + robot.tip_from_tool().map_or(0.0, |t| t.translation.vector.norm())
}

fn expect_unreachable(robot: &Robot, target: &IkTarget) -> (f64, Vec<f64>) {
    match solve(robot, target, &IkOptions::default()) {
        Err(KinematicsError::Unreachable { distance, best_angles, .. }) => {
            robot.check_angles(&best_angles).expect("best angles within limits");
            // The reported distance is that of the reported configuration.
            let f = frame(robot, &best_angles, target.frame);
            assert!(((f.translation.vector - target.position).norm() - distance).abs() < 1e-9);
            (distance, best_angles)
        }
        other => panic!("expected Unreachable, got {other:?}"),
    }
}

#[test]
fn far_targets_are_unreachable_with_a_plausible_distance() {
    let robot = cruciform();
    let reach = max_reach(&robot);
    assert!((reach - 263.0).abs() < 1e-12); // 4 × 50 + 2 × (10 + 14) + 15 mm, by hand
    let straight_tool = Vector3::new(0.0, 0.0, reach);
    for p in [Vector3::new(600.0, 600.0, 500.0), Vector3::new(0.0, 0.0, -400.0), Vector3::new(-300.0, 50.0, 40.0)] {
        let target = IkTarget::position(p, IkFrame::Tool);
        let (distance, _) = expect_unreachable(&robot, &target);
        let lower = p.norm() - reach;
        // No point of the workspace is closer than the reach sphere allows; the straight robot
        // (the first start) is a point of it, so the best found cannot be worse.
        assert!(distance >= lower - 1e-9, "{p:?}: {distance} < {lower}");
        assert!(distance <= (p - straight_tool).norm() + 1e-9, "{p:?}: {distance}");
    }
}

#[test]
fn far_target_on_the_axis_is_at_exactly_the_reach_gap() {
    // Along +z the straight robot is the closest configuration: the distance is |t| − reach.
    let robot = cruciform();
    let target = IkTarget::position(Vector3::new(0.0, 0.0, 1000.0), IkFrame::Tool);
    let (distance, angles) = expect_unreachable(&robot, &target);
    assert!((distance - (1000.0 - max_reach(&robot))).abs() < 1e-6, "{distance}");
    assert!(angles.iter().all(|a| a.abs() < 1e-3), "{angles:?}");
}

#[test]
fn series_unit_point_off_its_surface_is_unreachable_but_close() {
    // The 2-DOF tip sweeps a surface; 1 mm along its normal from an FK point is off it, and no
    // farther than 1 mm from it.
    let robot = series_unit();
    let mut rng = SplitMix(8);
    for _ in 0..20 {
        let q: Vec<f64> = rng.angles(&robot).iter().map(|a| 0.8 * a).collect();
        let j = forward::point_jacobian(&robot, &q, &Isometry3::identity()).unwrap();
        let normal = j.position.column(0).cross(&j.position.column(1)).normalize();
        let p = forward::base_from_tip(&robot, &q).unwrap().translation.vector + normal;
        let (distance, _) = expect_unreachable(&robot, &IkTarget::position(p, IkFrame::Tip));
        assert!(distance > 1e-3 && distance <= 1.0 + 1e-9, "{distance}");
    }
}

#[test]
fn impossible_axis_reports_the_closest_point_meeting_the_cone() {
    // The straight robot's tool is the only configuration at full reach, and it points along z:
    // asking for an axis along x there is impossible. The report must be a configuration whose
    // axis is in the cone (many exist), at a positive distance.
    let robot = cruciform();
    let cone = 5f64.to_radians();
    let target =
        IkTarget::position(Vector3::new(0.0, 0.0, max_reach(&robot)), IkFrame::Tool).with_axis(Vector3::x(), cone);
    let (distance, angles) = expect_unreachable(&robot, &target);
    let axis = forward::z_axis(&frame(&robot, &angles, IkFrame::Tool));
    assert!(angle_between(&axis, &Vector3::x()) <= cone + 1e-7);
    assert!(distance > 1.0);
}

#[test]
fn tool_target_without_tool_is_no_tool() {
    let target = IkTarget::position(Vector3::new(0.0, 0.0, 100.0), IkFrame::Tool);
    assert_eq!(solve(&series_unit(), &target, &IkOptions::default()), Err(KinematicsError::NoTool));
    assert_eq!(solve_all(&series_unit(), &target, &IkOptions::default()), Err(KinematicsError::NoTool));
}

#[test]
fn bad_targets_and_options_are_typed_errors() {
    let robot = cruciform();
    let opts = IkOptions::default();
    let p = Vector3::new(10.0, 0.0, 200.0);
    let invalid = |t: IkTarget| matches!(solve(&robot, &t, &opts), Err(KinematicsError::InvalidTarget(_)));
    assert!(invalid(IkTarget::position(Vector3::new(f64::NAN, 0.0, 200.0), IkFrame::Tip)));
    assert!(invalid(IkTarget::position(Vector3::new(0.0, f64::INFINITY, 200.0), IkFrame::Tool)));
    assert!(invalid(IkTarget::position(p, IkFrame::Tool).with_axis(Vector3::zeros(), 0.1)));
    assert!(invalid(IkTarget::position(p, IkFrame::Tool).with_axis(Vector3::new(f64::NAN, 0.0, 1.0), 0.1)));
    assert!(invalid(IkTarget::position(p, IkFrame::Tool).with_axis(Vector3::z(), -0.1)));
    assert!(invalid(IkTarget::position(p, IkFrame::Tool).with_axis(Vector3::z(), f64::NAN)));
    let t = IkTarget::position(p, IkFrame::Tool);
    for bad in [
        IkOptions { position_tolerance: 0.0, ..opts },
        IkOptions { position_tolerance: f64::NAN, ..opts },
        IkOptions { axis_tolerance: -1.0, ..opts },
        IkOptions { starts: 0, ..opts },
        IkOptions { max_iterations: 0, ..opts },
    ] {
        assert!(matches!(solve(&robot, &t, &bad), Err(KinematicsError::InvalidOptions(_))), "{bad:?}");
    }
    assert_eq!(solve_from(&robot, &t, &opts, &[0.0; 3]), Err(KinematicsError::AngleCount { expected: 4, got: 3 }));
    assert_eq!(solve_from(&robot, &t, &opts, &[0.0, f64::NAN, 0.0, 0.0]), Err(KinematicsError::NotFinite { index: 2 }));
}

#[test]
fn same_input_gives_the_same_bits() {
    let robot = cruciform();
    let mut rng = SplitMix(9);
    for k in 0..30 {
        let q = rng.angles(&robot);
        let f = frame(&robot, &q, IkFrame::Tool);
        let mut target = IkTarget::position(f.translation.vector, IkFrame::Tool);
        if k % 2 == 1 {
            target = target.with_axis(forward::z_axis(&f), 5f64.to_radians());
        }
        let bits = |s: &IkSolution| s.angles.iter().map(|a| a.to_bits()).collect::<Vec<_>>();
        let a = solve(&robot, &target, &IkOptions::default()).unwrap();
        let b = solve(&robot, &target, &IkOptions::default()).unwrap();
        assert_eq!(bits(&a), bits(&b));
        assert_eq!(a.position_error.to_bits(), b.position_error.to_bits());
        let all_a = solve_all(&robot, &target, &IkOptions::default()).unwrap();
        let all_b = solve_all(&robot, &target, &IkOptions::default()).unwrap();
        assert_eq!(all_a.iter().map(bits).collect::<Vec<_>>(), all_b.iter().map(bits).collect::<Vec<_>>());
    }
    // Unreachable reports too.
    let far = IkTarget::position(Vector3::new(500.0, -20.0, 100.0), IkFrame::Tool);
    assert_eq!(solve(&robot, &far, &IkOptions::default()), solve(&robot, &far, &IkOptions::default()));
}

#[test]
fn solve_from_prefers_the_seed() {
    let robot = cruciform();
    let mut rng = SplitMix(10);
    let opts = IkOptions::default();
    for _ in 0..100 {
        let q = rng.angles(&robot);
        let f = frame(&robot, &q, IkFrame::Tool);
        let target = IkTarget::position(f.translation.vector, IkFrame::Tool);
        // A seed that solves the target already is returned as it is.
        let s = solve_from(&robot, &target, &opts, &q).unwrap();
        assert_eq!(s.angles, q);
        // A seed a little off (clamped where it leaves the limits) converges near itself.
        let seed: Vec<f64> = q.iter().map(|a| a + 0.02 * (2.0 * rng.next() - 1.0)).collect();
        let s = solve_from(&robot, &target, &opts, &seed).unwrap();
        check_solution(&robot, &target, &s);
        let off = s.angles.iter().zip(&q).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(off < 0.2, "moved {off} rad from the seed's neighbourhood");
    }
}

#[test]
fn solve_all_gives_distinct_valid_solutions() {
    let robot = cruciform();
    let mut rng = SplitMix(11);
    let mut total = 0;
    for k in 0..20 {
        let q = rng.angles(&robot);
        let f = frame(&robot, &q, IkFrame::Tool);
        let mut target = IkTarget::position(f.translation.vector, IkFrame::Tool);
        if k % 2 == 1 {
            target = target.with_axis(forward::z_axis(&f), 5f64.to_radians());
        }
        let all = solve_all(&robot, &target, &IkOptions::default()).unwrap();
        for (i, a) in all.iter().enumerate() {
            check_solution(&robot, &target, a);
            for b in &all[..i] {
                let d = a.angles.iter().zip(&b.angles).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
                assert!(d > DISTINCT_ANGLES);
            }
        }
        // The first is the one `solve` returns.
        assert_eq!(all[0], solve(&robot, &target, &IkOptions::default()).unwrap());
        total += all.len();
    }
    // Four sections for three coordinates leave a curve of solutions: the starts find more
    // than one on average.
    assert!(total > 40, "{total}");
}
