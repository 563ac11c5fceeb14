//! The hard benchmark set (issue 15): the queries of scenes/bench/hard-queries.yaml on
//! scenes/bench/cluttered-clinic.yaml, read by the `bench` command's own queries reader.
//! What makes the set "hard" is checked here, against the thresholds the issue states, not
//! against anything the planner computes for itself:
//! - at least 20 queries, at least 6 of them with a tool or swab-tip pose as the goal, every one
//!   expected `solved`;
//! - for every query the straight motion from its start to each of its goal configurations (the
//!   candidates the pipeline hands the planner, which RRT-Connect tries straight first) fails
//!   the certified motion check (`CollisionValidity::check_motion`, the world `plan_motion`
//!   builds: the swab held or not, the scene's margin for every pair);
//! - RRT-Connect, through the whole pipeline (`plan_motion`), solves it and needs a median of at
//!   least 50 expansions (`PlanStats::iterations`) over seeds 0..19 (the ignored test; the fast
//!   one runs seeds 0..2 and only asks for a search and a solution).
//!
//! `cargo test --test bench_hard_set -- --ignored --nocapture` prints the per-query
//! table (straight-motion result, expansions median, min and max).

// The reader is the binary's; this test uses only `load` and the query type.
#[allow(dead_code)]
#[path = "../src/commands/bench/queries.rs"]
mod queries;

use std::path::PathBuf;

use planner::pipeline::{
    plan_motion, resolve_goal, resolve_start, GoalSettings, GoalSpec, MotionPlan, MotionRequest, PlannerChoice,
};
use planner::validity::CollisionValidity;
use planner::{Scene, SceneCollision};
use queries::{BenchQuery, Expect};

const SCENE: &str = "scenes/bench/cluttered-clinic.yaml";
const QUERIES: &str = "scenes/bench/hard-queries.yaml";
/// The thresholds.
const MIN_QUERIES: usize = 20;
const MIN_POSE_GOALS: usize = 6;
const MIN_EXPANSIONS_MEDIAN: usize = 50;
/// The `bench` command's default iteration limit.
const ITERATIONS: usize = 10_000;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

struct HardSet {
    scene: Scene,
    collision: SceneCollision,
    queries: Vec<BenchQuery>,
}

fn load() -> HardSet {
    let scene = planner::load_scene(root().join(SCENE)).unwrap_or_else(|e| panic!("{SCENE}: {e}"));
    let collision = SceneCollision::new(&scene).unwrap_or_else(|e| panic!("{SCENE}: collision model: {e}"));
    let queries = queries::load(&root().join(QUERIES)).unwrap_or_else(|e| panic!("{e}"));
    HardSet { scene, collision, queries }
}

/// Whether the straight motion from the query's start to each goal candidate is proven free;
/// `Err` when the start or the goal does not resolve (a broken query).
fn straight_motions(set: &HardSet, q: &BenchQuery) -> Result<Vec<bool>, String> {
    let world = CollisionValidity::new(
        &set.collision.model,
        set.collision.held(q.attached),
        &set.collision.touch_nothing,
        set.scene.stage.is_some(),
    );
    let start = resolve_start(&set.scene, &world, &q.start).map_err(|e| format!("start: {e}"))?;
    let goals = resolve_goal(&set.scene, &world, &q.goal, &start, &GoalSettings::default())
        .map_err(|e| format!("goal: {e}"))?;
    goals
        .iter()
        .map(|g| {
            world.check_motion(&start, g).map(|c| c.free).ok_or_else(|| "a configuration outside the limits".into())
        })
        .collect()
}

/// One RRT-Connect run of the whole pipeline, as `bench` makes it.
fn rrt_connect(set: &HardSet, q: &BenchQuery, seed: u64) -> Result<MotionPlan, String> {
    let mut r = MotionRequest::new(q.start.clone(), q.goal.clone());
    r.attached = q.attached;
    r.planner = PlannerChoice::RrtConnect;
    r.seed = seed;
    r.iterations = ITERATIONS;
    plan_motion(&set.scene, &set.collision, &r).map_err(|e| format!("seed {seed}: {} ({e})", e.kind()))
}

/// The lower median (nearest rank), as `bench` reports it.
fn median(mut v: Vec<usize>) -> usize {
    v.sort_unstable();
    v[v.len().div_ceil(2) - 1]
}

