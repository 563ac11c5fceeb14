//! The geometry of the steps on scenes/clinic.yaml: the guided insertion, the sampling strokes,
//! the retraction, the tube and the break, each certified motion re-checked here.

use nalgebra::Point3;
use planner::collision::{pair_names, CollisionModel, MotionOptions, Other, SceneCollision, State};
use planner::scene::task::{BreakParams, Region, Step};
use planner::scene::{load_scene, parse_scene, Scene};
use tasks::guided::GuideOptions;
use tasks::steps::break_off::tip_part_inside;
use tasks::steps::{plan_step, plan_steps, Context, Holding, Progress, Segment, StepPlan, PRESS_TOLERANCE};

const CLINIC: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../scenes/clinic.yaml");

fn clinic() -> Scene {
    load_scene(CLINIC).unwrap_or_else(|e| panic!("{e}"))
}

/// Plans the clinic's steps up to and including `upto` (1-based), with the break at `break_deg`.
fn plan_upto(scene: &Scene, col: &SceneCollision, upto: usize, break_deg: f64) -> Vec<StepPlan> {
    let ctx = Context::new(scene, col, GuideOptions::default()).expect("context");
    let mut steps = scene.task.clone();
    for s in &mut steps {
        if let Step::Break(b) = s {
            b.angle = break_deg.to_radians();
        }
    }
    steps.truncate(upto);
    plan_steps(&ctx, &steps).unwrap_or_else(|e| panic!("{e}"))
}

/// Re-runs the certified check on every consecutive pair of a segment.
fn recheck(model: &CollisionModel, ctx: &Context, seg: &Segment) {
    for (i, w) in seg.states.windows(2).enumerate() {
        let m = model.check_motion(&w[0], &w[1], ctx.attached(seg.holding), &seg.allowed, &MotionOptions::default());
        assert!(m.free, "{}: motion {} is not free: {:?}", seg.label, i + 1, m.failure);
    }
}

fn tip_at(ctx: &Context, s: &State) -> (Point3<f64>, nalgebra::Unit<nalgebra::Vector3<f64>>) {
    ctx.guide.pose_at(&ctx.swab_tip(), s)
}

#[test]
fn insertion_is_guided_along_the_corridor_and_certified_free() {
    let scene = clinic();
    let col = SceneCollision::new(&scene).expect("collision model");
    let plans = plan_upto(&scene, &col, 2, 30.0);
    let ctx = Context::new(&scene, &col, GuideOptions::default()).expect("context");
    let insert = &plans[1];
    assert_eq!(insert.step.kind().name(), "insert");
    assert_eq!(insert.segments.len(), 1);
    let seg = &insert.segments[0];
    // No contact at all: the scene's margin for every pair.
    assert!(seg.allowed.entries().is_empty());
    assert_eq!(seg.allowed.margin(), scene.margin);
    recheck(&col.model, &ctx, seg);
    let lm = &scene.head.landmarks;
    let axis = lm.corridor_direction.into_inner();
    let off_axis = |p: &Point3<f64>| {
        let v = p - lm.mouth_centre;
        (v - axis * v.dot(&axis)).norm()
    };
    // The tip on the corridor's axis, between waypoints too (straight-line motions in angles).
    let mut depth_prev = f64::NEG_INFINITY;
    for w in seg.states.windows(2) {
        for t in [0.0, 0.25, 0.5, 0.75] {
            let (p, a) = tip_at(&ctx, &State::lerp(&w[0], &w[1], t));
            assert!(off_axis(&p) < 0.1, "tip {:.3} mm off the corridor axis", off_axis(&p));
            assert!(a.angle(&lm.corridor_direction).to_degrees() < 0.3);
        }
        let depth = (tip_at(&ctx, &w[1]).0 - lm.mouth_centre).dot(&axis);
        assert!(depth > depth_prev, "the tip moves inward monotonically");
        depth_prev = depth;
    }
    let (first, last) = (&seg.states[0], &seg.states[seg.states.len() - 1]);
    assert!(((tip_at(&ctx, first).0 - lm.mouth_centre).dot(&axis) + 30.0).abs() < 0.1, "starts 30 mm before the mouth");
    let wall_gap = lm.corridor_length - (tip_at(&ctx, last).0 - lm.mouth_centre).dot(&axis);
    let want = scene.margin + tasks::steps::WALL_GAP;
    assert!((wall_gap - want).abs() < 0.05, "ends {wall_gap:.2} mm short of the wall, not {want}");
    // With the stage the robot stays (nearly) straight: the stage does the insertion.
    for s in &seg.states {
        assert!(s.angles().iter().all(|a| a.abs() < 0.1f64.to_radians()), "robot bends: {:?}", s.angles());
    }
    let travel = last.stage() - first.stage();
    assert!((travel - (lm.corridor_length + 30.0 - wall_gap)).abs() < 0.5, "stage travel {travel:.1} mm");
    assert_eq!(insert.entry.as_ref(), Some(first));
}

