//! The clinic scene's park → in-front-of-the-mouth query through the whole pipeline. The scene's
//! comments: the straight robot on its stage carries the swab along the corridor, its tip 100 mm
//! before the mouth centre at stage 0, so the approach pose (tip 30 mm before the centre, swab on
//! the corridor axis) is the straight robot at stage 70.

use std::path::Path;

use planner::collision::SceneCollision;
use planner::pipeline::{
    bench_queries, mouth_approach, plan_motion, GoalSpec, MotionRequest, PlannerChoice, StartSpec, APPROACH_STANDOFF,
};
use planner::scene::load_scene;
use planner::space::Validity;
use planner::validity::CollisionValidity;

fn clinic() -> planner::scene::Scene {
    load_scene(Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/clinic.yaml")).expect("clinic scene")
}

#[test]
fn park_to_the_mouth_with_the_swab_on_the_corridor_axis() {
    let scene = clinic();
    let collision = SceneCollision::new(&scene).expect("collision model");
    let region = mouth_approach(&scene, APPROACH_STANDOFF);
    let mut request = MotionRequest::new(StartSpec::SceneStart, GoalSpec::Tool(region));
    request.attached = true;
    let world = CollisionValidity::new(&collision.model, Some(&collision.swab), &collision.touch_nothing, true);
    for seed in 0..10 {
        request.seed = seed;
        let plan = plan_motion(&scene, &collision, &request).expect("plan");
        let end = plan.trajectory().configs.last().unwrap();
        // The straight robot at stage 70 is among the goals and is what the approach reaches.
        let straight = &plan.goals[plan.goal_index];
        assert!(straight[..4].iter().all(|a| a.abs() < 0.02), "{straight:?}");
        assert!((straight[4] - 70.0).abs() < 1.5, "{straight:?}");
        assert_eq!(end, straight);
        // The swab tip on the axis, 30 mm before the mouth centre.
        let tool =
            scene.world_from_base_at(end[4]) * kinematics::forward::base_from_tool(&scene.robot, &end[..4]).unwrap();
        let tip = tool * scene.swab.tool_from_swab * nalgebra::Point3::new(0.0, 0.0, scene.swab.length);
        let lm = &scene.head.landmarks;
        let want = lm.corridor_point(-APPROACH_STANDOFF);
        assert!((tip - want).norm() < 1.5, "tip {tip} want {want}");
        for w in plan.trajectory().configs.windows(2) {
            assert!(world.motion_is_valid(&w[0], &w[1]));
        }
        assert!(plan.timed.report.worst_ratio() <= 1.0 + 1e-9);
    }
}

#[test]
fn the_bench_queries_solve_with_every_planner() {
    let scene = clinic();
    let collision = SceneCollision::new(&scene).expect("collision model");
    for q in bench_queries(&scene) {
        for planner in [PlannerChoice::RrtConnect, PlannerChoice::RrtStar, PlannerChoice::Prm { roadmap: None }] {
            let mut r = MotionRequest::new(q.start.clone(), q.goal.clone());
            r.attached = q.attached;
            r.planner = planner.clone();
            r.iterations = 3000;
            let plan = plan_motion(&scene, &collision, &r);
            assert!(plan.is_ok(), "{} with {}: {:?}", q.name, planner.name(), plan.err());
        }
    }
}

#[test]
fn the_tip_is_slowed_inside_the_mouth_zone() {
    // Straight robot, swab held, from the approach pose 40 mm along the corridor: the tip enters
    // the zone, so the stage (40 mm/s) must slow to the 20 mm/s cap.
    let scene = clinic();
    let collision = SceneCollision::new(&scene).expect("collision model");
    let mut r = MotionRequest::new(
        StartSpec::Config(vec![0.0, 0.0, 0.0, 0.0, 70.0]),
        GoalSpec::Config(vec![0.0, 0.0, 0.0, 0.0, 110.0]),
    );
    r.attached = true;
    let plan = plan_motion(&scene, &collision, &r).expect("plan");
    let peak = plan.timed.report.peak_tip_speed_in_zones.clone().expect("the tip enters the zone");
    assert!(peak.value <= 20.0 + 1e-6 && peak.value > 15.0, "{peak:?}");
}

#[test]
fn a_goal_for_the_held_swab_tip_is_reached_through_the_inverse_kinematics() {
    // The swab tip 50 mm before the mouth centre on the corridor axis, the swab along the
    // corridor: checked by forward kinematics of the plan's last configuration, not by the
    // pipeline's own report.
    let scene = clinic();
    let collision = SceneCollision::new(&scene).expect("collision model");
    let lm = &scene.head.landmarks;
    let want = lm.corridor_point(-50.0);
    let region = planner::pipeline::ToolRegion {
        position: want,
        axis: Some(lm.corridor_direction.into_inner()),
        position_tolerance: 0.5,
        axis_tolerance: 3f64.to_radians(),
    };
    let mut request = MotionRequest::new(StartSpec::SceneStart, GoalSpec::SwabTip(region));
    request.attached = true;
    let plan = plan_motion(&scene, &collision, &request).expect("plan");
    let end = plan.trajectory().configs.last().unwrap().clone();
    let tool = scene.world_from_base_at(end[4]) * kinematics::forward::base_from_tool(&scene.robot, &end[..4]).unwrap();
    let swab = tool * scene.swab.tool_from_swab;
    let tip = swab * nalgebra::Point3::new(0.0, 0.0, scene.swab.length);
    assert!((tip - want).norm() <= 0.5 + 1e-6, "tip {tip} want {want}");
    let axis = swab.rotation * nalgebra::Vector3::z();
    assert!(axis.angle(&lm.corridor_direction) <= 3f64.to_radians() + 1e-9);
}

/// The near-face rule's bands (`timing::CapBands`) and the bounds they give spare distance
/// queries and change no cap: timed with them and with every grid node and sample queried (the
/// second method), the same trajectory and report, with no more queries (every query counted,
/// the bounded check's exact ones too). Four motions with the swab held: the straight robot
/// pushed along the corridor from the approach (stage 70, the swab's tip 30 mm before the
/// mouth) through the mouth and past the posterior wall (stage 200), where the floor band
/// (within 10 mm of the head) settles caps; the swab carried from over the holder to over the
/// tube, everywhere more than 150 mm from the head, where the band beyond settles them; and,
/// 10-150 mm from the head, where every query is exact, the straight robot brought to the
/// approach (its tip from 100 to 30 mm before the mouth) and the bent robot swinging its swab
/// across the face. The samples' check (`timing::evaluate`) is compared too on each timed
/// motion run at half, the same and three times its speed (the last above the caps: a peak
/// above 1 and violations), where a sample whose cap the last query's bound settles is not
/// queried unless an interval beside it could hold the peak.
#[test]
fn the_near_face_bands_spare_queries_and_change_no_cap() {
    use planner::pipeline::{NearFace, NearFaceLimit};
    use planner::timing::{
        evaluate, time_scale, BodySpeedLimit, CapBands, DriveLimit, StageLimits, TimingLimits, TimingSettings,
        Trajectory,
    };
    use std::sync::atomic::{AtomicUsize, Ordering};

    let scene = clinic();
    let collision = SceneCollision::new(&scene).expect("collision model");
    let world = CollisionValidity::new(&collision.model, Some(&collision.swab), &collision.touch_nothing, true);
    let rule = NearFace::default();
    let near_face = NearFaceLimit::new(rule, &world, scene.world_from_base);
    let limit = near_face.limit();
    let bands = limit.bands.expect("the rule has bands");
    assert_eq!((bands.floor_within, bands.none_beyond), (rule.floor_distance(), rule.reach));
    let stage = scene.stage.as_ref().expect("the clinic has a stage");
    let base = TimingLimits::from_robot(&scene.robot).expect("limits").with_stage(StageLimits {
        index: scene.robot.dof(),
        limit: DriveLimit { max_speed: stage.max_speed, max_accel: stage.max_accel },
        axis: scene.world_from_base.rotation * stage.direction.into_inner(),
    });
    let settings = TimingSettings::default();
    let deg = |a: [f64; 4], s: f64| -> Vec<f64> { a.iter().map(|v| v.to_radians()).chain([s]).collect() };
    // With the time scaling, how many times fewer queries each asks at least (0: no fewer
    // asked): the corridor's swab is within 10 mm of the tissue only near and past the wall (a
    // few nodes in ten); the table's motion is all far from the head.
    let motions = [
        ("corridor", vec![deg([0.0; 4], 70.0), deg([0.0; 4], 200.0)], 1),
        ("table", vec![deg([34.2, 0.0, 42.33, 0.0], 45.2), deg([2.29, 0.0, 74.24, 0.0], 170.0)], 4),
        ("approach", vec![deg([0.0; 4], 0.0), deg([0.0; 4], 70.0)], 0),
        ("swing", vec![deg([-30.0, 0.0, 30.0, 0.0], 30.0), deg([30.0, 0.0, -30.0, 0.0], 30.0)], 0),
    ];
    let (banded_calls, plain_calls) = (AtomicUsize::new(0), AtomicUsize::new(0));
    let counted_near = |q: &[f64]| {
        banded_calls.fetch_add(1, Ordering::Relaxed);
        (bands.cap_near)(q)
    };
    let counted_exact = |q: &[f64]| {
        banded_calls.fetch_add(1, Ordering::Relaxed);
        (limit.cap)(q)
    };
    let counted_cap = |q: &[f64]| {
        plain_calls.fetch_add(1, Ordering::Relaxed);
        (limit.cap)(q)
    };
    let banded = BodySpeedLimit {
        cap: &counted_exact,
        bands: Some(CapBands { cap_near: &counted_near, ..bands }),
        ..limit.clone()
    };
    let plain = BodySpeedLimit { cap: &counted_cap, bands: None, ..limit.clone() };
    let (banded, plain) = (base.clone().with_body(banded), base.clone().with_body(plain));
    let counts = || (banded_calls.swap(0, Ordering::Relaxed), plain_calls.swap(0, Ordering::Relaxed));
    let mut spared_in_the_check = false;
    for (name, path, fewer) in motions {
        let with_bands = time_scale(world.space(), &path, &banded, &settings).expect(name);
        let without = time_scale(world.space(), &path, &plain, &settings).expect(name);
        assert_eq!(with_bands.trajectory, without.trajectory, "{name}");
        assert_eq!(with_bands.report, without.report, "{name}");
        let (b, p) = counts();
        let nodes = with_bands.grid_nodes;
        // Without the bands every grid node is asked (and the samples faster than the floor).
        assert!(p >= nodes, "{name}: {p} queries for {nodes} grid nodes");
        assert!(b > 0 && b <= p && fewer * b < p, "{name}: {b} queries with the bands, {p} without");
        for speed_up in [0.5, 1.0, 3.0] {
            let times = with_bands.trajectory.times.iter().map(|t| t / speed_up).collect();
            let trajectory = Trajectory::new(times, with_bands.trajectory.configs.clone()).expect("a trajectory");
            let (with_bounds, every) = (evaluate(&trajectory, &banded), evaluate(&trajectory, &plain));
            assert_eq!(with_bounds.expect(name), every.clone().expect(name), "{name} at {speed_up}x");
            let (b, p) = counts();
            assert!(b <= p, "{name} at {speed_up}x: {b} queries with the bounds, {p} without");
            let peak = every.expect(name).peak_body_speed.map_or(0.0, |p| p.ratio());
            if speed_up == 3.0 && name != "table" {
                assert!(peak > 1.0, "{name}: the caps are exceeded (peak {peak})");
            }
            if (name, speed_up) == ("approach", 1.0) {
                // Straight at the face, the bound is nearly the distance itself: most samples
                // are settled by it (the rule does not bind here, the stage's 40 mm/s does).
                assert!(peak < 0.9 && 2 * b < p, "approach: {b} queries with the bounds, {p} without, peak {peak}");
                spared_in_the_check = true;
            }
            if (name, speed_up) == ("swing", 1.0) {
                assert!(peak > 0.9, "swing: the rule binds (peak {peak})");
            }
        }
    }
    assert!(spared_in_the_check);
    // On the corridor the rule binds (else the floor band would test nothing there).
    let corridor = vec![deg([0.0; 4], 70.0), deg([0.0; 4], 200.0)];
    let capped =
        time_scale(world.space(), &corridor, &base.clone().with_body(limit.clone()), &settings).expect("capped");
    let free = time_scale(world.space(), &corridor, &base, &settings).expect("free");
    assert!(
        capped.report.duration > free.report.duration + 1.0,
        "{} vs {}",
        capped.report.duration,
        free.report.duration
    );
}
