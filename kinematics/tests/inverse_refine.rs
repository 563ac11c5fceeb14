//! The local solve `inverse::refine` with and without a prismatic base axis, against expected
//! values from elsewhere: forward-kinematics round trips with a known stage position, the
//! straight robot on its own axis (hand-worked: only the stage moves the tip along the axis),
//! clamped limits, and its errors.

mod support;

use kinematics::forward;
use kinematics::inverse::{refine, PointTarget, PrismaticBase, RefineOptions};
use kinematics::KinematicsError;
use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use support::cruciform;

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

    fn signed(&mut self) -> f64 {
        2.0 * self.next() - 1.0
    }
}

/// A frame off the tool's axis and tilted, so that position and axis are both non-trivial.
fn tip_from_point() -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::new(2.0, -3.0, 40.0), UnitQuaternion::from_euler_angles(0.1, -0.2, 0.3))
}

/// The target a configuration (angles, stage position) puts the point frame at, by the public
/// forward kinematics and the stage's definition (the base translated by s · direction).
fn target_of(angles: &[f64], stage: f64, direction: &Vector3<f64>, with_axis: bool) -> PointTarget {
    let robot = cruciform();
    let frame = forward::base_from_tip(&robot, angles).unwrap() * tip_from_point();
    PointTarget {
        tip_from_point: tip_from_point(),
        position: frame.translation.vector + direction.normalize() * stage,
        axis: with_axis.then(|| Unit::new_normalize(forward::z_axis(&frame))),
    }
}

#[test]
fn round_trip_with_a_known_stage_position() {
    // Five unknowns (four angles, the stage) for five constraints (point, axis): locally a
    // unique solution, so from a nearby seed the generating configuration comes back.
    let robot = cruciform();
    let mut rng = SplitMix(11);
    let direction = Vector3::new(0.3, -0.2, 1.0);
    let stage = PrismaticBase::new(direction, -50.0, 150.0).unwrap();
    let options = RefineOptions::default().with_axis_weight(150.0);
    for i in 0..200 {
        // Away from the limits and from the straight robot, where the point and axis
        // constraints lose rank (a bending plane's angle is then undefined).
        let q: Vec<f64> =
            robot.sections().iter().map(|s| (0.2 + 0.6 * rng.next()) * s.limit * rng.signed().signum()).collect();
        let s0 = -40.0 + 180.0 * rng.next();
        let target = target_of(&q, s0, &direction, true);
        let seed: Vec<f64> = q.iter().map(|a| a + 0.03 * rng.signed()).collect();
        let fit = refine(&robot, &stage, &target, &options, &seed, s0 + 3.0 * rng.signed()).unwrap();
        assert!(fit.converged, "{i}: {fit:?}");
        // Independently: the public FK of the result, moved by the stage.
        let f = forward::base_from_tip(&robot, &fit.angles).unwrap() * tip_from_point();
        let p = f.translation.vector + direction.normalize() * fit.stage;
        assert!((p - target.position).norm() < 1e-8, "{i}: {}", (p - target.position).norm());
        assert!((forward::z_axis(&f) - target.axis.unwrap().into_inner()).norm() < 1e-10);
        assert!((fit.stage - s0).abs() < 1e-6, "{i}: stage {} vs {s0}", fit.stage);
        for (a, b) in fit.angles.iter().zip(&q) {
            // The point and axis are met to 1e-9 mm; the angles follow to the conditioning.
            assert!((a - b).abs() < 1e-6, "{i}: {:?} vs {q:?}", fit.angles);
        }
    }
}

#[test]
fn straight_robot_reaches_a_point_on_its_axis_only_with_the_stage() {
    // The straight robot's tip is at (0, 0, L), L = 248 mm (2 × (2 × 50 + 10 + 14), the robot
    // file); bending only shortens its reach along z. A tip target 30 mm further up the axis
    // is reached by a stage along z at s = 30 and the angles at 0; without a stage the
    // straight robot is stationary (every angle's gradient vanishes) 30 mm short.
    let robot = cruciform();
    let length = 2.0 * (2.0 * 50.0 + 10.0 + 14.0);
    assert_eq!(robot.straight_length(), length);
    let target = PointTarget {
        tip_from_point: Isometry3::identity(),
        position: Vector3::new(0.0, 0.0, length + 30.0),
        axis: Some(Vector3::z_axis()),
    };
    let options = RefineOptions::default();
    let staged = PrismaticBase::new(Vector3::z(), 0.0, 100.0).unwrap();
    let fit = refine(&robot, &staged, &target, &options, &[0.0; 4], 0.0).unwrap();
    assert!(fit.converged, "{fit:?}");
    assert!((fit.stage - 30.0).abs() < 1e-9, "{fit:?}");
    assert!(fit.angles.iter().all(|a| a.abs() < 1e-9), "{fit:?}");
    assert!(fit.axis_error.unwrap() < 1e-9);

    let fixed = refine(&robot, &PrismaticBase::fixed(), &target, &options, &[0.0; 4], 0.0).unwrap();
    assert!(!fixed.converged);
    assert_eq!(fixed.stage, 0.0);
    assert!((fixed.position_error - 30.0).abs() < 1e-9, "{fixed:?}");

    // The stage's travel ends at 20 mm: clamped there, 10 mm short.
    let short = PrismaticBase::new(Vector3::z(), 0.0, 20.0).unwrap();
    let fit = refine(&robot, &short, &target, &options, &[0.0; 4], 0.0).unwrap();
    assert!(!fit.converged);
    assert_eq!(fit.stage, 20.0);
    assert!((fit.position_error - 10.0).abs() < 1e-9, "{fit:?}");
}

