//! Collision queries against a clinic-like scene of ~40 convex solids: a head of many parts in
//! front of the robot, a table, a swab holder and a transport tube. The robot lies along world
//! +x at the height of the mouth, on an insertion stage along its axis; the swab (150 mm)
//! ends 13 mm past the lips when the robot is straight at stage 0.
//!
//! Run: `cargo bench -p swabplan-planner --bench collision -- --warm-up-time 1 --measurement-time 3`

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use planner::collision::{
    AllowedContact, CollisionModel, InsertionStage, ModelConfig, MotionOptions, PartId, State, Swab, World,
};
use planner::geometry::{Shape, Solid};

fn solid(name: &str, group: &str, pose: Isometry3<f64>, shape: Shape) -> Solid {
    Solid::fixed(name, group, pose, shape)
}

fn at(x: f64, y: f64, z: f64) -> Isometry3<f64> {
    Isometry3::translation(x, y, z)
}

fn rot(x: f64, y: f64, z: f64, roll: f64, pitch: f64, yaw: f64) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::new(x, y, z), UnitQuaternion::from_euler_angles(roll, pitch, yaw))
}

fn cuboid(h: [f64; 3]) -> Shape {
    Shape::Cuboid { half_extents: Vector3::new(h[0], h[1], h[2]) }
}

fn ball(radius: f64) -> Shape {
    Shape::Ball { radius }
}

fn capsule(radius: f64, half_length: f64) -> Shape {
    Shape::Capsule { radius, half_length }
}

/// The mouth opening is centred on (400, 0, 0); the posterior pharyngeal wall at x ≈ 490.
fn clinic() -> Vec<Solid> {
    use std::f64::consts::FRAC_PI_2 as Q;
    let mut s = vec![
        solid("skull", "head", at(500.0, 0.0, 95.0), ball(80.0)),
        solid("forehead", "face", at(420.0, 0.0, 95.0), cuboid([12.0, 60.0, 25.0])),
        solid("nose", "face", rot(392.0, 0.0, 45.0, 0.0, Q, 0.0), capsule(9.0, 8.0)),
        solid("upper_lip", "lips", rot(395.0, 0.0, 17.0, Q, 0.0, 0.0), capsule(5.0, 22.0)),
        solid("lower_lip", "lips", rot(395.0, 0.0, -17.0, Q, 0.0, 0.0), capsule(5.0, 22.0)),
        solid("upper_teeth", "teeth", at(407.0, 0.0, 14.0), cuboid([4.0, 20.0, 4.0])),
        solid("lower_teeth", "teeth", at(407.0, 0.0, -14.0), cuboid([4.0, 20.0, 4.0])),
        solid("tongue_front", "tongue", at(440.0, 0.0, -26.0), ball(18.0)),
        solid("tongue_back", "tongue", at(468.0, 0.0, -24.0), ball(16.0)),
        solid("hard_palate", "palate", at(440.0, 0.0, 22.0), cuboid([30.0, 20.0, 3.0])),
        solid("soft_palate", "palate", rot(482.0, 0.0, 16.0, 0.0, 0.3, 0.0), cuboid([14.0, 15.0, 3.0])),
        solid("uvula", "uvula", at(494.0, 0.0, 6.0), capsule(4.0, 5.0)),
        solid("posterior_wall", "posterior_wall", at(512.0, 0.0, 0.0), cuboid([3.0, 25.0, 40.0])),
        solid("cheek_left", "cheeks", at(445.0, 30.0, 0.0), cuboid([40.0, 4.0, 28.0])),
        solid("cheek_right", "cheeks", at(445.0, -30.0, 0.0), cuboid([40.0, 4.0, 28.0])),
        solid("jaw_left", "jaw", at(450.0, 40.0, -45.0), cuboid([45.0, 8.0, 14.0])),
        solid("jaw_right", "jaw", at(450.0, -40.0, -45.0), cuboid([45.0, 8.0, 14.0])),
        solid("chin", "face", at(410.0, 0.0, -52.0), cuboid([14.0, 30.0, 14.0])),
        solid("face_left", "face", at(412.0, 52.0, 10.0), cuboid([14.0, 10.0, 55.0])),
        solid("face_right", "face", at(412.0, -52.0, 10.0), cuboid([14.0, 10.0, 55.0])),
        solid("eye_left", "face", at(400.0, 30.0, 60.0), ball(12.0)),
        solid("eye_right", "face", at(400.0, -30.0, 60.0), ball(12.0)),
        solid("ear_left", "head", at(490.0, 75.0, 55.0), ball(15.0)),
        solid("ear_right", "head", at(490.0, -75.0, 55.0), ball(15.0)),
        solid("neck", "neck", at(510.0, 0.0, -130.0), capsule(50.0, 40.0)),
        solid("chin_rest", "head_support", at(420.0, 0.0, -72.0), cuboid([35.0, 45.0, 5.0])),
        solid("rest_post_left", "head_support", at(430.0, 60.0, -120.0), capsule(8.0, 45.0)),
        solid("rest_post_right", "head_support", at(430.0, -60.0, -120.0), capsule(8.0, 45.0)),
        solid("forehead_pad", "head_support", at(440.0, 0.0, 135.0), cuboid([20.0, 40.0, 6.0])),
        solid("support_arch", "head_support", rot(460.0, 0.0, 175.0, Q, 0.0, 0.0), capsule(8.0, 90.0)),
        solid("table", "table", at(250.0, 0.0, -180.0), cuboid([400.0, 300.0, 10.0])),
        solid("robot_mount", "mount", at(-60.0, 0.0, 0.0), cuboid([25.0, 60.0, 60.0])),
        solid("mount_post", "mount", at(-60.0, 0.0, -110.0), capsule(20.0, 50.0)),
        solid("holder", "holder", at(150.0, 160.0, -140.0), cuboid([25.0, 25.0, 30.0])),
        solid("holder_clip", "holder", at(150.0, 160.0, -100.0), capsule(4.0, 10.0)),
        solid("tube", "tube", at(150.0, -160.0, -120.0), capsule(8.0, 40.0)),
        solid("tube_rack", "tube_rack", at(150.0, -160.0, -160.0), cuboid([30.0, 30.0, 10.0])),
        solid("camera", "camera", at(300.0, 120.0, 120.0), cuboid([20.0, 20.0, 15.0])),
        solid("camera_post", "camera", at(300.0, 120.0, 0.0), capsule(10.0, 100.0)),
        solid("lamp", "lamp", at(250.0, -100.0, 200.0), ball(30.0)),
    ];
    s.truncate(40);
    s
}

