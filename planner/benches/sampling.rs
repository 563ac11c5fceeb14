//! Sampling planners on the exact test worlds of `tests/sampling_world.rs`.
//!
//! `cargo bench -p swabplan-planner --bench sampling`; criterion reports the median of each.

#[path = "../tests/sampling_world.rs"]
mod world;

use std::hint::black_box;
use std::time::Instant;

use criterion::{criterion_group, Criterion};
use planner::sampling::{rrt_connect, rrt_star, LazyPrm, Limits, PrmOptions, Query, RrtConnectOptions, RrtStarOptions};
use world::*;

fn bench(c: &mut Criterion) {
    let robot = robot_like();
    let q4 = Query::new(PARK_4D.to_vec(), MOUTH_4D.to_vec()).with_limits(Limits::iterations(100_000));
    let ball = ball_in_the_way();
    let q2 = Query::new(START_2D.to_vec(), GOAL_2D.to_vec()).with_limits(Limits::iterations(100_000));

    // Seeds cycle so the median is over many different trees, not one lucky run.
    let mut seed = 0u64;
    c.bench_function("rrt_connect/robot_like_4d/park_to_mouth", |b| {
        b.iter(|| {
            seed = seed.wrapping_add(1);
            let o = RrtConnectOptions { seed: seed % 64, ..Default::default() };
            black_box(rrt_connect(&robot.space, &robot, &q4, &o).map(|p| p.path.len()))
        })
    });
    let mut seed = 0u64;
    c.bench_function("rrt_connect/robot_like_4d/fixed_step", |b| {
        b.iter(|| {
            seed = seed.wrapping_add(1);
            let o =
                RrtConnectOptions { seed: seed % 64, clearance_step: false, step: Some(10.0), ..Default::default() };
            black_box(rrt_connect(&robot.space, &robot, &q4, &o).map(|p| p.path.len()))
        })
    });
    let mut seed = 0u64;
    c.bench_function("rrt_connect/ball_2d", |b| {
        b.iter(|| {
            seed = seed.wrapping_add(1);
            let o = RrtConnectOptions { seed: seed % 64, ..Default::default() };
            black_box(rrt_connect(&ball.space, &ball, &q2, &o).map(|p| p.path.len()))
        })
    });

    let wall = wall();
    let qw = Query::new(START_2D.to_vec(), GOAL_2D.to_vec()).with_limits(Limits::iterations(2000));
    let mut group = c.benchmark_group("rrt_star");
    group.sample_size(20);
    group.bench_function("wall_2d/2000_iterations", |b| {
        b.iter(|| black_box(rrt_star(&wall.space, &wall, &qw, &RrtStarOptions::default()).map(|p| p.cost)))
    });
    group.finish();

    // A warm roadmap: the query repeats, so after the first run it needs no checks.
    let mut prm = LazyPrm::new(robot.space.clone(), PrmOptions::default());
    prm.grow(1000);
    prm.set_world("robot_like");
    let _ = prm.query(&robot, &q4);
    c.bench_function("lazy_prm/robot_like_4d/warm_query", |b| {
        b.iter(|| black_box(prm.query(&robot, &q4).map(|p| p.path.len())))
    });
}

/// Per-query medians over many seeds (criterion's samples average over the seed cycle): time
/// and the work counted in the plan statistics.
fn per_query_report() {
    let robot = robot_like();
    let q4 = Query::new(PARK_4D.to_vec(), MOUTH_4D.to_vec()).with_limits(Limits::iterations(100_000));
    let (mut times, mut motions, mut states, mut nodes) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for seed in 0..401 {
        let o = RrtConnectOptions { seed, ..Default::default() };
        let t = Instant::now();
        let p = rrt_connect(&robot.space, &robot, &q4, &o);
        times.push(t.elapsed().as_secs_f64() * 1e6);
        if let Ok(p) = p {
            motions.push(p.stats.motion_checks as f64);
            states.push(p.stats.validity_checks as f64);
            nodes.push(p.stats.nodes as f64);
        }
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
    };
    println!(
        "rrt_connect/robot_like_4d per query over 401 seeds: median {:.1} µs, {} motion checks, {} state checks, {} nodes ({} solved)",
        median(&mut times),
        median(&mut motions),
        median(&mut states),
        median(&mut nodes),
        motions.len()
    );
}

criterion_group!(benches, bench);

fn main() {
    per_query_report();
    benches();
    Criterion::default().configure_from_args().final_summary();
}