#[test]
fn the_hard_set_loads_and_no_query_is_a_straight_motion() {
    let set = load();
    assert!(set.queries.len() >= MIN_QUERIES, "{} queries, at least {MIN_QUERIES} wanted", set.queries.len());
    let poses = set.queries.iter().filter(|q| !matches!(q.goal, GoalSpec::Config(_))).count();
    assert!(poses >= MIN_POSE_GOALS, "{poses} tool or swab-tip goals, at least {MIN_POSE_GOALS} wanted");
    let mut problems = Vec::new();
    for q in &set.queries {
        if q.expect != Some(Expect::Solved) {
            problems.push(format!("{}: expected `solved`", q.name));
        }
        match straight_motions(&set, q) {
            Ok(free) if free.is_empty() => problems.push(format!("{}: no goal configuration", q.name)),
            Ok(free) if free.iter().any(|f| *f) => problems.push(format!(
                "{}: the straight motion to {} of its {} goal configurations is free",
                q.name,
                free.iter().filter(|f| **f).count(),
                free.len()
            )),
            Ok(_) => {}
            Err(e) => problems.push(format!("{}: {e}", q.name)),
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn rrt_connect_solves_every_query_with_a_search_over_a_few_seeds() {
    let set = load();
    let mut problems = Vec::new();
    for q in &set.queries {
        for seed in 0..3 {
            match rrt_connect(&set, q, seed) {
                // No straight motion is free, so a solution needs at least one expansion.
                Ok(plan) if plan.planner_stats.iterations == 0 => {
                    problems.push(format!("{}: seed {seed} solved without a search", q.name))
                }
                Ok(_) => {}
                Err(e) => problems.push(format!("{}: {e}", q.name)),
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// The (query, seed) pairs at which the time scaling's forward pass was forced to a stop at an
/// interior grid node and then had to cross the next interval at a rounding-level speed: a
/// motion of about 10⁶ s, whose samples (gigabytes) the process could not allocate. Found by
/// `bench --seeds 100`; the time scaling now splits such an interval.
const STALLED_SEEDS: [(&str, u64); 5] = [
    ("tube-mouth-to-holder-top", 37),
    ("tube-mouth-to-holder-top", 53),
    ("tube-rim-to-bin-tool", 54),
    ("under-chin-to-holder-top", 53),
    ("under-chin-to-holder-top", 92),
];

#[test]
fn the_seeds_that_stalled_the_time_scaling_give_a_motion_of_seconds_within_the_limits() {
    let set = load();
    // The slowest of the 500 runs of seeds 0..19 takes under 15 s (`bench`); a minute is far
    // above any of them and far below the stalled 10⁶ s.
    const LONGEST: f64 = 60.0;
    let mut problems = Vec::new();
    for (name, seed) in STALLED_SEEDS {
        let q = set.queries.iter().find(|q| q.name == name).unwrap_or_else(|| panic!("no query {name}"));
        match rrt_connect(&set, q, seed) {
            Ok(plan) => {
                let report = &plan.timed.report;
                if !(report.duration > 0.0 && report.duration < LONGEST) {
                    problems.push(format!("{name} seed {seed}: {} s", report.duration));
                }
                if report.worst_ratio() > 1.0 + 1e-9 {
                    problems.push(format!("{name} seed {seed}: a limit exceeded by {}", report.worst_ratio()));
                }
                // The samples are the report's: one per control tick.
                let ticks = (report.duration / 0.01).round() as usize + 1;
                if plan.trajectory().times.len() != ticks {
                    problems.push(format!(
                        "{name} seed {seed}: {} samples for {ticks} ticks",
                        plan.trajectory().times.len()
                    ));
                }
            }
            Err(e) => problems.push(format!("{name}: {e}")),
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
#[ignore = "the full check: 20 seeds of the whole pipeline per query (about a minute)"]
fn rrt_connect_needs_a_median_of_50_expansions_on_every_query() {
    let set = load();
    let mut problems = Vec::new();
    println!("{:<34} {:>8} {:>9} {:>5} {:>5} {:>7}", "query", "straight", "exp. p50", "min", "max", "solved");
    for q in &set.queries {
        let straight = match straight_motions(&set, q) {
            Ok(free) if !free.is_empty() && free.iter().all(|f| !f) => format!("fails {}", free.len()),
            Ok(free) => {
                problems.push(format!("{}: straight motion free to {:?}", q.name, free));
                "FREE".into()
            }
            Err(e) => {
                problems.push(format!("{}: {e}", q.name));
                "ERROR".into()
            }
        };
        let mut expansions = Vec::new();
        for seed in 0..20 {
            match rrt_connect(&set, q, seed) {
                Ok(plan) => expansions.push(plan.planner_stats.iterations),
                Err(e) => problems.push(format!("{}: {e}", q.name)),
            }
        }
        let solved = expansions.len();
        let (lo, hi) = (expansions.iter().min().copied(), expansions.iter().max().copied());
        let med = if expansions.is_empty() { 0 } else { median(expansions) };
        if med < MIN_EXPANSIONS_MEDIAN {
            problems.push(format!("{}: expansions median {med}, at least {MIN_EXPANSIONS_MEDIAN} wanted", q.name));
        }
        println!(
            "{:<34} {:>8} {:>9} {:>5} {:>5} {:>4}/20",
            q.name,
            straight,
            med,
            lo.unwrap_or(0),
            hi.unwrap_or(0),
            solved
        );
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn the_median_is_the_lower_middle_value() {
    assert_eq!(median(vec![3, 1, 2]), 2);
    assert_eq!(median(vec![4, 1, 3, 2]), 2);
    assert_eq!(median(vec![7]), 7);
}
