//! State queries against geometry worked by hand. The straight robot stands at the origin along
//! +z: body capsules of radius 21 mm from z = 0 to 248 mm, the tool capsule (radius 10) from
//! z = 248 to 263, and a swab along the tool axis from z = 263 to 413.

use std::path::Path;

use kinematics::Robot;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use planner::collision::{AllowedContact, CollisionModel, ModelConfig, Other, PartId, Swab, World};
use planner::geometry::{Shape, Solid};
use rand::{RngExt, SeedableRng};

fn cruciform() -> Robot {
    kinematics::load_robot(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/robots/cruciform.yaml")).unwrap()
}

fn at(x: f64, y: f64, z: f64) -> Isometry3<f64> {
    Isometry3::translation(x, y, z)
}

fn solid(name: &str, group: &str, pose: Isometry3<f64>, shape: Shape) -> Solid {
    Solid::fixed(name, group, pose, shape)
}

fn ball(name: &str, group: &str, c: [f64; 3], radius: f64) -> Solid {
    solid(name, group, at(c[0], c[1], c[2]), Shape::Ball { radius })
}

fn cuboid(name: &str, group: &str, pose: Isometry3<f64>, h: [f64; 3]) -> Solid {
    solid(name, group, pose, Shape::Cuboid { half_extents: Vector3::new(h[0], h[1], h[2]) })
}

fn model(solids: Vec<Solid>) -> CollisionModel {
    CollisionModel::new(cruciform(), ModelConfig::default(), World::new(&solids).unwrap()).unwrap()
}

fn swab() -> Swab {
    Swab::new(Isometry3::identity(), 150.0, 1.0, 1.5, 20.0).unwrap()
}

const F32: f64 = 1e-3;

#[test]
fn sphere_beside_the_straight_robot() {
    let m = model(vec![ball("s", "thing", [100.0, 0.0, 100.0], 10.0)]);
    let none = m.allowed_contacts(2.0, vec![]).unwrap();
    let s = m.state(&[0.0; 4], 0.0).unwrap();
    let c = m.clearance(&s, None, &none);
    assert!((c.obstacle_distance - 69.0).abs() < F32, "{}", c.obstacle_distance);
    // Self: links 2 and 4 of the straight robot are 60 mm apart (link 3), less two 21 mm caps.
    assert!((c.self_distance - 18.0).abs() < F32, "{}", c.self_distance);
    assert_eq!(c.distance, c.self_distance);
    assert!(c.margin_ok && !c.collision);
    let pair = c.obstacle_closest.unwrap();
    assert!(matches!(pair.part, PartId::Section(_)));
    assert_eq!(pair.other, Other::Obstacle { solid: "s".into(), group: "thing".into() });
    assert!(!m.in_collision(&s, None, &none) && m.keeps_margin(&s, None, &none));
    // Penetrating by 1 mm: signed distance −1.
    let m = model(vec![ball("s", "thing", [30.0, 0.0, 100.0], 10.0)]);
    let none = m.allowed_contacts(2.0, vec![]).unwrap();
    let c = m.clearance(&s, None, &none);
    assert!((c.obstacle_distance + 1.0).abs() < F32, "{}", c.obstacle_distance);
    assert!(c.collision && !c.margin_ok && m.in_collision(&s, None, &none));
}

#[test]
fn boxes_beside_and_above_the_straight_robot() {
    // Face at x = 55: 55 − 21 = 34 mm from the body.
    let side = cuboid("side", "wall", at(60.0, 0.0, 120.0), [5.0, 50.0, 50.0]);
    // Bottom face at z = 300, tool capsule ends at 263 + 10 = 273: 27 mm; the swab tip ends at
    // 413, so a box with its bottom at 450 is 37 mm from the swab.
    let top = cuboid("top", "ceiling", at(0.0, 0.0, 310.0), [30.0, 30.0, 10.0]);
    let m = model(vec![side.clone(), top]);
    let none = m.allowed_contacts(1.0, vec![]).unwrap();
    let s = m.state(&[0.0; 4], 0.0).unwrap();
    let c = m.clearance(&s, None, &none);
    assert!((c.obstacle_distance - 27.0).abs() < F32, "{}", c.obstacle_distance);
    assert_eq!(c.obstacle_closest.as_ref().unwrap().part, PartId::Tool);
    let m = model(vec![side, cuboid("top", "ceiling", at(0.0, 0.0, 460.0), [30.0, 30.0, 10.0])]);
    let none = m.allowed_contacts(1.0, vec![]).unwrap();
    let c = m.clearance(&s, Some(&swab()), &none);
    assert!((c.obstacle_distance - 34.0).abs() < F32, "{}", c.obstacle_distance);
    // A rotated box: 45° about z, corner toward the robot at x = 60 − 10·√2·… (edge at 45°):
    // half extents 10 × 10, centre at x = 60 → nearest edge at x = 60 − 10√2.
    let rot = Isometry3::from_parts(
        Translation3::new(60.0, 0.0, 120.0),
        UnitQuaternion::from_euler_angles(0.0, 0.0, 0.25 * std::f64::consts::PI),
    );
    let m = model(vec![cuboid("diamond", "wall", rot, [10.0, 10.0, 50.0])]);
    let none = m.allowed_contacts(1.0, vec![]).unwrap();
    let c = m.clearance(&s, None, &none);
    assert!((c.obstacle_distance - (60.0 - 10.0 * 2f64.sqrt() - 21.0)).abs() < F32, "{}", c.obstacle_distance);
    // Penetration into a box: face at x = 15 → −6 mm.
    let m = model(vec![cuboid("deep", "wall", at(20.0, 0.0, 120.0), [5.0, 50.0, 50.0])]);
    let none = m.allowed_contacts(1.0, vec![]).unwrap();
    let c = m.clearance(&s, None, &none);
    assert!((c.obstacle_distance + 6.0).abs() < 1e-2, "{}", c.obstacle_distance);
    assert!(m.in_collision(&s, None, &none));
}

#[test]
fn capsule_and_cylinder_obstacles() {
    // A vertical capsule of radius 5 at x = 80: 80 − 5 − 21 = 54. A cylinder along z of
    // radius 4 at y = −70: 70 − 4 − 21 = 45.
    let m = model(vec![
        solid("rod", "a", at(80.0, 0.0, 100.0), Shape::Capsule { radius: 5.0, half_length: 40.0 }),
        solid("can", "b", at(0.0, -70.0, 100.0), Shape::Cylinder { radius: 4.0, half_height: 40.0 }),
    ]);
    let none = m.allowed_contacts(1.0, vec![]).unwrap();
    let s = m.state(&[0.0; 4], 0.0).unwrap();
    let c = m.clearance(&s, None, &none);
    assert!((c.obstacle_distance - 45.0).abs() < 1e-2, "{}", c.obstacle_distance);
    assert_eq!(c.obstacle_closest.unwrap().other, Other::Obstacle { solid: "can".into(), group: "b".into() });
    // The cylinder lies along z (not parry's y): 40 mm above the tool end it is still far.
    let m = model(vec![solid("lid", "b", at(0.0, 0.0, 300.0), Shape::Cylinder { radius: 30.0, half_height: 5.0 })]);
    let none = m.allowed_contacts(1.0, vec![]).unwrap();
    let c = m.clearance(&s, None, &none);
    assert!((c.obstacle_distance - (295.0 - 273.0)).abs() < 1e-2, "{}", c.obstacle_distance);
}

#[test]
fn swab_inside_a_tongue_is_a_collision() {
    // A tongue-like ball that swallows the swab tip (z 393..413) whole; the shaft's touch is
    // allowed, so the tip alone must report the collision.
    let tongue = ball("tongue", "tongue", [0.0, 0.0, 400.0], 30.0);
    let m = model(vec![tongue]);
    let s = m.state(&[0.0; 4], 0.0).unwrap();
    let rules = m.allowed_contacts(1.0, vec![AllowedContact::new(PartId::SwabShaft, "tongue", 1000.0)]).unwrap();
    assert!(m.in_collision(&s, Some(&swab()), &rules));
    let c = m.clearance(&s, Some(&swab()), &rules);
    assert!(c.collision && c.obstacle_distance < -20.0, "{}", c.obstacle_distance);
    assert_eq!(c.obstacle_closest.unwrap().part, PartId::SwabTip);
    // Without the swab the robot is clear of it.
    assert!(!m.in_collision(&s, None, &rules));
}

/// A closed, outward-oriented box mesh.
fn box_mesh(c: [f64; 3], h: f64, inward: bool) -> Shape {
    let mut vertices = Vec::new();
    for i in 0..8 {
        let s = |b: usize| if i >> b & 1 == 1 { h } else { -h };
        vertices.push(Point3::new(c[0] + s(0), c[1] + s(1), c[2] + s(2)));
    }
    let quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
    let mut triangles = Vec::new();
    for q in quads {
        let (a, b) = ([q[0], q[1], q[2]], [q[0], q[2], q[3]]);
        for mut t in [a, b] {
            if inward {
                t.swap(1, 2);
            }
            triangles.push(t);
        }
    }
    Shape::TriMesh { vertices, triangles }
}

#[test]
fn a_body_wholly_inside_a_closed_mesh_collides() {
    let s_ = Isometry3::identity();
    for inward in [false, true] {
        // A 30 mm cube around the swab tip: no surface crossing by the tip, yet a collision.
        let m = model(vec![solid("blob", "tongue", s_, box_mesh([0.0, 0.0, 403.0], 15.0, inward))]);
        let s = m.state(&[0.0; 4], 0.0).unwrap();
        let rules = m.allowed_contacts(1.0, vec![AllowedContact::new(PartId::SwabShaft, "tongue", 1000.0)]).unwrap();
        assert!(m.in_collision(&s, Some(&swab()), &rules), "inward = {inward}");
        let c = m.clearance(&s, Some(&swab()), &rules);
        assert!(c.obstacle_distance < 0.0 && c.obstacle_closest.unwrap().part == PartId::SwabTip);
        // A room around everything: the robot is inside a closed mesh, so it collides.
        let m = model(vec![solid("room", "room", s_, box_mesh([0.0, 0.0, 0.0], 1000.0, inward))]);
        let none = m.allowed_contacts(1.0, vec![]).unwrap();
        assert!(m.in_collision(&s, Some(&swab()), &none));
        // A mesh beside the robot: 60 − 10 − 21 = 29 mm, as the convex box would give.
        let m = model(vec![solid("cube", "wall", s_, box_mesh([60.0, 0.0, 100.0], 10.0, inward))]);
        let none = m.allowed_contacts(1.0, vec![]).unwrap();
        let c = m.clearance(&s, None, &none);
        assert!((c.obstacle_distance - 29.0).abs() < F32, "{}", c.obstacle_distance);
        assert!(!m.in_collision(&s, None, &none));
    }
    // An open mesh is refused: it encloses nothing.
    let Shape::TriMesh { vertices, mut triangles } = box_mesh([0.0; 3], 1.0, false) else { unreachable!() };
    triangles.pop();
    assert!(World::new(&[solid("open", "x", s_, Shape::TriMesh { vertices, triangles })]).is_err());
}

#[test]
fn allowed_contacts_hold_for_the_named_region_only() {
    // Two walls level with the swab tip's end (z = 413), in different groups; the tip presses
    // 0.5 mm into whichever is placed at z = 412.5 (bottom face).
    let wall = |group: &str, z_face: f64| cuboid(group, group, at(0.0, 0.0, z_face + 5.0), [20.0, 20.0, 5.0]);
    let s = |m: &CollisionModel| m.state(&[0.0; 4], 0.0).unwrap();
    let table = |m: &CollisionModel| {
        m.allowed_contacts(2.0, vec![AllowedContact::new(PartId::SwabTip, "posterior_wall", 1.0)]).unwrap()
    };
    // Into the posterior wall: allowed, and it does not count toward the clearance.
    let m = model(vec![wall("posterior_wall", 412.5), ball("far", "cheek", [200.0, 0.0, 100.0], 10.0)]);
    let rules = table(&m);
    assert!(!m.in_collision(&s(&m), Some(&swab()), &rules));
    let c = m.clearance(&s(&m), Some(&swab()), &rules);
    assert!(c.margin_ok && !c.collision, "{c:?}");
    // The closest pair that counts is the (not allowed) shaft: it ends at 393 + 1 mm, 18.5 mm
    // below the wall; the cheek ball is 200 − 10 − 21 = 169 mm away.
    assert!((c.obstacle_distance - 18.5).abs() < F32, "{}", c.obstacle_distance);
    assert_eq!(c.obstacle_closest.as_ref().unwrap().part, PartId::SwabShaft);
    assert!((c.allowed_slack - 0.5).abs() < F32, "{}", c.allowed_slack);
    assert_eq!(c.allowed_closest.as_ref().unwrap().part, PartId::SwabTip);
    assert!(m.keeps_margin(&s(&m), Some(&swab()), &rules));
    // The same penetration into the tongue: a collision.
    let m = model(vec![wall("tongue", 412.5), wall("posterior_wall", 600.0)]);
    let rules = table(&m);
    assert!(m.in_collision(&s(&m), Some(&swab()), &rules));
    let c = m.clearance(&s(&m), Some(&swab()), &rules);
    assert!(c.collision && (c.obstacle_distance + 0.5).abs() < F32);
    assert_eq!(c.obstacle_closest.unwrap().other, Other::Obstacle { solid: "tongue".into(), group: "tongue".into() });
    // Beyond the allowance (1.5 mm into the posterior wall): a collision.
    let m = model(vec![wall("posterior_wall", 411.5)]);
    let rules = table(&m);
    assert!(m.in_collision(&s(&m), Some(&swab()), &rules));
    let c = m.clearance(&s(&m), Some(&swab()), &rules);
    assert!(c.collision && !c.margin_ok && (c.allowed_slack + 0.5).abs() < F32);
    // Unknown group: refused, not silently ignored.
    assert!(m.allowed_contacts(2.0, vec![AllowedContact::new(PartId::SwabTip, "posterior-wall", 1.0)]).is_err());
}

#[test]
fn boolean_queries_agree_with_clearance_on_random_states() {
    let robot = cruciform();
    let mut solids = Vec::new();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    for i in 0..25 {
        let c = [rng.random_range(-200.0..200.0), rng.random_range(-200.0..200.0), rng.random_range(0.0..400.0)];
        let shape = match i % 3 {
            0 => Shape::Ball { radius: rng.random_range(5.0..30.0) },
            1 => Shape::Cuboid { half_extents: Vector3::new(10.0, 20.0, rng.random_range(2.0..30.0)) },
            _ => Shape::Capsule { radius: 6.0, half_length: 20.0 },
        };
        let pose = Isometry3::from_parts(
            Translation3::new(c[0], c[1], c[2]),
            UnitQuaternion::from_euler_angles(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), 0.0),
        );
        solids.push(solid(&format!("s{i}"), &format!("g{}", i % 4), pose, shape));
    }
    let m = CollisionModel::new(robot.clone(), ModelConfig::default(), World::new(&solids).unwrap()).unwrap();
    let rules = m.allowed_contacts(3.0, vec![AllowedContact::new(PartId::SwabTip, "g1", 2.0)]).unwrap();
    let (mut hits, mut margins) = (0, 0);
    for _ in 0..3000 {
        let a: Vec<f64> = robot.sections().iter().map(|s| rng.random_range(-s.limit..=s.limit)).collect();
        let s = m.state(&a, 0.0).unwrap();
        let c = m.clearance(&s, Some(&swab()), &rules);
        // Skip states within f32 noise of a boundary.
        if c.distance.abs() < 1e-3 || (c.distance - 3.0).abs() < 1e-3 || c.allowed_slack.abs() < 1e-3 {
            continue;
        }
        assert_eq!(m.in_collision(&s, Some(&swab()), &rules), c.collision, "{a:?} {c:?}");
        assert_eq!(m.keeps_margin(&s, Some(&swab()), &rules), c.margin_ok, "{a:?} {c:?}");
        hits += usize::from(c.collision);
        margins += usize::from(!c.margin_ok);
    }
    assert!(hits > 100 && margins > hits, "{hits} {margins}");
}

