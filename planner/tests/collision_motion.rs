//! The certified motion check: a thin plate that a fixed 10 mm step jumps over is caught; a
//! free motion is accepted, and every state along it keeps the margin.

use std::path::Path;

use kinematics::Robot;
use nalgebra::{Isometry3, Vector3};
use planner::collision::{
    AllowedContact, CollisionModel, DisplacementBound, FailureReason, InsertionStage, ModelConfig, MotionChain,
    MotionOptions, Other, PartId, State, Swab, World,
};
use planner::geometry::{Shape, Solid};

fn cruciform() -> Robot {
    kinematics::load_robot(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/robots/cruciform.yaml")).unwrap()
}

fn swab() -> Swab {
    Swab::new(Isometry3::identity(), 150.0, 1.0, 1.5, 20.0).unwrap()
}

/// A 0.5 mm plate (thin along x) at `centre`, in group "plate".
fn plate(centre: Vector3<f64>, half_y: f64, half_z: f64) -> Solid {
    Solid::fixed(
        "plate",
        "plate",
        Isometry3::translation(centre.x, centre.y, centre.z),
        Shape::Cuboid { half_extents: Vector3::new(0.25, half_y, half_z) },
    )
}

/// The straight robot on a stage along x; the swab (z 263..413) is the only part that reaches
/// above z = 300.
fn stage_model(solids: Vec<Solid>) -> CollisionModel {
    let stage = InsertionStage::new(Vector3::x(), -10.0, 110.0).unwrap();
    CollisionModel::new(cruciform(), ModelConfig { stage, ..ModelConfig::default() }, World::new(&solids).unwrap())
        .unwrap()
}

/// What a fixed-step checker would do: test states `step` mm of displacement apart.
fn fixed_step_free(m: &CollisionModel, a: &State, b: &State, swab: &Swab, step: f64) -> bool {
    let rules = m.allowed_contacts(0.0, vec![]).unwrap();
    let d = DisplacementBound::new(m, Some(swab)).between(a, b);
    let n = (d / step).ceil() as usize;
    (0..=n).all(|i| !m.in_collision(&State::lerp(a, b, i as f64 / n as f64), Some(swab), &rules))
}

#[test]
fn thin_plate_is_caught_on_a_stage_motion() {
    // Plate x ∈ [54.75, 55.25]; the swab (radius ≤ 1.5) hits it for stage ∈ (53.25, 56.75).
    let m = stage_model(vec![plate(Vector3::new(55.0, 0.0, 360.0), 20.0, 60.0)]);
    let (a, b) = (m.state(&[0.0; 4], 0.0).unwrap(), m.state(&[0.0; 4], 100.0).unwrap());
    let s = swab();
    assert!(fixed_step_free(&m, &a, &b, &s, 10.0), "the fixed step should jump over the plate");
    for margin in [0.0, 2.0] {
        let rules = m.allowed_contacts(margin, vec![]).unwrap();
        let r = m.check_motion(&a, &b, Some(&s), &rules, &MotionOptions::default());
        assert!(!r.free, "{r:?}");
        let f = r.failure.unwrap();
        assert!(f.state.stage() > 50.0 && f.state.stage() < 60.0, "{}", f.state.stage());
        // With a margin, the first failing state found may be within the margin or inside.
        assert!(f.reason == FailureReason::Collision || (margin > 0.0 && f.reason == FailureReason::Margin));
        let pair = f.pair.unwrap();
        assert!(pair.part.is_swab());
        assert_eq!(pair.other, Other::Obstacle { solid: "plate".into(), group: "plate".into() });
        assert!(r.checks < 50, "{}", r.checks);
    }
}

#[test]
fn thin_plate_is_caught_on_an_angle_motion() {
    let m = CollisionModel::new(cruciform(), ModelConfig::default(), World::empty()).unwrap();
    let s = swab();
    let a = m.state(&[-0.3, 0.0, 0.0, 0.0], 0.0).unwrap();
    let b = m.state(&[0.3, 0.0, 0.0, 0.0], 0.0).unwrap();
    // Put the plate where the swab tip passes between two 10 mm samples.
    let d = DisplacementBound::new(&m, Some(&s)).between(&a, &b);
    let n = (d / 10.0).ceil();
    let t = 0.5 + 0.5 / n;
    let tip = m.capsules(&State::lerp(&a, &b, t), Some(&s)).into_iter().find(|c| c.part == PartId::SwabTip).unwrap();
    let centre = 0.5 * (tip.a.coords + tip.b.coords);
    let m = CollisionModel::new(cruciform(), ModelConfig::default(), World::new(&[plate(centre, 20.0, 10.0)]).unwrap())
        .unwrap();
    assert!(fixed_step_free(&m, &a, &b, &s, 10.0), "the fixed step should jump over the plate");
    let rules = m.allowed_contacts(1.0, vec![]).unwrap();
    let r = m.check_motion(&a, &b, Some(&s), &rules, &MotionOptions::default());
    assert!(!r.free);
    let f = r.failure.unwrap();
    assert!((f.t - t).abs() < 0.5 / n, "{} vs {t}", f.t);
    assert!(f.pair.unwrap().part.is_swab());
}

#[test]
fn free_motions_are_accepted_and_every_state_keeps_the_margin() {
    let m = stage_model(vec![plate(Vector3::new(55.0, 0.0, 360.0), 20.0, 60.0)]);
    let s = swab();
    let rules = m.allowed_contacts(2.0, vec![]).unwrap();
    // Stage 0 → 40 (13.25 mm short of the plate): the start's clearance covers it all.
    let (a, b) = (m.state(&[0.0; 4], 0.0).unwrap(), m.state(&[0.0; 4], 40.0).unwrap());
    let r = m.check_motion(&a, &b, Some(&s), &rules, &MotionOptions::default());
    assert!(r.free && r.failure.is_none() && r.checks == 2, "{r:?}");
    // Stage 51 → 52 ends 1.25 mm from the plate: within the 2 mm margin.
    let r = m.check_motion(
        &m.state(&[0.0; 4], 51.0).unwrap(),
        &m.state(&[0.0; 4], 52.0).unwrap(),
        Some(&s),
        &rules,
        &MotionOptions::default(),
    );
    assert!(!r.free && r.failure.unwrap().reason == FailureReason::Margin);
    // A graze: a plate parallel to the motion, 2.25 mm from the swab all along, 0.25 mm more
    // than the margin. Free, with many checks but finitely many; a small budget is unproven.
    let side = Solid::fixed(
        "side",
        "plate",
        Isometry3::translation(50.0, 1.5 + 2.25 + 0.25, 360.0),
        Shape::Cuboid { half_extents: Vector3::new(60.0, 0.25, 60.0) },
    );
    let g = stage_model(vec![side]);
    let rules_g = g.allowed_contacts(2.0, vec![]).unwrap();
    let (a, b) = (g.state(&[0.0; 4], 0.0).unwrap(), g.state(&[0.0; 4], 50.0).unwrap());
    let r = g.check_motion(&a, &b, Some(&s), &rules_g, &MotionOptions::default());
    assert!(r.free, "{r:?}");
    assert!(r.checks > 50 && r.checks < 1000, "{} checks", r.checks);
    assert!((r.min_clearance - 2.25).abs() < 1e-3, "{}", r.min_clearance);
    for i in 0..=2000 {
        assert!(g.keeps_margin(&State::lerp(&a, &b, i as f64 / 2000.0), Some(&s), &rules_g));
    }
    let r = g.check_motion(&a, &b, Some(&s), &rules_g, &MotionOptions { max_checks: 10 });
    assert!(!r.free, "{r:?}");
    let f = r.failure.expect("a failure");
    assert_eq!(f.reason, FailureReason::Unproven);
    // It names the tightest state checked: its clearance is the least of those checked (here
    // the swab against the plate, 2.25 mm along the whole motion) at its parameter.
    let c = f.clearance.expect("the tightest state's clearance");
    assert!((c.distance - r.min_clearance).abs() < 1e-12 && (c.distance - 2.25).abs() < 1e-3, "{c:?}");
    assert!(f.pair.is_some_and(|p| matches!(p.other, Other::Obstacle { .. })));
    assert_eq!(f.state, State::lerp(&a, &b, f.t));
    // Bending and moving together, away from the plate.
    let a = m.state(&[0.2, -0.3, 0.1, 0.4], 0.0).unwrap();
    let b = m.state(&[-0.4, 0.5, -0.6, -0.2], -10.0).unwrap();
    let m2 = stage_model(vec![plate(Vector3::new(300.0, 0.0, 100.0), 20.0, 60.0)]);
    let r = m2.check_motion(&a, &b, Some(&s), &rules_for(&m2), &MotionOptions::default());
    assert!(r.free, "{r:?}");
    for i in 0..=2000 {
        assert!(m2.keeps_margin(&State::lerp(&a, &b, i as f64 / 2000.0), Some(&s), &rules_for(&m2)));
    }
}

fn rules_for(m: &CollisionModel) -> planner::collision::AllowedContacts {
    m.allowed_contacts(2.0, vec![]).unwrap()
}

#[test]
fn allowed_contact_motion_fails_only_beyond_the_allowance() {
    // A wall above the swab; the tip may press up to 1 mm into it. The stage here moves along
    // z (toward the wall): pressing 0.5 mm is free, 1.5 mm fails with Allowance.
    let wall = Solid::fixed(
        "wall",
        "posterior_wall",
        Isometry3::translation(0.0, 0.0, 420.0),
        Shape::Cuboid { half_extents: Vector3::new(20.0, 20.0, 5.0) },
    );
    let stage = InsertionStage::new(Vector3::z(), -20.0, 20.0).unwrap();
    let m =
        CollisionModel::new(cruciform(), ModelConfig { stage, ..ModelConfig::default() }, World::new(&[wall]).unwrap())
            .unwrap();
    let rules = m.allowed_contacts(2.0, vec![AllowedContact::new(PartId::SwabTip, "posterior_wall", 1.0)]).unwrap();
    let s = swab();
    // Tip end at 413 + stage; wall face at 415.
    let a = m.state(&[0.0; 4], -10.0).unwrap();
    let r = m.check_motion(&a, &m.state(&[0.0; 4], 2.5).unwrap(), Some(&s), &rules, &MotionOptions::default());
    assert!(r.free, "{r:?}");
    let r = m.check_motion(&a, &m.state(&[0.0; 4], 3.5).unwrap(), Some(&s), &rules, &MotionOptions::default());
    assert!(!r.free);
    assert_eq!(r.failure.unwrap().reason, FailureReason::Allowance);
}

#[test]
fn a_chain_of_motions_proves_each_exactly_as_the_check_of_that_motion_alone() {
    // A path on the stage toward the plate (x 54.75; the swab reaches it at stage 53.25), with
    // bending on the way: far (one check covers it), near (midpoints), then into the margin.
    let m = stage_model(vec![plate(Vector3::new(55.0, 0.0, 360.0), 20.0, 60.0)]);
    let s = swab();
    let rules = m.allowed_contacts(2.0, vec![]).unwrap();
    let path: Vec<State> = [
        ([0.0, 0.0, 0.0, 0.0], 0.0),
        ([0.05, -0.02, 0.0, 0.01], 20.0),
        ([0.0, 0.0, 0.01, 0.0], 40.0),
        ([0.0, 0.0, 0.0, 0.0], 48.0),
        ([0.0, 0.0, 0.0, 0.0], 50.5),
        ([0.0, 0.0, 0.0, 0.0], 52.5),
    ]
    .iter()
    .map(|(a, st)| m.state(a, *st).unwrap())
    .collect();
    let mut chain = MotionChain::new(&m, Some(&s), &rules, MotionOptions::default());
    let mut failed = false;
    for w in path.windows(2) {
        let alone = m.check_motion(&w[0], &w[1], Some(&s), &rules, &MotionOptions::default());
        let chained = chain.check(&w[0], &w[1]);
        assert_eq!(chained, alone, "{:?} → {:?}", w[0], w[1]);
        failed |= !alone.free;
    }
    assert!(failed, "the last motion ends within the margin");
    // A motion that does not start where the last one ended is checked from scratch.
    let (a, b) = (m.state(&[0.0; 4], 10.0).unwrap(), m.state(&[0.0; 4], 30.0).unwrap());
    assert_eq!(chain.check(&a, &b), m.check_motion(&a, &b, Some(&s), &rules, &MotionOptions::default()));
}

/// The points of the tool and the swab as the collision model poses them at `state` (the
/// second method): each capsule's segment, its ends and three points between (points fixed to
/// the tip frame).
fn rigid_points(m: &CollisionModel, state: &State, swab: &Swab) -> Vec<nalgebra::Point3<f64>> {
    m.capsules(state, Some(swab))
        .into_iter()
        .filter(|c| matches!(c.part, PartId::Tool | PartId::SwabShaft | PartId::SwabTip))
        .flat_map(|c| (0..=4).map(move |k| c.a + (c.b - c.a) * (f64::from(k) / 4.0)))
        .collect()
}

/// The tool's and the swab's bound (`DisplacementBound::rigid_between`: their chord between
/// the motion's ends and how far their paths can curve) covers how far any of their points
/// moves between any two times of random motions (the model's own posing along the motion),
/// never exceeds the lever arms' bound, and for bends against each other (a stroke's kind of
/// motion) is several times under it.
#[test]
fn the_tool_and_swab_move_no_farther_than_their_bound() {
    use rand::{RngExt, SeedableRng};
    let m = stage_model(vec![]);
    let s = swab();
    let bound = DisplacementBound::new(&m, Some(&s));
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let n = 16;
    for case in 0..300 {
        let a: Vec<f64> = (0..4).map(|_| rng.random_range(-1.3..1.3)).collect();
        let span = if case % 2 == 0 { 0.05 } else { 0.4 };
        let b: Vec<f64> = a.iter().map(|x| (x + rng.random_range(-span..span)).clamp(-1.48, 1.48)).collect();
        let (from, to) =
            (m.state(&a, rng.random_range(-10.0..50.0)).unwrap(), m.state(&b, rng.random_range(0.0..50.0)).unwrap());
        let rigid = bound.rigid_between(&m, &from, &to);
        assert!(rigid <= bound.between(&from, &to) + 1e-12, "case {case}");
        let points: Vec<_> =
            (0..=n).map(|k| rigid_points(&m, &State::lerp(&from, &to, f64::from(k) / f64::from(n)), &s)).collect();
        for i in 0..=n as usize {
            for j in i + 1..=n as usize {
                let share = (j - i) as f64 / f64::from(n);
                let moved = points[i].iter().zip(&points[j]).map(|(p, q)| (q - p).norm()).fold(0.0, f64::max);
                assert!(
                    moved <= share * rigid + 1e-9,
                    "case {case}: {moved} mm over {share} of a motion bounded by {rigid}"
                );
            }
        }
    }
    // Sections 1 and 3 bend in one plane (2 and 4 in the other).
    let (a, b) = (m.state(&[0.1, 0.0, -0.1, 0.0], 20.0).unwrap(), m.state(&[0.12, 0.0, -0.12, 0.0], 20.0).unwrap());
    let (rigid, arms) = (bound.rigid_between(&m, &a, &b), bound.between(&a, &b));
    assert!(3.0 * rigid < arms, "opposed bends: {rigid} mm against the lever arms' {arms} mm");
}
