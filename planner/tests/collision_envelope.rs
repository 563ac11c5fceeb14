//! The capsule envelope covers the body tube (dense points from `base_from_backbone` plus radial
//! offsets up to the body radius) over random configurations, and stays within the stated
//! excess.

use std::path::Path;

use kinematics::forward::{base_from_backbone, section_frames};
use kinematics::Robot;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use planner::collision::envelope::{chords_for, sagitta};
use planner::collision::{BodyCapsule, CollisionModel, Envelope, InsertionStage, ModelConfig, PartId, World};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn cruciform() -> Robot {
    kinematics::load_robot(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/robots/cruciform.yaml")).unwrap()
}

fn point_segment(p: &Point3<f64>, a: &Point3<f64>, b: &Point3<f64>) -> f64 {
    let u = b - a;
    let t = if u.norm_squared() > 0.0 { ((p - a).dot(&u) / u.norm_squared()).clamp(0.0, 1.0) } else { 0.0 };
    (p - (a + u * t)).norm()
}

/// Signed distance from `p` to the union of capsules (≤ 0 inside).
fn union_depth(p: &Point3<f64>, caps: &[BodyCapsule]) -> f64 {
    caps.iter().map(|c| point_segment(p, &c.a, &c.b) - c.radius).fold(f64::INFINITY, f64::min)
}

fn random_angles(robot: &Robot, rng: &mut ChaCha8Rng) -> Vec<f64> {
    robot.sections().iter().map(|s| rng.random_range(-s.limit..=s.limit)).collect()
}

fn assert_covers(robot: &Robot, env: &Envelope, angles: &[f64]) {
    let caps = env.capsules(angles, &Isometry3::identity());
    let r = robot.max_body_radius();
    let length = robot.straight_length();
    let steps = (length / 0.5) as usize;
    let mut worst = f64::NEG_INFINITY;
    for i in 0..=steps {
        let s = length * i as f64 / steps as f64;
        let f = base_from_backbone(robot, angles, s).unwrap();
        for rho in [0.0, 0.5 * r, r] {
            for k in 0..24 {
                let psi = std::f64::consts::TAU * k as f64 / 24.0;
                let p = f * Point3::new(rho * psi.cos(), rho * psi.sin(), 0.0);
                worst = worst.max(union_depth(&p, &caps));
            }
        }
    }
    assert!(worst <= 1e-9, "a body point is {worst} mm outside the envelope at {angles:?}");
}

#[test]
fn envelope_covers_the_body_tube_on_random_configurations() {
    let robot = cruciform();
    let env = Envelope::new(&robot, 10.0, 0.25).unwrap();
    assert_eq!(env.chords(), vec![7; 4]);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for _ in 0..60 {
        let a = random_angles(&robot, &mut rng);
        assert_covers(&robot, &env, &a);
    }
    // The corners of the box of limits, where the sagitta is largest.
    for signs in 0..16u32 {
        let a: Vec<f64> =
            (0..4).map(|i| if signs >> i & 1 == 1 { 1.0 } else { -1.0 } * robot.sections()[i].limit).collect();
        assert_covers(&robot, &env, &a);
    }
}

#[test]
fn coarser_envelope_still_covers_because_the_radius_grows() {
    // One chord per sheet: the sagitta at 85° is ≈ 9 mm, added to the radius; still a cover.
    let robot = cruciform();
    let env = Envelope::new(&robot, 10.0, 10.0).unwrap();
    assert_eq!(env.chords(), vec![1; 4]);
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    for _ in 0..20 {
        let a = random_angles(&robot, &mut rng);
        assert_covers(&robot, &env, &a);
    }
}

#[test]
fn excess_stays_within_the_stated_bound() {
    let robot = cruciform();
    let env = Envelope::new(&robot, 10.0, 0.25).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    for _ in 0..200 {
        let a = random_angles(&robot, &mut rng);
        for c in env.capsules(&a, &Isometry3::identity()) {
            if let PartId::Section(i) = c.part {
                let s = &robot.sections()[i - 1];
                let excess = c.radius - s.body_radius;
                assert!((0.0..=0.25).contains(&excess), "{excess}");
                // The bound of the doc comment: h ≤ |α| S / (8 k²).
                let k = chords_for(s.arc_length, s.limit, 0.25) as f64;
                assert!(excess <= a[i - 1].abs() * s.arc_length / (8.0 * k * k) + 1e-12);
                assert!((excess - sagitta(s.arc_length, a[i - 1], k as usize)).abs() < 1e-12);
            }
        }
    }
}

#[test]
fn chord_ends_and_connectors_follow_the_kinematic_frames() {
    let robot = cruciform();
    let env = Envelope::new(&robot, 10.0, 0.25).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(10);
    for _ in 0..50 {
        let a = random_angles(&robot, &mut rng);
        let caps = env.capsules(&a, &Isometry3::identity());
        let frames = section_frames(&robot, &a).unwrap();
        for (i, f) in frames.iter().enumerate() {
            let conn = caps.iter().find(|c| c.part == PartId::Connector(i + 1)).unwrap();
            assert!((conn.a.coords - f.base_from_arc_end.translation.vector).norm() < 1e-9);
            assert!((conn.b.coords - f.base_from_end.translation.vector).norm() < 1e-9);
        }
        let tool = caps.iter().find(|c| c.part == PartId::Tool).unwrap();
        let base_from_tool = kinematics::forward::base_from_tool(&robot, &a).unwrap();
        assert!((tool.b.coords - base_from_tool.translation.vector).norm() < 1e-9);
        assert_eq!(tool.radius, 10.0);
    }
}

#[test]
fn posed_capsules_follow_base_placement_and_stage() {
    let robot = cruciform();
    let world_from_base =
        Isometry3::from_parts(Translation3::new(10.0, -20.0, 30.0), UnitQuaternion::from_euler_angles(0.3, -0.2, 1.0));
    let stage = InsertionStage::new(Vector3::new(0.0, 2.0, 0.0), -50.0, 50.0).unwrap();
    let config = ModelConfig { world_from_base, stage, ..ModelConfig::default() };
    let model = CollisionModel::new(robot.clone(), config, World::empty()).unwrap();
    let a = [0.3, -0.5, 0.7, 0.1];
    let state = model.state(&a, 12.5).unwrap();
    let expected = world_from_base * Translation3::new(0.0, 12.5, 0.0);
    let base_caps = model.envelope().capsules(&a, &Isometry3::identity());
    for (w, b) in model.capsules(&state, None).iter().zip(&base_caps) {
        assert!((w.a - expected * b.a).norm() < 1e-9 && (w.b - expected * b.b).norm() < 1e-9);
    }
    assert!(model.state(&a, 60.0).is_err());
    assert!(model.state(&[0.0, 0.0, 0.0, 2.0], 0.0).is_err());
    assert!(model.state(&[0.0, 0.0, 0.0], 0.0).is_err());
}