#[test]
fn pruned_clearance_equals_the_brute_force_minimum() {
    // Brute force over every capsule and solid with the f64 capsules and exact ball distances.
    let robot = cruciform();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
    let balls: Vec<([f64; 3], f64)> = (0..30)
        .map(|_| {
            (
                [rng.random_range(-250.0..250.0), rng.random_range(-250.0..250.0), rng.random_range(-50.0..450.0)],
                rng.random_range(3.0..25.0),
            )
        })
        .collect();
    let solids: Vec<Solid> = balls.iter().enumerate().map(|(i, (c, r))| ball(&format!("b{i}"), "g", *c, *r)).collect();
    let m = CollisionModel::new(robot.clone(), ModelConfig::default(), World::new(&solids).unwrap()).unwrap();
    let none = m.allowed_contacts(0.0, vec![]).unwrap();
    for _ in 0..500 {
        let a: Vec<f64> = robot.sections().iter().map(|s| rng.random_range(-s.limit..=s.limit)).collect();
        let s = m.state(&a, 0.0).unwrap();
        let c = m.clearance(&s, Some(&swab()), &none);
        let mut brute = f64::INFINITY;
        for cap in m.capsules(&s, Some(&swab())) {
            for (centre, r) in &balls {
                let p = Point3::from(*centre);
                let u = cap.b - cap.a;
                let t = ((p - cap.a).dot(&u) / u.norm_squared().max(1e-12)).clamp(0.0, 1.0);
                brute = brute.min((p - (cap.a + u * t)).norm() - cap.radius - r);
            }
        }
        assert!((c.obstacle_distance - brute).abs() < 2e-3, "{} vs {brute}", c.obstacle_distance);
    }
}

