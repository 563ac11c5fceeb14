//! Lazy PRM on exact test worlds: reuse, save/load, re-checking against a changed world.

#[path = "sampling_world.rs"]
mod world;

use planner::sampling::prm::Status;
use planner::sampling::{Goal, LazyPrm, Limits, PlanError, PrmOptions, Query, RoadmapError};
use world::*;

fn roadmap(w: &World, seed: u64, nodes: usize) -> LazyPrm {
    let mut prm = LazyPrm::new(w.space.clone(), PrmOptions { seed, ..Default::default() });
    prm.grow(nodes);
    prm
}

fn q2(start: [f64; 2], goal: [f64; 2]) -> Query {
    Query::new(start.to_vec(), goal.to_vec()).with_limits(Limits::iterations(500))
}

#[test]
fn finds_exactly_valid_paths() {
    let w = ball_in_the_way();
    let mut prm = roadmap(&w, 1, 300);
    prm.set_world("ball");
    let p = prm.query(&w, &q2(START_2D, GOAL_2D)).expect("path");
    assert_eq!(p.path.first().unwrap(), &START_2D.to_vec());
    assert_eq!(p.path.last().unwrap(), &GOAL_2D.to_vec());
    assert!(w.path_is_valid(&p.path));
    // Lazy: far fewer edges checked than exist.
    let (unknown, valid, invalid) = prm.edge_status_counts();
    assert!(unknown > 10 * (valid + invalid), "{unknown} unknown, {valid} valid, {invalid} invalid");

    let r = robot_like();
    let mut prm = roadmap(&r, 2, 500);
    let q = Query::new(PARK_4D.to_vec(), MOUTH_4D.to_vec()).with_limits(Limits::iterations(2000));
    let p = prm.query(&r, &q).expect("4-D path");
    assert!(r.path_is_valid(&p.path));
}

#[test]
fn an_empty_roadmap_grows_on_demand() {
    let w = ball_in_the_way();
    let mut prm = LazyPrm::new(w.space.clone(), PrmOptions { batch: 50, ..Default::default() });
    let p = prm.query(&w, &q2(START_2D, GOAL_2D)).expect("path");
    assert!(w.path_is_valid(&p.path));
    assert!(prm.node_count() >= 52);
}

#[test]
fn second_query_reuses_the_checks() {
    let w = ball_in_the_way();
    let mut prm = roadmap(&w, 3, 400);
    let first = prm.query(&w, &q2(START_2D, GOAL_2D)).unwrap();
    assert!(first.stats.motion_checks > 0);
    // The same query again: every edge it needs is cached.
    let again = prm.query(&w, &q2(START_2D, GOAL_2D)).unwrap();
    assert_eq!(again.path, first.path);
    assert_eq!(again.stats.motion_checks, 0);
    // A nearby query mostly runs over checked edges.
    let near = prm.query(&w, &q2([0.12, 0.45], [0.88, 0.52])).unwrap();
    assert!(w.path_is_valid(&near.path));
    assert!(
        near.stats.motion_checks < first.stats.motion_checks,
        "{} vs {}",
        near.stats.motion_checks,
        first.stats.motion_checks
    );
}

#[test]
fn deterministic_per_seed() {
    let w = ball_in_the_way();
    let run = |seed| {
        let mut prm = roadmap(&w, seed, 200);
        let a = prm.query(&w, &q2(START_2D, GOAL_2D)).unwrap();
        let b = prm.query(&w, &q2([0.2, 0.9], [0.8, 0.1])).unwrap();
        (a.path, b.path, a.stats.motion_checks, b.stats.motion_checks)
    };
    assert_eq!(run(4), run(4));
    assert_ne!(run(4).0, run(5).0);
}

#[test]
fn save_and_load_give_the_same_answers() {
    let w = ball_in_the_way();
    let mut prm = roadmap(&w, 6, 300);
    prm.set_world("ball");
    let first = prm.query(&w, &q2(START_2D, GOAL_2D)).unwrap();
    let mut bytes = Vec::new();
    prm.save(&mut bytes).unwrap();
    let mut loaded = LazyPrm::load(bytes.as_slice(), &w.space, "ball").unwrap();
    assert_eq!(loaded.node_count(), prm.node_count());
    assert_eq!(loaded.edge_status_counts(), prm.edge_status_counts());
    // Same world: the cache survives, so the saved query needs no motion check.
    let again = loaded.query(&w, &q2(START_2D, GOAL_2D)).unwrap();
    assert_eq!(again.path, first.path);
    assert_eq!(again.stats.motion_checks, 0);
    // New queries, including one that grows the roadmap (which continues the saved random
    // stream), give identical answers and work on the original and the loaded copy.
    for q in [
        q2([0.2, 0.9], [0.8, 0.1]),
        q2([0.05, 0.05], [0.95, 0.95]),
        Query::new(vec![0.05, 0.5], Goal::any_of(vec![vec![0.95, 0.05], vec![0.95, 0.5]]))
            .with_limits(Limits::iterations(50)),
    ] {
        let a = prm.query(&w, &q).unwrap();
        let b = loaded.query(&w, &q).unwrap();
        assert_eq!(a.path, b.path);
        assert_eq!(a.goal_index, b.goal_index);
        assert_eq!((a.stats.motion_checks, a.stats.validity_checks), (b.stats.motion_checks, b.stats.validity_checks));
    }
    let mut grow_a = prm.clone();
    grow_a.grow(50);
    loaded.grow(50);
    let (mut sa, mut sb) = (Vec::new(), Vec::new());
    grow_a.save(&mut sa).unwrap();
    loaded.save(&mut sb).unwrap();
    assert_eq!(sa, sb, "a loaded roadmap continues the same random stream");

    // Through a file too.
    let path = std::env::temp_dir().join(format!("swabplan_sampling_prm_{}.json", std::process::id()));
    prm.save_file(&path).unwrap();
    let from_file = LazyPrm::load_file(&path, &w.space, "ball").unwrap();
    let _ = std::fs::remove_file(&path);
    let mut s = Vec::new();
    from_file.save(&mut s).unwrap();
    let mut s0 = Vec::new();
    prm.save(&mut s0).unwrap();
    assert_eq!(s, s0);
}

