//! Self-collision between non-adjacent links (see `planner::collision::parts`).
//!
//! The cruciform robot cannot touch itself within its ±85° limits: a random search with local
//! refinement over the box of limits (200,000 samples) found the smallest body self-distance
//! 11.15 mm (connector 2 against section 4, at about (20°, −68°, 85°, 85°)), and 25.7 mm for the
//! tool and a 150 mm swab along the tool axis against links 1-3. Sections 1/3 and 2/4 bend in
//! perpendicular planes, so at most 170° of turn is available in any one plane, not enough to
//! fold back onto the proximal links. The collision cases are therefore tested on a planar
//! robot built inline with 170° limits, which can curl into a loop.

use std::path::Path;

use kinematics::{Cable, Robot, Section};
use nalgebra::Isometry3;
use planner::collision::{CollisionModel, ModelConfig, Other, Swab, World};

fn cruciform() -> Robot {
    kinematics::load_robot(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/robots/cruciform.yaml")).unwrap()
}

/// Four sections all bending in the x-z plane, limits 170°, otherwise the cruciform's sizes.
fn planar_robot() -> Robot {
    let sections = (0..4)
        .map(|i| Section {
            arc_length: 50.0,
            connector: if i % 2 == 0 { 10.0 } else { 14.0 },
            plane: 0.0,
            limit: 170f64.to_radians(),
            spans: 1,
            sheet_thickness: 0.3,
            sheet_width: 16.0,
            body_radius: 21.0,
        })
        .collect();
    let cables =
        (0..4).map(|i| Cable { name: format!("c{i}"), section: i, angle: 0.0, radius: 15.0, drive: None }).collect();
    Robot::new("planar", sections, cables, Some(Isometry3::translation(0.0, 0.0, 15.0))).unwrap()
}

#[test]
fn straight_robot_does_not_collide_with_itself() {
    // Adjacent sections' capsules overlap across the connectors, but they are never checked.
    let m = CollisionModel::new(cruciform(), ModelConfig::default(), World::empty()).unwrap();
    let rules = m.allowed_contacts(2.0, vec![]).unwrap();
    let s = m.state(&[0.0; 4], 0.0).unwrap();
    assert!(!m.in_collision(&s, None, &rules));
    let c = m.clearance(&s, None, &rules);
    // Links 2 and 4: 60 mm apart along the axis (link 3), less two 21 mm caps.
    assert!((c.self_distance - 18.0).abs() < 1e-3, "{}", c.self_distance);
    assert!(c.margin_ok);
}

#[test]
fn cruciform_closest_self_approach_keeps_clear() {
    let m = CollisionModel::new(cruciform(), ModelConfig::default(), World::empty()).unwrap();
    let rules = m.allowed_contacts(2.0, vec![]).unwrap();
    let a = [19.98f64, -67.60, 85.0, 85.0].map(f64::to_radians);
    let s = m.state(&a, 0.0).unwrap();
    let swab = Swab::new(Isometry3::identity(), 150.0, 1.0, 1.5, 20.0).unwrap();
    let c = m.clearance(&s, Some(&swab), &rules);
    assert!(c.self_distance > 10.0 && c.self_distance < 12.0, "{}", c.self_distance);
    assert!(!m.in_collision(&s, Some(&swab), &rules));
}

#[test]
fn curled_planar_robot_collides_with_itself() {
    let m = CollisionModel::new(planar_robot(), ModelConfig::default(), World::empty()).unwrap();
    let rules = m.allowed_contacts(2.0, vec![]).unwrap();
    // Straight: free.
    let s = m.state(&[0.0; 4], 0.0).unwrap();
    assert!(!m.in_collision(&s, None, &rules));
    // 4 × 90° = a full turn: the distal end comes back onto the base link. By hand: each
    // link is a quarter arc (R = 31.8 mm) plus 10-14 mm straight, so the loop closes about
    // 50 mm short of its start, less than two 21 mm body radii apart from link 1.
    let curl = m.state(&[90f64.to_radians(); 4], 0.0).unwrap();
    assert!(m.in_collision(&curl, None, &rules));
    let c = m.clearance(&curl, None, &rules);
    assert!(c.collision && c.self_distance < 0.0, "{c:?}");
    let pair = c.self_closest.clone().unwrap();
    let Other::Part(other) = pair.other else { panic!("{pair:?}") };
    assert!(pair.part.link(4).abs_diff(other.link(4)) >= 2, "{pair:?}");
    // One section folded by 170°: links 1 and 3 lie side by side (the fold's legs are about
    // 2R = 34 mm apart, less than 2 × 21 mm).
    let fold = m.state(&[0.0, 170f64.to_radians(), 0.0, 0.0], 0.0).unwrap();
    let c = m.clearance(&fold, None, &rules);
    assert!(c.collision, "{c:?}");
    let pair = c.self_closest.unwrap();
    let Other::Part(other) = pair.other else { panic!() };
    assert_eq!((pair.part.link(4), other.link(4)), (1, 3), "{pair:?}");
}

#[test]
fn swab_grasped_backwards_hits_the_robot() {
    // A swab pointing back along the robot (rotated 180° about x) runs beside links 3 and
    // lower: a self-collision of the swab, not of the body.
    let m = CollisionModel::new(cruciform(), ModelConfig::default(), World::empty()).unwrap();
    let rules = m.allowed_contacts(2.0, vec![]).unwrap();
    let back = Isometry3::from_parts(
        nalgebra::Translation3::new(0.0, 12.0, 0.0),
        nalgebra::UnitQuaternion::from_euler_angles(std::f64::consts::PI, 0.0, 0.0),
    );
    let swab = Swab::new(back, 150.0, 1.0, 1.5, 20.0).unwrap();
    let s = m.state(&[0.0; 4], 0.0).unwrap();
    assert!(m.in_collision(&s, Some(&swab), &rules));
    let c = m.clearance(&s, Some(&swab), &rules);
    let pair = c.self_closest.unwrap();
    let Other::Part(other) = pair.other else { panic!("{pair:?}") };
    assert!(other.is_swab() && pair.part.link(4) <= 3, "{pair:?}");
    assert!(!m.in_collision(&s, None, &rules));
}
