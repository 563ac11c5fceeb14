//! RRT-Connect on exact test worlds.

#[path = "sampling_world.rs"]
mod world;

use std::time::Duration;

use planner::sampling::{path_length, plan, rrt_connect, Algorithm, Goal, Limits, PlanError, Query, RrtConnectOptions};
use planner::space::Validity;
use world::*;

fn opts(seed: u64) -> RrtConnectOptions {
    RrtConnectOptions { seed, ..Default::default() }
}

#[test]
fn finds_a_path_around_a_ball_with_every_edge_exactly_valid() {
    let w = ball_in_the_way();
    let q = Query::new(START_2D.to_vec(), GOAL_2D.to_vec()).with_limits(Limits::iterations(5000));
    // The straight segment is blocked, so the trees must grow.
    assert!(!w.motion_is_valid(&START_2D, &GOAL_2D));
    for seed in 0..20 {
        let p = rrt_connect(&w.space, &w, &q, &opts(seed)).expect("path");
        assert_eq!(p.path.first().map(Vec::as_slice), Some(&START_2D[..]));
        assert_eq!(p.path.last().map(Vec::as_slice), Some(&GOAL_2D[..]));
        assert!(p.path.len() >= 3, "seed {seed}: must go around");
        assert!(w.path_is_valid(&p.path), "seed {seed}: an edge fails the exact test");
        assert_eq!(p.goal_index, 0);
        assert!((p.length - path_length(&w.space, &p.path)).abs() < 1e-12);
        assert!(p.stats.motion_checks > 0 && p.stats.nodes >= p.path.len());
    }
}

#[test]
fn straight_line_when_free() {
    let w = World::new(square([1.0, 1.0]));
    let q = Query::new(START_2D.to_vec(), GOAL_2D.to_vec());
    let p = rrt_connect(&w.space, &w, &q, &opts(0)).unwrap();
    assert_eq!(p.path, vec![START_2D.to_vec(), GOAL_2D.to_vec()]);
    assert_eq!(p.stats.motion_checks, 1);
    // Without the direct attempt the trees still find a valid path.
    let o = RrtConnectOptions { try_direct: false, ..opts(0) };
    let p = rrt_connect(&w.space, &w, &q, &o).unwrap();
    assert!(w.path_is_valid(&p.path));
}

#[test]
fn same_seed_same_path_different_seeds_differ() {
    for w in [ball_in_the_way(), robot_like()] {
        let (s, g) = if w.space.dim() == 2 {
            (START_2D.to_vec(), GOAL_2D.to_vec())
        } else {
            (PARK_4D.to_vec(), MOUTH_4D.to_vec())
        };
        let q = Query::new(s, g).with_limits(Limits::iterations(20_000));
        let a = rrt_connect(&w.space, &w, &q, &opts(7)).unwrap();
        let b = rrt_connect(&w.space, &w, &q, &opts(7)).unwrap();
        // Bit for bit, including the statistics that count work.
        assert_eq!(a.path, b.path);
        assert_eq!(a.stats.iterations, b.stats.iterations);
        assert_eq!(a.stats.motion_checks, b.stats.motion_checks);
        let distinct: std::collections::BTreeSet<String> =
            (0..6).map(|s| format!("{:?}", rrt_connect(&w.space, &w, &q, &opts(s)).unwrap().path)).collect();
        assert!(distinct.len() >= 4, "different seeds should usually give different paths");
    }
}

#[test]
fn a_time_limit_does_not_change_the_path() {
    let w = robot_like();
    let q = Query::new(PARK_4D.to_vec(), MOUTH_4D.to_vec()).with_limits(Limits::iterations(20_000));
    let a = rrt_connect(&w.space, &w, &q, &opts(3)).unwrap();
    let q2 = q.clone().with_limits(Limits::iterations(20_000).with_time_limit(Duration::from_secs(60)));
    let b = rrt_connect(&w.space, &w, &q2, &opts(3)).unwrap();
    assert_eq!(a.path, b.path);
    assert!(w.path_is_valid(&a.path));
}

#[test]
fn invalid_start_and_goal_are_reported() {
    let w = ball_in_the_way();
    let inside = vec![0.5, 0.5];
    let q = Query::new(inside.clone(), GOAL_2D.to_vec());
    assert!(matches!(rrt_connect(&w.space, &w, &q, &opts(0)), Err(PlanError::StartInvalid { .. })));
    let q = Query::new(START_2D.to_vec(), inside.clone());
    assert!(matches!(rrt_connect(&w.space, &w, &q, &opts(0)), Err(PlanError::GoalInvalid { .. })));
    // Out of bounds counts as invalid, with a reason.
    let q = Query::new(vec![-0.1, 0.5], GOAL_2D.to_vec());
    match rrt_connect(&w.space, &w, &q, &opts(0)) {
        Err(PlanError::StartInvalid { reason: Some(r) }) => assert!(r.contains("bounds")),
        other => panic!("{other:?}"),
    }
    // The caller can attach the colliding parts.
    let e = PlanError::StartInvalid { reason: None }.with_reason("section2 / lower teeth");
    assert_eq!(e.to_string(), "the start configuration is invalid: section2 / lower teeth");
    // Shape errors.
    let q = Query::new(vec![0.1], GOAL_2D.to_vec());
    assert!(matches!(rrt_connect(&w.space, &w, &q, &opts(0)), Err(PlanError::BadQuery(_))));
    let q = Query::new(START_2D.to_vec(), Goal::any_of(vec![]));
    assert!(matches!(rrt_connect(&w.space, &w, &q, &opts(0)), Err(PlanError::BadQuery(_))));
    let o = RrtConnectOptions { step: Some(0.0), ..opts(0) };
    let q = Query::new(START_2D.to_vec(), GOAL_2D.to_vec());
    assert!(matches!(rrt_connect(&w.space, &w, &q, &o), Err(PlanError::BadQuery(_))));
}