#[test]
fn a_state_needs_one_angle_per_section() {
    // The model's `state` is the planner's boundary for configurations: too few or too many
    // angles are refused with the robot's own count error, never walked over part of the chain.
    let m = model(Vec::new());
    for n in [0, 3, 5] {
        let e = m.state(&vec![0.0; n], 0.0).expect_err("not one angle per section");
        assert!(
            matches!(e, planner::collision::CollisionError::Kinematics(kinematics::KinematicsError::AngleCount { expected: 4, got }) if got == n),
            "{n} angles: {e:?}"
        );
        assert!(e.to_string().contains(&format!("expected 4 angles (one per section), got {n}")), "{e}");
    }
    assert!(m.state(&[0.0; 4], 0.0).is_ok());
}

/// The tool-and-swab distance to the head's solids, worked by hand on the straight robot with
/// the swab: a head ball of radius 20 at (0, 100, 330) is 100 − 20 − 1 = 79 mm from the shaft
/// (axis x = y = 0, radius 1) and √(100² + 67²) − 30 ≈ 90.4 mm from the tool capsule; a room
/// ball nearer the swab does not count; `beyond` and `enough` clamp.
#[test]
fn tool_distance_to_the_head_only() {
    let mut head = ball("head_ball", "face", [0.0, 100.0, 330.0], 20.0);
    head.rig = planner::geometry::Rig::Head;
    let room = ball("room_ball", "wall", [0.0, 40.0, 330.0], 5.0);
    let m = model(vec![room, head]);
    let s = m.state(&[0.0; 4], 0.0).unwrap();
    let swab = swab();
    let d = m.tool_distance_to(&s, Some(&swab), planner::geometry::Rig::Head, f64::NEG_INFINITY, f64::INFINITY);
    assert!((d - 79.0).abs() < 1e-3, "{d}");
    // Without the swab only the tool capsule counts.
    let d = m.tool_distance_to(&s, None, planner::geometry::Rig::Head, f64::NEG_INFINITY, f64::INFINITY);
    assert!((d - ((100.0f64.powi(2) + 67.0f64.powi(2)).sqrt() - 30.0)).abs() < 1e-3, "{d}");
    assert_eq!(m.tool_distance_to(&s, Some(&swab), planner::geometry::Rig::Head, f64::NEG_INFINITY, 50.0), 50.0);
    assert!(m.tool_distance_to(&s, Some(&swab), planner::geometry::Rig::Head, 100.0, f64::INFINITY) <= 100.0);
    let room = m.tool_distance_to(&s, Some(&swab), planner::geometry::Rig::Room, f64::NEG_INFINITY, f64::INFINITY);
    assert!((room - 34.0).abs() < 1e-3, "{room}");
}