#[test]
fn strokes_touch_only_the_target_with_the_tip_to_about_the_press_depth() {
    let scene = clinic();
    let col = SceneCollision::new(&scene).expect("collision model");
    let plans = plan_upto(&scene, &col, 3, 30.0);
    let ctx = Context::new(&scene, &col, GuideOptions::default()).expect("context");
    let sample = &plans[2];
    let press = match &sample.step {
        Step::Sample(p) => p.press_depth,
        other => panic!("{other:?}"),
    };
    let mut deepest = std::collections::BTreeMap::new();
    for seg in &sample.segments {
        recheck(&col.model, &ctx, seg);
        let entries = seg.allowed.entries();
        if entries.is_empty() {
            assert!(seg.label.starts_with("approach") || seg.label.starts_with("return"), "{}", seg.label);
            continue;
        }
        // The region wiped and, for a tonsil, its pillar (`Region::wiped_groups`), each the tip
        // only, with the press's allowance.
        let region = Region::ALL.into_iter().find(|r| seg.label.contains(r.name())).expect("a region's segment");
        let mut groups: Vec<&str> = entries.iter().map(|e| e.group.as_str()).collect();
        groups.sort_unstable();
        let mut wiped = region.wiped_groups().to_vec();
        wiped.sort_unstable();
        assert_eq!(groups, wiped, "{}", seg.label);
        for e in entries {
            assert_eq!(e.part, planner::collision::PartId::SwabTip, "only the tip may touch");
            assert!((e.max_penetration - (press + PRESS_TOLERANCE)).abs() < 1e-12);
        }
        let e = entries.iter().find(|e| e.group == region.name()).expect("the region itself");
        for s in &seg.states {
            // Every other pair keeps the margin; the allowed one stays within its allowance.
            let c = col.model.clearance(s, Some(&col.swab), &seg.allowed);
            assert!(c.margin_ok && c.distance >= scene.margin, "{}: {:?}", seg.label, c.closest);
            assert!(c.allowed_slack >= 0.0);
            // Without the allowance, the only pair inside the margin is the tip on its target.
            let bare = col.model.clearance(s, Some(&col.swab), &col.touch_nothing);
            if bare.distance < scene.margin {
                let pair = bare.closest.as_ref().expect("a closest pair");
                assert_eq!(pair_names(pair), ["swab_tip".to_string(), e.group.clone()], "{}", seg.label);
                assert!(matches!(pair.other, Other::Obstacle { .. }));
                assert!(-bare.distance <= press + PRESS_TOLERANCE, "{}: {:.2} mm deep", seg.label, -bare.distance);
                let d = deepest.entry(e.group.clone()).or_insert(f64::NEG_INFINITY);
                *d = f64::max(*d, -bare.distance);
            }
        }
    }
    assert_eq!(deepest.len(), 3, "all three regions touched: {deepest:?}");
    for (region, d) in &deepest {
        assert!(*d > press - 0.3 && *d <= press + PRESS_TOLERANCE, "{region}: pressed {d:.2} mm for {press} mm");
    }
    // Three strokes per region, and back on the corridor at the end.
    let strokes = sample.segments.iter().filter(|s| s.label.starts_with("stroke ") && !s.label.contains('(')).count();
    assert_eq!(strokes, 3 * 4, "3 passes + the closing half pass per region, 3 regions");
    let (p0, _) = tip_at(&ctx, &plans[1].end);
    let (p1, _) = tip_at(&ctx, &sample.end);
    assert!((p1 - p0).norm() < 0.05);
}