fn setup() -> (CollisionModel, Swab) {
    let robot = kinematics::load_robot(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/robots/cruciform.yaml"),
    )
    .expect("robot file");
    // Base z along world +x (toward the patient), base x along world z.
    let world_from_base = Isometry3::from_parts(
        Translation3::new(0.0, 0.0, 0.0),
        UnitQuaternion::from_euler_angles(0.0, std::f64::consts::FRAC_PI_2, 0.0),
    );
    let stage = InsertionStage::new(Vector3::z(), -50.0, 100.0).expect("stage");
    let config = ModelConfig { world_from_base, stage, ..ModelConfig::default() };
    let world = World::new(&clinic()).expect("scene");
    let model = CollisionModel::new(robot, config, world).expect("model");
    let swab = Swab::new(Isometry3::identity(), 150.0, 1.0, 1.5, 20.0).expect("swab");
    (model, swab)
}

fn bench(c: &mut Criterion) {
    let (model, swab) = setup();
    let rules = model
        .allowed_contacts(2.0, vec![AllowedContact::new(PartId::SwabTip, "posterior_wall", 1.0)])
        .expect("allowed contacts");
    let states: Vec<(&str, State)> = vec![
        ("at_mouth", model.state(&[0.0; 4], 0.0).expect("state")),
        ("in_mouth", model.state(&[0.0; 4], 50.0).expect("state")),
        ("bent", model.state(&[-0.4, 0.3, -0.3, 0.2], 0.0).expect("state")),
    ];
    for (name, s) in &states {
        let cl = model.clearance(s, Some(&swab), &rules);
        eprintln!(
            "{name}: in_collision {}, clearance {:.2} mm (obstacle {:.2}, self {:.2}) closest {:?}",
            model.in_collision(s, Some(&swab), &rules),
            cl.distance,
            cl.obstacle_distance,
            cl.self_distance,
            cl.closest
        );
        c.bench_function(&format!("in_collision/{name}"), |b| {
            b.iter(|| model.in_collision(black_box(s), Some(&swab), &rules))
        });
        c.bench_function(&format!("keeps_margin/{name}"), |b| {
            b.iter(|| model.keeps_margin(black_box(s), Some(&swab), &rules))
        });
        c.bench_function(&format!("clearance/{name}"), |b| {
            b.iter(|| model.clearance(black_box(s), Some(&swab), &rules))
        });
    }
    // Insertion into the mouth along the stage, and an approach from a bent pose.
    let (a, b) = (&states[0].1, &states[1].1);
    let (m1, m2) = (
        model.check_motion(a, b, Some(&swab), &rules, &MotionOptions::default()),
        model.check_motion(&states[2].1, a, Some(&swab), &rules, &MotionOptions::default()),
    );
    eprintln!("insert: free {} checks {}; approach: free {} checks {}", m1.free, m1.checks, m2.free, m2.checks);
    c.bench_function("check_motion/insert", |bn| {
        bn.iter(|| model.check_motion(black_box(a), b, Some(&swab), &rules, &MotionOptions::default()))
    });
    c.bench_function("check_motion/approach", |bn| {
        bn.iter(|| model.check_motion(black_box(&states[2].1), a, Some(&swab), &rules, &MotionOptions::default()))
    });
}

/// The shipped default scene: full robot + held swab against every solid of clinic.yaml.
fn bench_clinic(c: &mut Criterion) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/clinic.yaml");
    let scene = planner::scene::load_scene(&path).expect("clinic.yaml");
    let sc = planner::collision::SceneCollision::new(&scene).expect("collision model");
    let (model, swab, rules) = (&sc.model, Some(&sc.swab), &sc.touch_nothing);
    // Park; the swab tip 10 mm before the lips; 60 mm deep in the mouth (clinic.yaml's comments:
    // the tip reaches the opening at stage 100); and a bent pose over the table.
    let states: Vec<(&str, State)> = vec![
        ("park", model.state(&scene.start, 0.0).expect("state")),
        ("before_mouth", model.state(&[0.0; 4], 90.0).expect("state")),
        ("in_mouth", model.state(&[0.0; 4], 160.0).expect("state")),
        ("bent", model.state(&[0.6, 0.2, 0.5, -0.3], 60.0).expect("state")),
    ];
    for (name, s) in &states {
        let cl = model.clearance(s, swab, rules);
        eprintln!(
            "clinic/{name}: clearance {:.2} mm closest {:?}",
            cl.distance,
            cl.closest.as_ref().map(planner::collision::pair_names)
        );
        c.bench_function(&format!("clinic/in_collision/{name}"), |b| {
            b.iter(|| model.in_collision(black_box(s), swab, rules))
        });
        c.bench_function(&format!("clinic/clearance/{name}"), |b| {
            b.iter(|| model.clearance(black_box(s), swab, rules))
        });
    }
}

criterion_group!(benches, bench, bench_clinic);
criterion_main!(benches);