/// The head's solids grown by 4 mm (`AllowedContacts::grown`), worked by hand on the straight
/// robot with the swab: a head ball of radius 20 at (0, 30, 330) is 30 − 20 − 1 = 9 mm from the
/// shaft, so 5 mm to the grown ball (margin 2 kept, 6 with the growth); a room ball 6 mm from
/// the body (at (37, 0, 100), radius 10: 37 − 10 − 21) is not grown; an allowed contact keeps
/// its allowance against the head's wall as it is; grown by 8 mm the ball is a collision.
#[test]
fn grown_head_solids_count_nearer_for_pairs_not_allowed() {
    use planner::geometry::Rig;
    let mut head = ball("head_ball", "face", [0.0, 30.0, 330.0], 20.0);
    head.rig = Rig::Head;
    let mut wall = cuboid("wall", "posterior_wall", at(0.0, 0.0, 412.5 + 5.0), [20.0, 20.0, 5.0]);
    wall.rig = Rig::Head;
    let room = ball("room_ball", "thing", [37.0, 0.0, 100.0], 10.0);
    let m = model(vec![head, wall, room]);
    let s = m.state(&[0.0; 4], 0.0).unwrap();
    let swab = swab();
    let rules = || m.allowed_contacts(2.0, vec![AllowedContact::new(PartId::SwabTip, "posterior_wall", 1.0)]).unwrap();
    let plain = m.clearance(&s, Some(&swab), &rules());
    assert!((plain.obstacle_distance - 6.0).abs() < F32, "the room ball: {}", plain.obstacle_distance);
    assert!((plain.allowed_slack - 0.5).abs() < F32);
    let grown = rules().grown(m.world(), Rig::Head, 4.0).unwrap();
    assert_eq!(grown.growth_of_rig(), Some((Rig::Head, 4.0)));
    let c = m.clearance(&s, Some(&swab), &grown);
    assert!((c.obstacle_distance - 5.0).abs() < F32, "the grown head ball: {}", c.obstacle_distance);
    assert_eq!(
        c.obstacle_closest.as_ref().unwrap().other,
        Other::Obstacle { solid: "head_ball".into(), group: "face".into() }
    );
    assert!((c.allowed_slack - 0.5).abs() < F32, "the allowance is not grown: {}", c.allowed_slack);
    assert!(c.margin_ok && !c.collision && m.keeps_margin(&s, Some(&swab), &grown));
    // Grown by 7.5: 1.5 mm to the grown ball, inside the margin, not a collision.
    let near = rules().grown(m.world(), Rig::Head, 7.5).unwrap();
    let c = m.clearance(&s, Some(&swab), &near);
    assert!((c.obstacle_distance - 1.5).abs() < F32 && !c.margin_ok && !c.collision);
    assert!(!m.keeps_margin(&s, Some(&swab), &near) && !m.in_collision(&s, Some(&swab), &near));
    // Grown by 10: 1 mm into the grown ball.
    let into = rules().grown(m.world(), Rig::Head, 10.0).unwrap();
    let c = m.clearance(&s, Some(&swab), &into);
    assert!((c.obstacle_distance + 1.0).abs() < F32 && c.collision);
    assert!(m.in_collision(&s, Some(&swab), &into));
    // The room grown instead: the room ball, 6 − 3 = 3 mm.
    let room = rules().grown(m.world(), Rig::Room, 3.0).unwrap();
    assert!((m.clearance(&s, Some(&swab), &room).obstacle_distance - 3.0).abs() < F32);
    assert!(rules().grown(m.world(), Rig::Head, f64::NAN).is_err());
    assert!(rules().grown(m.world(), Rig::Head, -1.0).is_err());
}

