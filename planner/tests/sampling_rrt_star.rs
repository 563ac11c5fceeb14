//! Anytime RRT* on exact test worlds.

#[path = "sampling_world.rs"]
mod world;

use std::time::Duration;

use planner::sampling::{path_length, plan, rrt_star, Algorithm, Goal, Limits, PlanError, Query, RrtStarOptions};
use planner::space::Validity;
use world::*;

fn opts(seed: u64) -> RrtStarOptions {
    RrtStarOptions { seed, ..Default::default() }
}

fn wall_query(iterations: usize) -> Query {
    Query::new(START_2D.to_vec(), GOAL_2D.to_vec()).with_limits(Limits::iterations(iterations))
}

#[test]
fn cost_never_increases_with_more_iterations_and_approaches_the_optimum() {
    let w = wall();
    for seed in [1, 2, 3] {
        let mut last = f64::INFINITY;
        for n in [300, 600, 1200, 2400, 4800] {
            let p = rrt_star(&w.space, &w, &wall_query(n), &opts(seed)).expect("path");
            assert!(w.path_is_valid(&p.path), "seed {seed}, {n}: invalid edge");
            assert!((p.cost - p.length).abs() < 1e-9, "pure length cost");
            assert!((p.length - path_length(&w.space, &p.path)).abs() < 1e-9);
            assert!(p.cost <= last, "seed {seed}: {n} iterations gave {} after {last}", p.cost);
            assert!(p.cost >= WALL_OPTIMUM - 1e-9, "below the optimum?");
            // The history is strictly decreasing and ends at the returned cost.
            assert!(p.improvements.windows(2).all(|h| h[1].1 < h[0].1 && h[1].0 > h[0].0));
            assert_eq!(p.improvements.last().map(|h| h.1), Some(p.cost));
            last = p.cost;
        }
        assert!(last <= WALL_OPTIMUM * 1.03, "seed {seed}: {last} not within 3% of {WALL_OPTIMUM}");
    }
}

#[test]
fn deterministic_per_seed() {
    let w = ball_in_the_way();
    let q = Query::new(START_2D.to_vec(), GOAL_2D.to_vec()).with_limits(Limits::iterations(1500));
    let a = rrt_star(&w.space, &w, &q, &opts(5)).unwrap();
    let b = rrt_star(&w.space, &w, &q, &opts(5)).unwrap();
    assert_eq!(a.path, b.path);
    assert_eq!(a.improvements, b.improvements);
    assert_eq!(a.stats.motion_checks, b.stats.motion_checks);
    let c = rrt_star(&w.space, &w, &q, &opts(6)).unwrap();
    assert_ne!(a.path, c.path);
    let d = plan(&w.space, &w, &q, &Algorithm::RrtStar(opts(5))).unwrap();
    assert_eq!(a.path, d.path);
}

#[test]
fn straight_line_is_optimal_when_free() {
    let w = World::new(square([1.0, 1.0]));
    let p = rrt_star(&w.space, &w, &wall_query(100), &opts(0)).unwrap();
    assert_eq!(p.path.len(), 2);
    assert!((p.cost - 0.8).abs() < 1e-12);
}

#[test]
fn anytime_under_a_time_limit_returns_the_best_so_far() {
    let w = wall();
    let q = Query::new(START_2D.to_vec(), GOAL_2D.to_vec())
        .with_limits(Limits::iterations(usize::MAX).with_time_limit(Duration::from_millis(100)));
    let p = rrt_star(&w.space, &w, &q, &opts(1)).unwrap();
    assert!(p.stats.time_limited);
    assert!(w.path_is_valid(&p.path));
    assert!(p.cost < 1.6);
}

#[test]
fn target_cost_stops_early() {
    let w = wall();
    let o = RrtStarOptions { target_cost: Some(1.6), ..opts(1) };
    let p = rrt_star(&w.space, &w, &wall_query(100_000), &o).unwrap();
    assert!(p.cost <= 1.6);
    assert!(p.stats.iterations < 100_000);
}

#[test]
fn failures_are_typed() {
    let w = sealed_goal();
    let q = Query::new(vec![0.5, 0.5], GOAL_2D.to_vec());
    assert!(matches!(rrt_star(&w.space, &w, &q, &opts(0)), Err(PlanError::StartInvalid { .. })));
    let q = Query::new(START_2D.to_vec(), vec![0.5, 0.5]);
    assert!(matches!(rrt_star(&w.space, &w, &q, &opts(0)), Err(PlanError::GoalInvalid { .. })));
    let q = Query::new(START_2D.to_vec(), SEALED_GOAL.to_vec()).with_limits(Limits::iterations(1500));
    match rrt_star(&w.space, &w, &q, &opts(0)) {
        Err(PlanError::NoPath { iterations: 1500, closest }) => assert!(closest >= 0.15 - 1e-9),
        other => panic!("{other:?}"),
    }
    let q = q.with_limits(Limits::iterations(usize::MAX).with_time_limit(Duration::from_millis(20)));
    assert!(matches!(rrt_star(&w.space, &w, &q, &opts(0)), Err(PlanError::TimeLimit { .. })));
    let o = RrtStarOptions { clearance_weight: -1.0, ..opts(0) };
    assert!(matches!(rrt_star(&w.space, &w, &wall_query(10), &o), Err(PlanError::BadQuery(_))));
}

#[test]
fn goal_set_reaches_the_cheaper_goal() {
    let w = wall();
    // Goal 0 is behind the wall; goal 1 is on the start's side and much closer.
    let goals = Goal::any_of(vec![GOAL_2D.to_vec(), vec![0.1, 0.9]]);
    let q = Query::new(START_2D.to_vec(), goals).with_limits(Limits::iterations(500));
    let p = rrt_star(&w.space, &w, &q, &RrtStarOptions { try_direct: false, ..opts(2) }).unwrap();
    assert_eq!(p.goal_index, 1);
    assert!(w.path_is_valid(&p.path));
}

/// Smallest free radius along a path, sampled finely (for comparison only).
fn min_clearance(w: &World, path: &[Vec<f64>]) -> f64 {
    let mut m = f64::INFINITY;
    for e in path.windows(2) {
        for k in 0..=50 {
            m = m.min(w.free_radius(&w.space.interpolate(&e[0], &e[1], k as f64 / 50.0)));
        }
    }
    m
}

#[test]
fn clearance_term_keeps_the_path_further_from_obstacles() {
    let w = wall();
    let q = wall_query(3000);
    let plain = rrt_star(&w.space, &w, &q, &opts(4)).unwrap();
    let o = RrtStarOptions { clearance_weight: 5.0, clearance_scale: 0.05, ..opts(4) };
    let safe = rrt_star(&w.space, &w, &q, &o).unwrap();
    assert!(w.path_is_valid(&safe.path));
    assert!(safe.cost > safe.length, "the clearance term adds to the cost");
    let (c0, c1) = (min_clearance(&w, &plain.path), min_clearance(&w, &safe.path));
    assert!(c1 > c0, "clearance {c1} with the term vs {c0} without");
}