#[test]
fn a_fixed_base_at_a_seed_stage_is_the_shifted_target() {
    // A fixed base (min = max) keeps the seed's stage (clamped into [min, max]) and solves the
    // angles only: the same angles as the fixed-base target shifted by that offset.
    let robot = cruciform();
    let q = [0.4, -0.3, 0.6, 0.2];
    let direction = Vector3::new(1.0, 0.0, 0.0);
    let target = target_of(&q, 12.0, &direction, false);
    let fixed = PrismaticBase::new(direction, 12.0, 12.0).unwrap();
    let seed = [0.35, -0.25, 0.55, 0.25];
    let fit = refine(&robot, &fixed, &target, &RefineOptions::default(), &seed, 0.0).unwrap();
    assert_eq!(fit.stage, 12.0);
    assert!(fit.converged, "{fit:?}");
    let f = forward::base_from_tip(&robot, &fit.angles).unwrap() * tip_from_point();
    assert!((f.translation.vector + direction * 12.0 - target.position).norm() < 1e-8);
}

#[test]
fn limits_are_respected() {
    let robot = cruciform();
    let limit = robot.sections()[0].limit;
    // Seeds beyond the limits are clamped into them.
    let direction = Vector3::z();
    let stage = PrismaticBase::new(direction, -10.0, 10.0).unwrap();
    let q = [0.5, 0.5, -0.5, 0.5];
    let target = target_of(&q, 5.0, &direction, true);
    let fit = refine(&robot, &stage, &target, &RefineOptions::default(), &[3.0, 0.5, -0.5, 0.5], 40.0).unwrap();
    robot.check_angles(&fit.angles).unwrap();
    assert!((-10.0..=10.0).contains(&fit.stage));
    // A target that section 1 would have to bend past its limit for: the planar robot bent in
    // section 1 only (plane φ = 0) to 95°; the solver stops at the limit, not beyond.
    let beyond = [95f64.to_radians(), 0.0, 0.0, 0.0];
    let target = PointTarget {
        tip_from_point: Isometry3::identity(),
        position: forward::base_from_tip(&robot, &beyond).unwrap().translation.vector,
        axis: None,
    };
    let fit = refine(&robot, &PrismaticBase::fixed(), &target, &RefineOptions::default(), &[1.4, 0.0, 0.0, 0.0], 0.0)
        .unwrap();
    for (a, s) in fit.angles.iter().zip(robot.sections()) {
        assert!(a.abs() <= s.limit, "{:?}", fit.angles);
    }
    assert!(fit.angles[0] <= limit);
    // The stage clamped at the end of its travel: a target 60 mm along the stage from a
    // reachable one, travel up to 25 mm; the seed stage clamped to it stays there.
    let stage = PrismaticBase::new(direction, 0.0, 25.0).unwrap();
    let target = target_of(&q, 60.0, &direction, false);
    let fit = refine(&robot, &stage, &target, &RefineOptions::default(), &q, 0.0).unwrap();
    assert_eq!(fit.stage, 25.0);
    robot.check_angles(&fit.angles).unwrap();
}

#[test]
fn bad_input_is_an_error() {
    let robot = cruciform();
    let target = target_of(&[0.1; 4], 0.0, &Vector3::z(), true);
    let fixed = PrismaticBase::fixed();
    let options = RefineOptions::default();
    assert_eq!(
        refine(&robot, &fixed, &target, &options, &[0.0; 3], 0.0),
        Err(KinematicsError::AngleCount { expected: 4, got: 3 })
    );
    assert_eq!(
        refine(&robot, &fixed, &target, &options, &[0.0; 5], 0.0),
        Err(KinematicsError::AngleCount { expected: 4, got: 5 })
    );
    assert_eq!(
        refine(&robot, &fixed, &target, &options, &[0.0, f64::NAN, 0.0, 0.0], 0.0),
        Err(KinematicsError::NotFinite { index: 2 })
    );
    let invalid_target = |r| matches!(r, Err(KinematicsError::InvalidTarget(_)));
    assert!(invalid_target(refine(&robot, &fixed, &target, &options, &[0.0; 4], f64::NAN)));
    let nan = PointTarget { position: Vector3::new(0.0, f64::INFINITY, 0.0), ..target };
    assert!(invalid_target(refine(&robot, &fixed, &nan, &options, &[0.0; 4], 0.0)));
    assert!(matches!(PrismaticBase::new(Vector3::zeros(), 0.0, 1.0), Err(KinematicsError::InvalidTarget(_))));
    assert!(matches!(PrismaticBase::new(Vector3::z(), 1.0, 0.0), Err(KinematicsError::InvalidTarget(_))));
    for bad in [
        RefineOptions { max_iterations: 0, ..options },
        RefineOptions { initial_damping: 0.0, ..options },
        RefineOptions { axis_weight: Some(-1.0), ..options },
        RefineOptions { position_tolerance: f64::NAN, ..options },
        RefineOptions { min_relative_gain: 1.0, ..options },
    ] {
        assert!(matches!(
            refine(&robot, &fixed, &target, &bad, &[0.0; 4], 0.0),
            Err(KinematicsError::InvalidOptions(_))
        ));
    }
}
