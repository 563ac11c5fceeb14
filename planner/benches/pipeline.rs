//! The single-motion pipeline on scenes/clinic.yaml: park → the pose in front of the mouth (swab
//! held, on the corridor axis, its tip 30 mm before the mouth centre), goals resolved once by
//! the inverse kinematics (timed separately).
//!
//! `cargo bench -p swabplan-planner --bench pipeline`. Targets: RRT-Connect + shortcutting
//! < 1 ms median; + QP smoothing + time scaling (+ the certified check of the samples) < 10 ms.
//! Before timing, 100 seeds must all succeed; a per-stage breakdown with check counts is printed.

use std::hint::black_box;
use std::path::Path;
use std::time::Instant;

use criterion::{criterion_group, Criterion};
use planner::collision::SceneCollision;
use planner::pipeline::{
    mouth_approach, plan_between, resolve_goal, resolve_start, GoalSpec, MotionRequest, StartSpec, APPROACH_STANDOFF,
};
use planner::sampling::{rrt_connect, Goal, Limits, Query, RrtConnectOptions};
use planner::scene::{load_scene, Scene};
use planner::smoothing::{shortcut, ShortcutSettings};
use planner::validity::CollisionValidity;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

struct Setup {
    scene: Scene,
    collision: SceneCollision,
    request: MotionRequest,
}

fn setup() -> Setup {
    let scene = load_scene(Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/clinic.yaml")).expect("clinic");
    let collision = SceneCollision::new(&scene).expect("collision model");
    let mut request =
        MotionRequest::new(StartSpec::SceneStart, GoalSpec::Tool(mouth_approach(&scene, APPROACH_STANDOFF)));
    request.attached = true;
    Setup { scene, collision, request }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn bench(c: &mut Criterion) {
    let s = setup();
    let world = CollisionValidity::new(&s.collision.model, Some(&s.collision.swab), &s.collision.touch_nothing, true);
    let space = world.space().clone();
    let t = Instant::now();
    let start = resolve_start(&s.scene, &world, &s.request.start).expect("start");
    let goals = resolve_goal(&s.scene, &world, &s.request.goal, &start, &s.request.settings.goal).expect("goals");
    println!("goal resolution (IK at {} goals): {:.3} ms", goals.len(), t.elapsed().as_secs_f64() * 1e3);
    let query = Query::new(start.clone(), Goal::any_of(goals.clone())).with_limits(Limits::iterations(10_000));

    // 100 % success over 100 seeds, with a per-stage breakdown.
    let (mut plan_ms, mut smooth_ms, mut timing_ms, mut verify_ms) = (vec![], vec![], vec![], vec![]);
    let mut checks = Vec::new();
    for seed in 0..100 {
        let mut r = s.request.clone();
        r.seed = seed;
        world.reset_counts();
        let plan = plan_between(&s.scene, &world, start.clone(), goals.clone(), &r, None, "bench")
            .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        plan_ms.push(plan.times.planning_ms);
        smooth_ms.push(plan.times.smoothing_ms);
        timing_ms.push(plan.times.timing_ms);
        verify_ms.push(plan.times.verify_ms);
        checks.push(plan.checks);
    }
    let c0 = checks[0];
    println!(
        "100/100 seeds succeed; medians: planning {:.3} ms, smoothing {:.3} ms, time scaling {:.3} ms, sample check {:.3} ms; \
         checks (seed 0): {} is_valid, {} free_radius, {} motions with {} states",
        median(plan_ms),
        median(smooth_ms),
        median(timing_ms),
        median(verify_ms),
        c0.valid,
        c0.radius,
        c0.motions,
        c0.motion_states
    );

    let mut seed = 0u64;
    c.bench_function("clinic_park_to_mouth/rrt_connect+shortcut", |b| {
        b.iter(|| {
            seed = seed.wrapping_add(1) % 100;
            let plan =
                rrt_connect(&space, &world, &query, &RrtConnectOptions { seed, ..Default::default() }).expect("plan");
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            black_box(shortcut(&space, &plan.path, &world, &ShortcutSettings::default(), &mut rng).expect("shortcut"))
        })
    });
    let mut seed = 0u64;
    c.bench_function("clinic_park_to_mouth/full_pipeline", |b| {
        b.iter(|| {
            seed = seed.wrapping_add(1) % 100;
            let mut r = s.request.clone();
            r.seed = seed;
            black_box(plan_between(&s.scene, &world, start.clone(), goals.clone(), &r, None, "bench").expect("plan"))
        })
    });
}

criterion_group!(benches, bench);

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
}
