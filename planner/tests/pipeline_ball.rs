//! The pipeline in small free scenes: a path around a ball in the way (as in the seed paper's
//! Fig. 10b), determinism, and each failure kind.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use nalgebra::Point3;
use planner::collision::SceneCollision;
use planner::pipeline::{
    certify_trajectory, plan_motion, GoalSpec, MotionRequest, PipelineError, PlanFailure, StartSpec, ToolRegion,
};
use planner::scene::{load_scene, Scene};
use planner::smoothing::acceleration_cost;
use planner::space::Validity;
use planner::timing::Trajectory;
use planner::validity::CollisionValidity;

/// The robot standing straight up at the origin, no stage, head, holder and tube far away, and
/// the given obstacles (YAML list items).
fn scene_with(name: &str, obstacles: &[String]) -> Scene {
    let dir = std::env::temp_dir().join(format!("swabplan-pipeline-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let robot = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenes/robots/cruciform.yaml");
    let mut text = format!(
        "robot: {}\nbase: {{ position: [0, 0, 0] }}\nhead: {{ pose: {{ position: [3000, 0, 0] }} }}\n\
         holder: {{ pose: {{ position: [-3000, 0, 0] }}, size: [40, 40, 70], hole_radius: 4, hole_depth: 35 }}\n\
         tube: {{ pose: {{ position: [0, 3000, 0] }}, inner_radius: 7, outer_radius: 8, height: 100, medium_height: 20, rack: {{ size: [60, 60, 50] }} }}\n",
        robot.display()
    );
    if !obstacles.is_empty() {
        text.push_str("obstacles:\n");
        for o in obstacles {
            text.push_str(&format!("  - {o}\n"));
        }
    }
    let file = dir.join(format!("{name}.yaml"));
    // Tests run in parallel and share the file: write aside, then rename (atomic), so no
    // reader sees half a file.
    static N: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = N.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let tmp = file.with_extension(format!("{n}.tmp"));
    std::fs::write(&tmp, text).unwrap();
    std::fs::rename(&tmp, &file).unwrap();
    load_scene(&file).expect("scene")
}

fn ball(at: [f64; 3], r: f64) -> String {
    format!(
        "{{ name: ball, pose: {{ position: [{}, {}, {}] }}, shape: {{ sphere: {{ radius: {r} }} }} }}",
        at[0], at[1], at[2]
    )
}

/// Bent one way in the x–z plane to bent the other way: the tool passes over the top, where
/// the ball sits.
const START: [f64; 4] = [0.6, 0.0, 0.6, 0.0];
const GOAL: [f64; 4] = [-0.6, 0.0, -0.6, 0.0];

fn ball_scene() -> Scene {
    scene_with("ball", &[ball([0.0, 0.0, 275.0], 10.0)])
}

fn request(start: &[f64], goal: &[f64], seed: u64) -> MotionRequest {
    let mut r = MotionRequest::new(StartSpec::Config(start.to_vec()), GoalSpec::Config(goal.to_vec()));
    r.seed = seed;
    r.iterations = 5000;
    r
}

#[test]
fn path_around_the_ball_is_certified_on_every_segment() {
    let scene = ball_scene();
    let col = SceneCollision::new(&scene).unwrap();
    let world = CollisionValidity::new(&col.model, None, &col.touch_nothing, false);
    assert!(world.is_valid(&START) && world.is_valid(&GOAL));
    assert!(!world.motion_is_valid(&START, &GOAL), "the ball must block the straight motion");
    for seed in 0..5 {
        let plan = plan_motion(&scene, &col, &request(&START, &GOAL, seed)).expect("a path around the ball");
        assert!(plan.raw_path.len() > 2, "seed {seed}: a detour, not the direct segment");
        // Independently of the pipeline's own verification: every sample segment, proven.
        let t = plan.trajectory();
        for (k, w) in t.configs.windows(2).enumerate() {
            assert!(world.motion_is_valid(&w[0], &w[1]), "seed {seed}: segment {k} not certified");
        }
        assert!(plan.min_clearance >= scene.margin, "seed {seed}: min clearance {}", plan.min_clearance);
        assert_eq!(t.configs[0], START.to_vec());
        assert_eq!(t.configs.last().unwrap(), &GOAL.to_vec());
        assert!(plan.timed.report.worst_ratio() <= 1.0 + 1e-9);
    }
}

#[test]
fn same_seed_same_trajectory_bit_for_bit() {
    let scene = ball_scene();
    let col = SceneCollision::new(&scene).unwrap();
    let a = plan_motion(&scene, &col, &request(&START, &GOAL, 3)).unwrap();
    let b = plan_motion(&scene, &col, &request(&START, &GOAL, 3)).unwrap();
    assert_eq!(a.trajectory(), b.trajectory());
    assert_eq!(a.raw_path, b.raw_path);
    let c = plan_motion(&scene, &col, &request(&START, &GOAL, 4)).unwrap();
    assert_ne!(a.raw_path, c.raw_path, "another seed, another tree");
}

#[test]
fn smoothing_lowers_the_acceleration_cost_and_stays_certified() {
    let scene = ball_scene();
    let col = SceneCollision::new(&scene).unwrap();
    let world = CollisionValidity::new(&col.model, None, &col.touch_nothing, false);
    let mut smoothed = 0;
    for seed in 0..5 {
        let plan = plan_motion(&scene, &col, &request(&START, &GOAL, seed)).unwrap();
        let s = &plan.smoothing.smoothing;
        assert!(s.cost_after <= s.cost_before + 1e-9, "seed {seed}: {} > {}", s.cost_after, s.cost_before);
        if plan.qp_smoothed() {
            smoothed += 1;
            assert!(s.cost_after < s.cost_before, "seed {seed}");
            // The QP's knots against the raw path resampled alike: smoother.
            let space = world.space();
            assert!(acceleration_cost(space, &plan.path) <= acceleration_cost(space, &s.initial_knots) + 1e-9);
        }
        for w in plan.path.windows(2) {
            assert!(world.motion_is_valid(&w[0], &w[1]));
        }
    }
    assert!(smoothed >= 3, "the QP result was used for only {smoothed} of 5 seeds");
}

#[test]
fn goal_in_collision_names_the_pair() {
    let scene = ball_scene();
    let col = SceneCollision::new(&scene).unwrap();
    let t = Instant::now();
    let e = plan_motion(&scene, &col, &request(&START, &[0.0, 0.0, 0.0, 0.0], 0)).unwrap_err();
    assert!(t.elapsed() < Duration::from_secs(1));
    assert_eq!(e.kind(), "goal_in_collision", "{e}");
    match e {
        PlanFailure::GoalInCollision { pair: Some([part, other]), clearance, .. } => {
            assert_eq!(other, "ball");
            assert_eq!(part, "tool");
            assert!(clearance < scene.margin);
        }
        other => panic!("{other:?}"),
    }
    // The start in collision likewise.
    let e = plan_motion(&scene, &col, &request(&[0.0, 0.0, 0.0, 0.0], &GOAL, 0)).unwrap_err();
    assert_eq!(e.kind(), "start_in_collision", "{e}");
}

#[test]
fn unreachable_tool_goal_says_how_far() {
    let scene = ball_scene();
    let col = SceneCollision::new(&scene).unwrap();
    let region =
        ToolRegion { position: Point3::new(0.0, 0.0, 400.0), axis: None, position_tolerance: 1.0, axis_tolerance: 0.1 };
    let mut r = MotionRequest::new(StartSpec::Config(START.to_vec()), GoalSpec::Tool(region));
    r.time_limit = Some(Duration::from_secs(5));
    let t = Instant::now();
    let e = plan_motion(&scene, &col, &r).unwrap_err();
    assert!(t.elapsed() < Duration::from_secs(5));
    match e {
        // The straight robot's tool is at z = 263: 137 mm short.
        PlanFailure::Unreachable { distance, .. } => assert!((distance - 137.0).abs() < 1.0, "{distance}"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn reachable_tool_goal_is_planned_to() {
    let scene = ball_scene();
    let col = SceneCollision::new(&scene).unwrap();
    let pose = kinematics::forward::base_from_tool(&scene.robot, &GOAL).unwrap();
    let region = ToolRegion {
        position: Point3::from(pose.translation.vector),
        axis: Some(kinematics::forward::z_axis(&pose)),
        position_tolerance: 1.0,
        axis_tolerance: 5f64.to_radians(),
    };
    let r = MotionRequest::new(StartSpec::Config(START.to_vec()), GoalSpec::Tool(region));
    let plan = plan_motion(&scene, &col, &r).expect("plan");
    let end = plan.trajectory().configs.last().unwrap().clone();
    let tool = kinematics::forward::base_from_tool(&scene.robot, &end).unwrap();
    assert!((tool.translation.vector - pose.translation.vector).norm() <= 1.0 + 1e-6);
}

/// Four walls around the straight robot from z = 130 to 300, 3 mm beyond the body's envelope:
/// the straight robot is free but cannot leave (its body cannot slide along itself).
fn sealed_scene() -> Scene {
    let wall = |name: &str, x: f64, y: f64, sx: f64, sy: f64| {
        format!("{{ name: {name}, pose: {{ position: [{x}, {y}, 215] }}, shape: {{ box: {{ size: [{sx}, {sy}, 170] }} }} }}")
    };
    scene_with(
        "sealed",
        &[
            wall("wall_px", 29.0, 0.0, 10.0, 68.0),
            wall("wall_nx", -29.0, 0.0, 10.0, 68.0),
            wall("wall_py", 0.0, 29.0, 68.0, 10.0),
            wall("wall_ny", 0.0, -29.0, 68.0, 10.0),
        ],
    )
}

#[test]
fn sealed_goal_fails_with_no_path_or_time_limit() {
    let scene = sealed_scene();
    let col = SceneCollision::new(&scene).unwrap();
    let start = [1.0, 0.0, 0.0, 0.0];
    let goal = [0.0, 0.0, 0.0, 0.0];
    let world = CollisionValidity::new(&col.model, None, &col.touch_nothing, false);
    assert!(
        world.is_valid(&start) && world.is_valid(&goal),
        "{:?} {:?}",
        world.clearance(&start),
        world.clearance(&goal)
    );
    let mut r = request(&start, &goal, 0);
    r.iterations = 2000;
    r.time_limit = Some(Duration::from_secs(20));
    let t = Instant::now();
    let e = plan_motion(&scene, &col, &r).unwrap_err();
    assert!(t.elapsed() < Duration::from_secs(20));
    assert!(matches!(e, PlanFailure::NoPath { iterations: 2000, .. }), "{e:?}");
    // With no useful iteration limit the time limit ends it, promptly.
    r.iterations = usize::MAX;
    r.time_limit = Some(Duration::from_millis(300));
    let t = Instant::now();
    let e = plan_motion(&scene, &col, &r).unwrap_err();
    assert!(t.elapsed() < Duration::from_millis(800), "{:?}", t.elapsed());
    assert!(matches!(e, PlanFailure::TimeLimit { limit_ms: 300, .. }), "{e:?}");
}

#[test]
fn validity_free_radius_is_certified() {
    // Every configuration within the free radius (in the metric) keeps the margin.
    let scene = ball_scene();
    let col = SceneCollision::new(&scene).unwrap();
    let world = CollisionValidity::new(&col.model, None, &col.touch_nothing, false);
    let space = world.space().clone();
    let mut rng = planner::sampling::rng::PlannerRng::new(1);
    let mut q = vec![0.0; 4];
    let mut tested = 0;
    for _ in 0..300 {
        rng.sample_into(&space, &mut q);
        if !world.is_valid(&q) {
            continue;
        }
        let r = world.free_radius(&q);
        assert!(r >= 0.0);
        // Move the whole radius along one random direction, scaled to metric length r.
        let mut d = vec![0.0; 4];
        rng.sample_into(&space, &mut d);
        let len = space.distance(&d, &[0.0; 4]);
        let p: Vec<f64> = q.iter().zip(&d).map(|(a, b)| a + b * (r * 0.999) / len).collect();
        if space.contains(&p) {
            assert!(world.is_valid(&p), "{q:?} radius {r} → {p:?}");
            tested += 1;
        }
    }
    assert!(tested > 50);
    assert!(world.counts().valid > 0 && world.counts().radius > 0);
}

#[test]
fn certify_trajectory_proves_the_pieces_and_each_corner_cut_alone() {
    let scene = ball_scene();
    let col = SceneCollision::new(&scene).unwrap();
    let world = CollisionValidity::new(&col.model, None, &col.touch_nothing, false);
    let plan = plan_motion(&scene, &col, &request(&START, &GOAL, 0)).expect("a path around the ball");
    assert!(plan.path.len() > 2, "a detour with corners");
    let (clearance, segments) = certify_trajectory(&world, &plan.path, plan.trajectory()).expect("its own samples");
    assert_eq!(segments, plan.trajectory().configs.len() - 1);
    assert!(clearance >= scene.margin);
    // Two samples, the start on the first piece and the goal on the last: executed, the motion
    // cuts every corner between them, straight through the ball, which the pieces' proofs do
    // not cover.
    let cut = Trajectory::new(vec![0.0, 1.0], vec![START.to_vec(), GOAL.to_vec()]).unwrap();
    match certify_trajectory(&world, &plan.path, &cut) {
        Err(PlanFailure::Internal(PipelineError::NotCertified { segment: 0, .. })) => {}
        other => panic!("expected segment 0 not certified, got {other:?}"),
    }
    // A sample beside the path is no state of any proven piece: refused, not guessed.
    let mut beside = plan.trajectory().clone();
    let k = beside.configs.len() / 2;
    beside.configs[k][1] += 1e-3;
    match certify_trajectory(&world, &plan.path, &beside) {
        Err(PlanFailure::Internal(PipelineError::SampleOffPath { sample })) => assert_eq!(sample, k),
        other => panic!("expected sample {k} off the path, got {other:?}"),
    }
}