/// The box mesh of [`box_mesh`] split into regions: `groups[k]` holds triangles 2k and 2k + 1
/// (face k of `box_mesh`: −z, +z, −y, +y, −x, +x), and its inside (group `inside`).
fn box_regions(c: [f64; 3], h: f64, groups: [&str; 6], grown: f64, pose: Isometry3<f64>) -> Vec<Solid> {
    use planner::geometry::ClosedMesh;
    let Shape::TriMesh { vertices, triangles } = box_mesh(c, h, false) else { unreachable!() };
    let mesh = std::sync::Arc::new(ClosedMesh { vertices, triangles });
    let mut names: Vec<&str> = groups.to_vec();
    names.dedup();
    let mut solids: Vec<Solid> = names
        .iter()
        .map(|g| {
            let part = (0..6u32).filter(|&f| groups[f as usize] == *g).flat_map(|f| [2 * f, 2 * f + 1]).collect();
            solid(&format!("box/{g}"), g, pose, Shape::MeshRegion { mesh: mesh.clone(), part, grown })
        })
        .collect();
    solids.push(solid("box/inside", "inside", pose, Shape::MeshInterior { mesh }));
    solids
}

#[test]
fn a_mesh_split_into_regions_keeps_each_region_its_contacts_and_its_error() {
    let s_ = Isometry3::identity();
    // A 20 mm cube whose bottom face (the posterior wall) sits at z = 412.5, the rest tongue:
    // the swab tip (segment to z = 411.5, radius 1.5) presses the wall by 0.5 mm.
    let wall = |z: f64, grown: f64| {
        box_regions(
            [0.0, 0.0, z + 10.0],
            10.0,
            ["posterior_wall", "tongue", "tongue", "tongue", "tongue", "tongue"],
            grown,
            s_,
        )
    };
    let rules = |m: &CollisionModel, allowance: f64| {
        m.allowed_contacts(2.0, vec![AllowedContact::new(PartId::SwabTip, "posterior_wall", allowance)]).unwrap()
    };
    let m = model(wall(412.5, 0.0));
    let s = m.state(&[0.0; 4], 0.0).unwrap();
    let c = m.clearance(&s, Some(&swab()), &rules(&m, 1.0));
    // The nearest pair that counts: the tip's end (0, 0, 411.5) to the side faces' lower edge
    // (±10, ·, 412.5): √(10² + 1²) − 1.5.
    let side = (101f64).sqrt() - 1.5;
    assert!((c.obstacle_distance - side).abs() < F32, "{}", c.obstacle_distance);
    assert_eq!(
        c.obstacle_closest.as_ref().unwrap().other,
        Other::Obstacle { solid: "box/tongue".into(), group: "tongue".into() }
    );
    assert!((c.allowed_slack - 0.5).abs() < F32, "{}", c.allowed_slack);
    assert!(!c.collision && m.keeps_margin(&s, Some(&swab()), &rules(&m, 1.0)));
    // Grown by its error (2 mm): every pair not allowed is 2 mm nearer, the contact is not.
    let m = model(wall(412.5, 2.0));
    let c = m.clearance(&s, Some(&swab()), &rules(&m, 1.0));
    assert!((c.obstacle_distance - (side - 2.0)).abs() < F32, "{}", c.obstacle_distance);
    assert!((c.allowed_slack - 0.5).abs() < F32, "{}", c.allowed_slack);
    // The same press into a tongue face: a collision (the allowance names the wall only).
    let m = model(box_regions(
        [0.0, 0.0, 422.5],
        10.0,
        ["tongue", "posterior_wall", "posterior_wall", "posterior_wall", "posterior_wall", "posterior_wall"],
        0.0,
        s_,
    ));
    let c = m.clearance(&s, Some(&swab()), &rules(&m, 1.0));
    assert!(c.collision && (c.obstacle_distance + 0.5).abs() < F32, "{}", c.obstacle_distance);
    // The tip's segment through the wall (the cube 1.5 mm lower): entered by a depth the
    // surface does not tell, so even a 3 mm allowance (more than the 2 mm it went in) refuses it.
    let m = model(wall(411.0, 0.0));
    let c = m.clearance(&s, Some(&swab()), &rules(&m, 3.0));
    assert!(c.collision && c.allowed_slack < -1.0, "{c:?}");
    assert!(m.in_collision(&s, Some(&swab()), &rules(&m, 3.0)));
    // Wholly inside (a 30 mm cube around the tip, the shaft allowed to cross its faces): the
    // inside makes it a collision, named as such.
    let m = model(box_regions([0.0, 0.0, 403.0], 15.0, ["a", "a", "a", "b", "b", "b"], 0.0, s_));
    let shaft = |g: &str| AllowedContact::new(PartId::SwabShaft, g, 1000.0);
    let r = m.allowed_contacts(1.0, vec![shaft("a"), shaft("b")]).unwrap();
    assert!(m.in_collision(&s, Some(&swab()), &r));
    let c = m.clearance(&s, Some(&swab()), &r);
    let pair = c.obstacle_closest.clone().unwrap();
    assert!(c.obstacle_distance < 0.0 && pair.part == PartId::SwabTip, "{c:?}");
    assert_eq!(pair.other, Other::Obstacle { solid: "box/inside".into(), group: "inside".into() });
}