#[test]
fn retraction_mirrors_the_insertion_and_is_certified() {
    let scene = clinic();
    let col = SceneCollision::new(&scene).expect("collision model");
    let plans = plan_upto(&scene, &col, 4, 30.0);
    let ctx = Context::new(&scene, &col, GuideOptions::default()).expect("context");
    let (ins, ret) = (&plans[1].segments[0], &plans[3].segments[0]);
    assert!(ret.allowed.entries().is_empty());
    recheck(&col.model, &ctx, ret);
    assert_eq!(ins.states.len(), ret.states.len());
    for (a, b) in ins.states.iter().rev().zip(&ret.states) {
        let da = a.angles().iter().zip(b.angles()).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
        assert!(da < 1e-5 && (a.stage() - b.stage()).abs() < 1e-3, "retract leaves the insertion's path");
    }
}

#[test]
fn tube_puts_the_break_point_at_the_rim_with_the_tip_inside() {
    let scene = clinic();
    let col = SceneCollision::new(&scene).expect("collision model");
    let plans = plan_upto(&scene, &col, 5, 30.0);
    let ctx = Context::new(&scene, &col, GuideOptions::default()).expect("context");
    let tube = &plans[4];
    let seg = &tube.segments[0];
    assert!(seg.allowed.entries().is_empty(), "no contact with the tube at all");
    recheck(&col.model, &ctx, seg);
    let t = &scene.tube;
    let up = t.axis.into_inner();
    let (b, _) = ctx.guide.pose_at(&ctx.break_point(), &tube.end);
    let (e, a) = tip_at(&ctx, &tube.end);
    assert!((b - t.rim_centre).dot(&up).abs() < 0.05, "break point level with the rim");
    assert!(a.angle(&-t.axis).to_degrees() < 0.3, "swab down the tube's axis");
    let h = (e - t.rim_centre).dot(&up);
    let radial = ((e - t.rim_centre) - up * h).norm();
    assert!(h < 0.0 && -h < t.inner_depth - t.bottom_clearance + 1e-6 && radial < 0.1, "tip inside the tube");
    tip_part_inside(t, &b, &e, scene.swab.shaft_radius, scene.swab.tip_radius, scene.swab.tip_length).expect("inside");
    // Every state on the way down: the swab on the axis.
    for s in &seg.states {
        let (p, _) = tip_at(&ctx, s);
        let v = p - t.rim_centre;
        assert!((v - up * v.dot(&up)).norm() < 0.1);
    }
}

#[test]
fn break_bends_at_the_break_point_and_leaves_the_tip_in_the_tube() {
    let scene = clinic();
    let col = SceneCollision::new(&scene).expect("collision model");
    // 20°, a smaller bend than the default 30° (which has its own test below).
    let plans = plan_upto(&scene, &col, 6, 20.0);
    let ctx = Context::new(&scene, &col, GuideOptions::default()).expect("context");
    let br = &plans[5];
    assert_eq!(br.holding_after, Holding::Handle);
    assert_eq!(br.segments.len(), 2);
    for seg in &br.segments {
        recheck(&col.model, &ctx, seg);
        assert!(seg.allowed.entries().iter().all(|e| e.group == "tube" && e.max_penetration <= 1.0));
    }
    let (lean, bend) = (&br.segments[0], &br.segments[1]);
    assert_eq!(bend.holding, Holding::Handle);
    let (b1, e1) = br.left_in_tube.expect("the tip part");
    let t = &scene.tube;
    tip_part_inside(t, &b1, &e1, scene.swab.shaft_radius, scene.swab.tip_radius, scene.swab.tip_length)
        .expect("tip part in the bore");
    let lean_end = lean.states.last().expect("states");
    let (_, a0) = ctx.guide.pose_at(&ctx.break_point(), lean_end);
    for s in &bend.states {
        let (b, _) = ctx.guide.pose_at(&ctx.break_point(), s);
        assert!((b - b1).norm() < 0.06, "the break point stays at the rim");
    }
    let (_, a1) = ctx.guide.pose_at(&ctx.break_point(), &br.end);
    assert!((a0.angle(&a1).to_degrees() - 20.0).abs() < 0.3, "bent by {:.2}°", a0.angle(&a1).to_degrees());
    // The handle part bends away from the tip part's axis by the break angle.
    let tip_axis = (e1 - b1).normalize();
    assert!((a1.angle(&tip_axis).to_degrees() - 20.0).abs() < 0.3);
}

#[test]
fn clinic_layout_has_room_for_the_default_30_degree_break() {
    // The stage's 400 mm travel leaves room for the lever (see the scene's comments).
    let scene = clinic();
    let col = SceneCollision::new(&scene).expect("collision model");
    let plans = plan_upto(&scene, &col, 6, 30.0);
    assert_eq!(plans[5].holding_after, Holding::Handle);
}