#[test]
fn sealed_goal_fails_with_no_path_within_the_limit() {
    let w = sealed_goal();
    assert!(w.is_valid(&SEALED_GOAL));
    let q = Query::new(START_2D.to_vec(), SEALED_GOAL.to_vec()).with_limits(Limits::iterations(3000));
    match rrt_connect(&w.space, &w, &q, &opts(1)) {
        Err(PlanError::NoPath { iterations, closest }) => {
            assert_eq!(iterations, 3000);
            // Nothing outside the shell [0.65, 0.95]² is closer to the goal than its outer
            // boundary: 0.15 in y (weight 1) or 0.15 in x (weight 2).
            assert!(closest >= 0.15 - 1e-9, "closest {closest}");
            assert!(closest < 0.5, "closest {closest}: should have come near the shell");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn time_limit_is_reported() {
    let w = sealed_goal();
    let q = Query::new(START_2D.to_vec(), SEALED_GOAL.to_vec())
        .with_limits(Limits::iterations(usize::MAX).with_time_limit(Duration::from_millis(30)));
    let t = std::time::Instant::now();
    match rrt_connect(&w.space, &w, &q, &opts(1)) {
        Err(PlanError::TimeLimit { iterations, closest }) => {
            assert!(iterations > 0);
            assert!(closest.is_finite());
        }
        other => panic!("{other:?}"),
    }
    assert!(t.elapsed() < Duration::from_secs(2));
}

#[test]
fn goal_set_connects_to_a_reachable_goal() {
    let w = sealed_goal();
    // Goal 0 is sealed off, goal 1 is in collision, goal 2 is reachable.
    let goals = Goal::any_of(vec![SEALED_GOAL.to_vec(), vec![0.5, 0.5], vec![0.9, 0.2]]);
    let q = Query::new(START_2D.to_vec(), goals).with_limits(Limits::iterations(5000));
    for seed in 0..5 {
        let p = rrt_connect(&w.space, &w, &q, &opts(seed)).unwrap();
        assert_eq!(p.goal_index, 2);
        assert_eq!(p.path.last().unwrap(), &vec![0.9, 0.2]);
        assert!(w.path_is_valid(&p.path));
    }
    // All goals invalid: GoalInvalid.
    let q = Query::new(START_2D.to_vec(), Goal::any_of(vec![vec![0.5, 0.5], vec![0.5, 0.4]]));
    assert!(matches!(rrt_connect(&w.space, &w, &q, &opts(0)), Err(PlanError::GoalInvalid { .. })));
}

#[test]
fn fixed_steps_work_too_and_clearance_steps_check_less() {
    let w = robot_like();
    let q = Query::new(PARK_4D.to_vec(), MOUTH_4D.to_vec()).with_limits(Limits::iterations(50_000));
    let (mut fixed, mut aware) = (0, 0);
    for seed in 0..10 {
        let o = RrtConnectOptions { clearance_step: false, step: Some(10.0), ..opts(seed) };
        let a = rrt_connect(&w.space, &w, &q, &o).unwrap();
        assert!(w.path_is_valid(&a.path));
        fixed += a.stats.motion_checks;
        let o = RrtConnectOptions { clearance_step: true, step: Some(10.0), ..opts(seed) };
        let b = rrt_connect(&w.space, &w, &q, &o).unwrap();
        assert!(w.path_is_valid(&b.path));
        aware += b.stats.motion_checks;
    }
    assert!(aware < fixed, "clearance-aware {aware} vs fixed {fixed} motion checks");
}

#[test]
fn plan_defaults_to_rrt_connect() {
    let w = robot_like();
    let q = Query::new(PARK_4D.to_vec(), MOUTH_4D.to_vec());
    let a = plan(&w.space, &w, &q, &Algorithm::default()).unwrap();
    let b = rrt_connect(&w.space, &w, &q, &RrtConnectOptions::default()).unwrap();
    assert_eq!(a.path, b.path);
    // Works through a trait object too.
    let dynw: &dyn Validity = &w;
    let c = rrt_connect(&w.space, dynw, &q, &RrtConnectOptions::default()).unwrap();
    assert_eq!(a.path, c.path);
}

/// The test world's exact checks agree with dense sampling, and its free radius is honest.
#[test]
fn the_test_world_is_exact() {
    use planner::sampling::rng::PlannerRng;
    let w = robot_like();
    let mut rng = PlannerRng::new(99);
    let (mut a, mut b) = (vec![0.0; 4], vec![0.0; 4]);
    let mut blocked = 0;
    for _ in 0..2000 {
        rng.sample_into(&w.space, &mut a);
        rng.sample_into(&w.space, &mut b);
        let sampled_free = (0..=400).all(|k| w.is_valid(&w.space.interpolate(&a, &b, k as f64 / 400.0)));
        let exact = w.motion_is_valid(&a, &b);
        // Sampling can miss a thin crossing, never invent one.
        if !sampled_free {
            assert!(!exact);
            blocked += 1;
        }
        if w.is_valid(&a) {
            let r = w.free_radius(&a);
            // A point at distance just under r (moved along one axis) is still valid.
            let i = rng.below(4);
            let mut c = a.clone();
            c[i] = (c[i] + 0.999 * r / w.space.weights[i]).min(w.space.upper[i]);
            assert!(w.space.distance(&a, &c) < r || r == 0.0);
            if r.is_finite() {
                assert!(w.is_valid(&c));
            }
        }
    }
    assert!(blocked > 100);
}