#[test]
fn a_mesh_head_moves_without_rebuilding_its_regions() {
    use planner::geometry::Rig;
    let groups = ["posterior_wall", "tongue", "tongue", "tongue", "tongue", "tongue"];
    let on_head = |pose: Isometry3<f64>| {
        let mut solids = box_regions([0.0, 0.0, 0.0], 10.0, groups, 0.5, Isometry3::identity());
        for s in &mut solids {
            *s = Solid::on_rig(s.name.clone(), s.group.clone(), Rig::Head, &pose, s.rig_from_shape, s.shape.clone());
        }
        solids
    };
    let here = at(60.0, 0.0, 100.0);
    let there =
        Isometry3::from_parts(Translation3::new(0.0, 45.0, 300.0), UnitQuaternion::from_euler_angles(0.3, -0.2, 0.9));
    let mut moved = model(on_head(here));
    let addresses = moved.world().shape_addresses();
    moved.set_rig_pose(Rig::Head, &there).unwrap();
    assert_eq!(moved.world().shape_addresses(), addresses, "no region rebuilt");
    let built = model(on_head(there));
    let s = moved.state(&[0.3, -0.2, 0.4, 0.1], 0.0).unwrap();
    let none = |m: &CollisionModel| m.allowed_contacts(2.0, vec![]).unwrap();
    let (a, b) = (moved.clearance(&s, Some(&swab()), &none(&moved)), built.clearance(&s, Some(&swab()), &none(&built)));
    assert!(
        (a.obstacle_distance - b.obstacle_distance).abs() < F32,
        "{} vs {}",
        a.obstacle_distance,
        b.obstacle_distance
    );
    // Before the move: 60 − 10 − 21 − 0.5 (the growth) from the straight robot.
    let straight = model(on_head(here));
    let s0 = straight.state(&[0.0; 4], 0.0).unwrap();
    let c = straight.clearance(&s0, None, &none(&straight));
    assert!((c.obstacle_distance - 28.5).abs() < F32, "{}", c.obstacle_distance);
}