#[test]
fn a_60_degree_break_is_beyond_the_robot_and_says_why() {
    let scene = clinic();
    let col = SceneCollision::new(&scene).expect("collision model");
    let ctx = Context::new(&scene, &col, GuideOptions::default()).expect("context");
    let mut steps = scene.task.clone();
    for s in &mut steps {
        if let Step::Break(b) = s {
            b.angle = 60f64.to_radians();
        }
    }
    let err = plan_steps(&ctx, &steps).expect_err("60° is beyond the robot here");
    assert_eq!((err.index, err.kind), (6, "break"));
    let msg = err.to_string();
    assert!(msg.contains("no lever direction works") && msg.contains("at its limit"), "{msg}");
}

#[test]
fn whole_task_with_a_20_degree_break_releases_over_the_bin_and_parks() {
    let scene = clinic();
    let col = SceneCollision::new(&scene).expect("collision model");
    let plans = plan_upto(&scene, &col, 8, 20.0);
    assert_eq!(plans.len(), 8);
    assert_eq!(plans[6].holding_after, Holding::Nothing);
    let start = col.start_state(&scene).expect("start");
    assert_eq!(plans[7].end, start);
}

#[test]
fn tube_out_of_reach_fails_at_the_tube_step() {
    let text = std::fs::read_to_string(CLINIC).expect("clinic text");
    let moved = text.replace("pose: { position: [491.8, 0, 868.4] }", "pose: { position: [491.8, 700, 868.4] }");
    assert_ne!(moved, text, "the tube's pose line is in the clinic file");
    let scene = parse_scene(&moved, std::path::Path::new(CLINIC)).unwrap_or_else(|e| panic!("{e}"));
    let col = SceneCollision::new(&scene).expect("collision model");
    let ctx = Context::new(&scene, &col, GuideOptions::default()).expect("context");
    let steps = scene.task.clone();
    let err = plan_steps(&ctx, &steps).expect_err("tube out of reach");
    assert_eq!((err.index, err.kind), (5, "tube"), "{err}");
    let msg = err.to_string();
    assert!(msg.contains("step 5 (`tube`)") && msg.contains("tube is out of reach"), "{msg}");
}

#[test]
fn a_step_out_of_order_says_what_is_missing() {
    let scene = clinic();
    let col = SceneCollision::new(&scene).expect("collision model");
    let ctx = Context::new(&scene, &col, GuideOptions::default()).expect("context");
    let start = col.start_state(&scene).expect("start");
    let mut p = Progress { state: start, holding: Holding::Nothing, insertion: None };
    let err = plan_step(&ctx, &mut p, 1, &Step::Insert(Default::default())).expect_err("no swab");
    assert!(err.to_string().contains("grasp one first"), "{err}");
    let err = plan_step(&ctx, &mut p, 1, &Step::Break(BreakParams::default())).expect_err("no swab");
    assert!(err.to_string().starts_with("step 1 (`break`)"), "{err}");
}

#[test]
fn grasp_descends_empty_handed_and_lifts_the_swab_out_of_the_holder() {
    let scene = clinic();
    let col = SceneCollision::new(&scene).expect("collision model");
    let plans = plan_upto(&scene, &col, 1, 30.0);
    let ctx = Context::new(&scene, &col, GuideOptions::default()).expect("context");
    let grasp = &plans[0];
    let (descend, lift) = (&grasp.segments[0], &grasp.segments[1]);
    assert_eq!((descend.holding, lift.holding), (Holding::Nothing, Holding::Swab));
    assert!(descend.allowed.entries().is_empty());
    let e = &lift.allowed.entries()[0];
    assert_eq!((e.part, e.group.as_str()), (planner::collision::PartId::SwabTip, "holder"));
    recheck(&col.model, &ctx, descend);
    recheck(&col.model, &ctx, lift);
    // Gripped where the waiting swab's frame says, and lifted clear of the holder's top.
    let (tip0, _) = tip_at(&ctx, descend.states.last().expect("states"));
    let want = scene.holder.world_from_swab * scene.swab.tip_end();
    assert!((tip0 - want).norm() < 0.1, "grip off by {:.3} mm", (tip0 - want).norm());
    let (tip1, _) = tip_at(&ctx, &grasp.end);
    assert!(
        tip1.z > scene.holder.hole_top.z + scene.margin,
        "tip {:.1} mm over the top",
        tip1.z - scene.holder.hole_top.z
    );
    assert!(ctx.free(&grasp.end, Holding::Swab));
}