#[test]
fn loading_against_a_changed_world_rechecks_lazily() {
    // Patient 1: only the ball. Plan, and save the roadmap with its checks.
    let w1 = ball_in_the_way();
    let mut prm = roadmap(&w1, 7, 400);
    prm.set_world("patient-1");
    let p1 = prm.query(&w1, &q2(START_2D, GOAL_2D)).unwrap();
    let mut bytes = Vec::new();
    prm.save(&mut bytes).unwrap();

    // Patient 2: a box across the middle of the old path's route.
    let mid = &p1.path[p1.path.len() / 2];
    let (lo, hi) = ([mid[0] - 0.08, mid[1] - 0.08], [mid[0] + 0.08, mid[1] + 0.08]);
    let w2 = ball_in_the_way().with_box(&lo, &hi);
    assert!(!w2.path_is_valid(&p1.path), "the old path must now be blocked");

    // Loaded against another world: nothing cached is trusted.
    let mut fresh = LazyPrm::load(bytes.as_slice(), &w2.space, "patient-2").unwrap();
    assert_eq!(fresh.world(), Some("patient-2"));
    let (unknown, valid, invalid) = fresh.edge_status_counts();
    assert_eq!((valid, invalid), (0, 0));
    assert_eq!(unknown, fresh.edge_count());
    assert!((0..fresh.node_count()).all(|i| fresh.node_status(i) == Some(Status::Unknown)));
    let p2 = fresh.query(&w2, &q2(START_2D, GOAL_2D)).expect("a path around the new box");
    assert!(w2.path_is_valid(&p2.path));
    assert_ne!(p2.path, p1.path);

    // Why the invalidation matters: trusting the old cache returns the blocked path.
    let mut stale = LazyPrm::load(bytes.as_slice(), &w2.space, "patient-1").unwrap();
    let p_stale = stale.query(&w2, &q2(START_2D, GOAL_2D)).unwrap();
    assert_eq!(p_stale.path, p1.path);
    // set_world on a live roadmap does the same as loading against another key.
    stale.set_world("patient-2");
    let p3 = stale.query(&w2, &q2(START_2D, GOAL_2D)).unwrap();
    assert!(w2.path_is_valid(&p3.path));
}

#[test]
fn failures_are_typed() {
    let w = sealed_goal();
    let mut prm = roadmap(&w, 8, 200);
    assert!(matches!(prm.query(&w, &q2([0.5, 0.5], GOAL_2D)), Err(PlanError::StartInvalid { .. })));
    assert!(matches!(prm.query(&w, &q2(START_2D, [0.5, 0.5])), Err(PlanError::GoalInvalid { .. })));
    let q = Query::new(START_2D.to_vec(), SEALED_GOAL.to_vec()).with_limits(Limits::iterations(40));
    match prm.query(&w, &q) {
        Err(PlanError::NoPath { iterations: 40, closest }) => assert!(closest >= 0.15 - 1e-9 && closest.is_finite()),
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        prm.query(&w, &Query::new(vec![0.1, 0.2, 0.3], vec![0.1, 0.2, 0.3])),
        Err(PlanError::BadQuery(_))
    ));
    // Checks found invalid are remembered: repeating the failing query checks less.
    let before = prm.edge_status_counts();
    let again = Query::new(START_2D.to_vec(), SEALED_GOAL.to_vec()).with_limits(Limits::iterations(1));
    assert!(matches!(prm.query(&w, &again), Err(PlanError::NoPath { .. })));
    assert!(prm.edge_status_counts().2 >= before.2);
}

#[test]
fn bad_files_are_rejected() {
    let w = ball_in_the_way();
    assert!(matches!(LazyPrm::load(&b"not json"[..], &w.space, "x"), Err(RoadmapError::Json(_))));
    let prm = roadmap(&w, 9, 20);
    let mut bytes = Vec::new();
    prm.save(&mut bytes).unwrap();
    let r = robot_like();
    assert!(matches!(
        LazyPrm::load(bytes.as_slice(), &r.space, "x"),
        Err(RoadmapError::DimensionMismatch { file: 2, space: 4 })
    ));
    let text = String::from_utf8(bytes).unwrap().replace("swabplan-roadmap", "something-else");
    assert!(matches!(
        LazyPrm::load(text.as_bytes(), &w.space, "x"),
        Err(RoadmapError::Format { format, version: 1 }) if format == "something-else"
    ));
    // Another space of the same dimension: loads, with every check forgotten.
    let mut bytes = Vec::new();
    let mut prm = roadmap(&w, 9, 50);
    prm.set_world("x");
    prm.query(&w, &q2(START_2D, GOAL_2D)).unwrap();
    prm.save(&mut bytes).unwrap();
    let other = square([1.0, 1.0]);
    let loaded = LazyPrm::load(bytes.as_slice(), &other, "x").unwrap();
    assert_eq!(loaded.edge_status_counts().0, loaded.edge_count());
}
