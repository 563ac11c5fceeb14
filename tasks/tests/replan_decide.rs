//! The answers to head updates on the clinic plan (`Planner::replan`), each new plan checked by
//! the independent validator against the moved head, cases chosen so that the expected decision
//! is plain from the geometry:
//! - the head where it was: the plan is free (the validator says so), so it continues;
//! - the head 60 mm toward the robot while the swab, outside the mouth, speeds toward it on the
//!   free motion before the insertion: within 0.5 s it would come within the margin of the
//!   face, so the remainder is planned again (`replanned`), from a stop along the path;
//! - the head turned 2° (and 5°, the most followed) while the swab presses the posterior wall:
//!   the wall turns away under it, the plan is no longer proven and the swab is in the mouth,
//!   so the rest of the sampling is moved with the head (`reanchored`); checked by the
//!   validator and by forward kinematics: the moved strokes, seen from the moved head, lie on
//!   the planned ones seen from the planned head;
//! - the head 6 mm farther and turned 6°, more than re-anchoring follows: it backs out along
//!   the moved corridor and tries again (`retreat_and_retry`);
//! - the same with the scene's default uncertainty (5 mm of widening, more than the plan keeps
//!   inside the mouth): nothing is proven, not even the retreat or its escape, and the answer
//!   says why;
//! - the head come 0.8 mm onto the tip pressing the posterior wall: the escape, the retreat
//!   allowed that press.

mod support;

use kinematics::forward::base_from_tip;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion};
use planner::scene::PoseUncertainty;
use planner::scene::StepKind;
use tasks::replan::{Decision, HeadReport, NewPlan, Refusal, ReplanError, ReplanSettings};
use tasks::sequencer::{Phase, Procedure};
use tasks::validate::{validate_with_plan, validate_with_rules, Continues, ValidateOptions, ViolationKind};
use tasks::Planner;

fn planned() -> &'static (Planner, Procedure) {
    support::planned_clinic()
}

/// A report known exactly, of a still head: no widening.
fn exact() -> ReplanSettings {
    ReplanSettings { uncertainty: Some(PoseUncertainty::exact()), head_speed: 0.0, ..ReplanSettings::default() }
}

fn moved(planner: &Planner, d: [f64; 3], yaw_deg: f64) -> Isometry3<f64> {
    let turn = UnitQuaternion::from_euler_angles(0.0, 0.0, yaw_deg.to_radians());
    planner.head_pose() * Isometry3::from_parts(Translation3::new(d[0], d[1], d[2]), turn)
}

/// The new plan checked by the validator against the planner's (moved) head as continuing the
/// current plan at `at` (its first interval within every drive's limit from the current plan's
/// last before `at`): no violation, its first row the current plan's at `at`, and it ends at park.
fn check_new_plan(planner: &Planner, current: &Procedure, at: f64, plan: &Procedure) {
    let join = Continues::from_schedule(&current.schedule, at, current.period).expect("the join");
    let options = ValidateOptions { continues: Some(&join), ..ValidateOptions::default() };
    let report =
        validate_with_plan(planner.scene(), planner.collision(), plan, &plan.schedule, &options).expect("validates");
    // The face may have come nearer than the speed rule allows at the current speed: then only
    // the stop breaks it, while it brakes (every violation inside the stop, each slower than the
    // one before).
    let stop_end = plan.spans[0].t1;
    let mut last = f64::INFINITY;
    for v in &report.violations {
        assert!(v.kind == ViolationKind::FaceSpeed && v.t_end.is_some_and(|e| e <= stop_end + 1e-9), "{v:?}");
        let speed = v.value.expect("speed");
        assert!(speed <= last, "{v:?}: not braking");
        last = speed;
    }
    let first = &plan.schedule.rows[0];
    let k = current.period.nearest(at).expect("tick") as usize;
    let row = &current.schedule.rows[k];
    assert_eq!(first.t, 0.0);
    assert_eq!(
        (&first.angles, first.stage),
        (&row.angles, row.stage),
        "the new plan starts where the old one is at {at} s"
    );
    let last = plan.schedule.rows.last().expect("rows");
    let park = &planner.scene().start;
    assert!(last.angles.iter().zip(park).all(|(a, b)| (a - b).abs() < 1e-6), "ends at park: {:?}", last.angles);
}

#[test]
fn the_head_where_it_was_continues() {
    let (planner, procedure) = planned();
    for at in [1.0, 8.0, 16.0, 33.0] {
        let mut p = planner.clone();
        let r = p.replan(procedure, at, *planner.head_pose(), &exact()).expect("answer");
        assert_eq!(r.decision, Decision::Continue, "{at}: {}", r.reason());
        assert!(r.plan.is_none() && r.refused.is_empty());
        assert!((r.certified_until - (at + 0.5)).abs() < 1e-9, "{}", r.certified_until);
    }
}

#[test]
fn a_head_come_nearer_before_the_insertion_replans_the_remainder() {
    let (planner, procedure) = planned();
    let insert = procedure.step_interval(2).expect("insert");
    // On the free motion toward the mouth, 0.5 s before it would come within the margin of the
    // nearer face (from the step's start: the motion's timing moves with every change of the
    // time scaling, the geometry of the case does not).
    let at = insert.0 + 1.05;
    assert!(insert.0 < at && at < insert.1);
    let mut p = planner.clone();
    let settings = ReplanSettings::default();
    let r = p.replan(procedure, at, moved(planner, [60.0, 0.0, 0.0], 0.0), &settings).expect("answer");
    assert_eq!(r.decision, Decision::Replanned, "{}", r.reason());
    assert!(matches!(r.refused.as_slice(), [(Decision::Continue, Refusal::NotCertified { .. })]), "{:?}", r.refused);
    assert!(r.certified_until >= at + settings.horizon - 1e-9);
    let Some(NewPlan::Procedure(plan)) = &r.plan else { panic!("a procedure") };
    check_new_plan(&p, procedure, at, plan);
    // It stops first (the phase it stops in), then plans insert and every later step again.
    assert_eq!(plan.spans[0].phase, Phase::Step(planner::scene::task::StepKind::Insert));
    let kinds: Vec<_> = plan.steps.iter().map(|m| m.plan.index).collect();
    assert_eq!(kinds, (2..=8).collect::<Vec<_>>());
    // Its free motions keep the widening beyond the margin from the head: it certifies with it.
    let all = p.certify_remainder(plan, 0.0, 2.0, r.widening).expect("certify");
    assert!(all.holds(), "{:?}", all.failure);
}

/// The swab tip's position in the head's frame at each row of `plan` in `sample`, from `from`
/// (s) on, by forward kinematics.
fn tips_in_head(planner: &Planner, plan: &Procedure, from: f64) -> (Vec<Point3<f64>>, Vec<Point3<f64>>) {
    let scene = planner.scene();
    let model = &planner.collision().model;
    let swab = &planner.collision().swab;
    let tip_from_tool = scene.robot.tip_from_tool().copied().unwrap_or_else(Isometry3::identity);
    let head_from_world = planner.head_pose().inverse();
    let (mut in_head, mut in_world) = (Vec::new(), Vec::new());
    for s in plan.spans.iter().filter(|s| s.kind == StepKind::Sample && s.t1 > from) {
        for row in &plan.schedule.rows[s.ticks.0 as usize..=s.ticks.1 as usize] {
            if row.t < from {
                continue;
            }
            let stage = row.stage.unwrap_or(scene.start_stage);
            let world_from_tool = model.world_from_base_at(stage)
                * base_from_tip(&scene.robot, &row.angles).expect("angles")
                * tip_from_tool;
            let tip = world_from_tool * swab.tool_from_swab() * Point3::new(0.0, 0.0, swab.length());
            in_world.push(tip);
            in_head.push(head_from_world * tip);
        }
    }
    (in_head, in_world)
}

fn distance_to_polyline(p: &Point3<f64>, line: &[Point3<f64>]) -> f64 {
    line.windows(2)
        .map(|w| {
            let d = w[1] - w[0];
            let s = if d.norm_squared() > 0.0 { ((p - w[0]).dot(&d) / d.norm_squared()).clamp(0.0, 1.0) } else { 0.0 };
            (p - (w[0] + d * s)).norm()
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn a_slightly_turned_head_while_sampling_is_followed() {
    let (planner, procedure) = planned();
    let at = 16.0;
    let (old_in_head, old_in_world) = tips_in_head(planner, procedure, at);
    for yaw in [2.0, 5.0] {
        let mut p = planner.clone();
        let r = p.replan(procedure, at, moved(planner, [0.0; 3], yaw), &exact()).expect("answer");
        assert_eq!(r.decision, Decision::Reanchored, "{yaw}°: {}", r.reason());
        let refused: Vec<Decision> = r.refused.iter().map(|(d, _)| *d).collect();
        assert_eq!(refused, [Decision::Continue, Decision::Replanned]);
        assert!(matches!(r.refused[1].1, Refusal::InMouth));
        let Some(NewPlan::Procedure(plan)) = &r.plan else { panic!("a procedure") };
        check_new_plan(&p, procedure, at, plan);
        // After the stop and the move over to the moved path (the first two motions), every
        // sampling row's swab tip, seen from the moved head, is on the planned strokes seen
        // from the planned head (within the guided paths' 0.05 mm tolerance and the rows'
        // spacing), while in the world it moved with the head.
        let (new_in_head, new_in_world) = tips_in_head(&p, plan, plan.spans[2].t0);
        assert!(new_in_head.len() > 500, "{} rows", new_in_head.len());
        let off_path = new_in_head.iter().map(|q| distance_to_polyline(q, &old_in_head)).fold(0.0, f64::max);
        assert!(off_path < 0.1, "{yaw}°: {off_path} mm off the planned strokes in the head's frame");
        let moved_by = new_in_world.iter().map(|q| distance_to_polyline(q, &old_in_world)).fold(0.0, f64::max);
        assert!(moved_by > 1.0, "{yaw}°: the strokes moved only {moved_by} mm in the world");
        // The rest of the sampling keeps its strokes' timing: it takes as long as planned.
        let planned = procedure.step_interval(3).expect("sample").1 - at;
        let took = plan.step_interval(3).expect("sample").1;
        assert!(took >= planned && took < planned + 1.5, "{yaw}°: {took} s for {planned} s");
    }
}

#[test]
fn a_turned_head_while_sampling_backs_out_and_tries_again() {
    let (planner, procedure) = planned();
    // A state in the first stroke, from the sampling's start (see `replan::retreat`: the lift
    // off the target is proven only where the moved tonsil is not pressed beyond its
    // allowance, which holds at some states of the stroke and not at others).
    let at = procedure.step_interval(3).expect("sample").0 + 1.49;
    let mut p = planner.clone();
    let r = p.replan(procedure, at, moved(planner, [-6.0, 0.0, 0.0], 6.0), &exact()).expect("answer");
    assert_eq!(r.decision, Decision::RetreatAndRetry, "{}", r.reason());
    let refused: Vec<Decision> = r.refused.iter().map(|(d, _)| *d).collect();
    assert_eq!(refused, [Decision::Continue, Decision::Replanned, Decision::Reanchored]);
    assert!(matches!(r.refused[1].1, Refusal::InMouth));
    assert!(matches!(r.refused[2].1, Refusal::TooFar { turn_deg, .. } if (turn_deg - 6.0).abs() < 1e-6));
    let Some(NewPlan::Procedure(plan)) = &r.plan else { panic!("a procedure") };
    check_new_plan(&p, procedure, at, plan);
    // The way out of the mouth, then the task again from `insert` (step 2).
    assert!(plan.spans.iter().any(|s| s.phase == Phase::Retreat));
    assert_eq!(plan.steps.first().map(|m| m.plan.index), Some(2));
}

#[test]
fn the_default_uncertainty_in_the_mouth_leaves_nothing_proven() {
    let (planner, procedure) = planned();
    let mut p = planner.clone();
    let e = p.replan(procedure, 16.0, moved(planner, [0.0; 3], 5.0), &ReplanSettings::default()).expect_err("none");
    let ReplanError::NoRetreat { refused } = e else { panic!("{e}") };
    let order: Vec<Decision> = refused.iter().map(|(d, _)| *d).collect();
    // The retreat, then the escape (the widening, 5 mm, leaves the state within the margin of
    // the grown head), which finds no way out either.
    assert_eq!(
        order,
        [
            Decision::Continue,
            Decision::Replanned,
            Decision::Reanchored,
            Decision::RetreatAndRetry,
            Decision::Abort,
            Decision::Abort
        ]
    );
    assert!(refused[5].1.to_string().contains("escap"), "{}", refused[5].1);
}

#[test]
fn bad_updates_are_errors_and_leave_the_plan_alone() {
    let (planner, procedure) = planned();
    let end = procedure.schedule.duration();
    let mut p = planner.clone();
    let home = *planner.head_pose();
    for at in [end + 1.0, -1.0, f64::NAN] {
        assert!(matches!(p.replan(procedure, at, home, &exact()), Err(ReplanError::OutsideSchedule { .. })), "{at}");
    }
    let mut nan = home;
    nan.translation.x = f64::NAN;
    assert!(matches!(p.replan(procedure, 1.0, nan, &exact()), Err(ReplanError::Pose(_))));
    assert_eq!(p.head_pose(), &home, "a bad pose moves nothing");
    let bad = ReplanSettings { latency: -1.0, ..exact() };
    assert!(matches!(p.replan(procedure, 1.0, home, &bad), Err(ReplanError::Settings(_))));
    let bad = ReplanSettings { horizon: 0.0, ..exact() };
    assert!(matches!(p.replan(procedure, 1.0, home, &bad), Err(ReplanError::Settings(_))));
}

/// The clinic scene loaded from its file with `head.mouth.height` set to `opening`: the
/// loader's own head at that opening (its error when it refuses it).
fn loaded_with_opening(opening: f64) -> Result<Planner, String> {
    let path = support::repo_root().join("scenes/clinic.yaml");
    let text = std::fs::read_to_string(&path).expect("clinic.yaml");
    let mut doc: serde_yaml::Value = serde_yaml::from_str(&text).expect("yaml");
    let head = doc.get_mut("head").and_then(|h| h.as_mapping_mut()).expect("head block");
    let mut mouth = serde_yaml::Mapping::new();
    mouth.insert("height".into(), opening.into());
    head.insert("mouth".into(), mouth.into());
    let text = serde_yaml::to_string(&doc).expect("yaml");
    let scene = planner::scene::parse_scene(&text, &path).map_err(|e| e.to_string())?;
    Planner::from_scene(scene).map_err(|e| e.to_string())
}

fn head_solids(p: &Planner) -> Vec<(String, Isometry3<f64>, planner::geometry::Shape)> {
    p.scene()
        .solids
        .iter()
        .filter(|s| s.rig == planner::geometry::Rig::Head)
        .map(|s| (s.name.clone(), s.world_from_shape, s.shape.clone()))
        .collect()
}

#[test]
fn a_mouth_opened_otherwise_is_the_loaders_head_at_that_opening() {
    let (planner, procedure) = planned();
    let (mut fits, mut small) = (0, 0);
    for opening in [40.0, 33.0, 30.0, 28.0, 25.0] {
        let mut p = planner.clone();
        let fit = p.set_mouth_opening(opening).expect("rebuilt");
        assert_eq!(p.scene().head.params.mouth.height.0, opening);
        match loaded_with_opening(opening) {
            Ok(loaded) => {
                fits += 1;
                assert_eq!(fit, tasks::MouthFit::Fits, "{opening} mm: the loader takes it");
                assert_eq!(head_solids(&p), head_solids(&loaded), "{opening} mm");
                let (a, b) = (&p.scene().head.landmarks, &loaded.scene().head.landmarks);
                assert!((a.tonsil_left.point - b.tonsil_left.point).norm() < 1e-9);
                assert!((a.posterior_wall.point - b.posterior_wall.point).norm() < 1e-9);
                // The reshaped world answers as the loader's: the clearance of the plan's rows
                // with each phase's rules (the running plan's tables still fit the world).
                let rows = &procedure.schedule.rows;
                for row in rows.iter().step_by(97) {
                    let phase = procedure.phase_at(row.t).expect("phase");
                    let (holding, table) = &procedure.phases[&phase];
                    assert!(table.belongs_to(p.collision().model.world()), "the plan's table fits the world");
                    let state = p.collision().model.state(&row.angles, row.stage.unwrap_or(0.0)).expect("state");
                    let mine = p.collision().model.clearance(&state, holding.part(p.collision()), table).distance;
                    let theirs = loaded.collision().model.allowed_contacts(2.0, table.entries().to_vec()).expect("t");
                    let other = loaded.collision().model.clearance(&state, holding.part(loaded.collision()), &theirs);
                    assert!(
                        (mine - other.distance).abs() < 1e-4,
                        "{opening} mm at {} s: {mine} vs {}",
                        row.t,
                        other.distance
                    );
                }
            }
            Err(e) => {
                small += 1;
                assert!(e.contains("mouth.height") && e.contains("uvula"), "{e}");
                assert!(matches!(fit, tasks::MouthFit::TooSmall(_)), "{opening} mm: the loader refuses it: {e}");
            }
        }
    }
    assert!(fits >= 2 && small >= 1, "both cases are exercised: {fits} fit, {small} too small");
}

#[test]
fn a_turned_head_closing_its_mouth_while_sampling_is_not_reanchored() {
    // The same 2° as `a_slightly_turned_head_while_sampling_is_followed`, which re-anchors;
    // with the mouth closed from 45 to 40 mm the strokes' shape changed: out and in again.
    let (planner, procedure) = planned();
    let at = 16.0;
    let mut p = planner.clone();
    let report = HeadReport { world_from_head: moved(planner, [0.0; 3], 2.0), mouth_opening: Some(40.0) };
    let r = p.replan(procedure, at, report, &exact()).expect("answer");
    assert_eq!(r.decision, Decision::RetreatAndRetry, "{}", r.reason());
    assert!(
        matches!(r.refused[2], (Decision::Reanchored, Refusal::MouthChanged { from_mm, to_mm }) if from_mm == 45.0 && to_mm == 40.0),
        "{:?}",
        r.refused
    );
    assert_eq!(p.scene().head.params.mouth.height.0, 40.0, "the planner keeps the reported mouth");
    let Some(NewPlan::Procedure(plan)) = &r.plan else { panic!("a procedure") };
    // Checked against the 40 mm head, by a loader-built world (a second model of it).
    check_new_plan(&p, procedure, at, plan);
    let mut loaded = loaded_with_opening(40.0).expect("40 mm loads");
    loaded.set_head_pose(*p.head_pose()).expect("pose");
    let report = validate_with_rules(
        loaded.scene(),
        loaded.collision(),
        &plan.schedule,
        &resolved(&plan.phases, loaded.collision()),
        &ValidateOptions {
            continues: Some(&Continues::from_schedule(&procedure.schedule, at, procedure.period).expect("join")),
            ..ValidateOptions::default()
        },
    )
    .expect("validates");
    assert!(
        report.violations.iter().all(|v| v.kind == ViolationKind::FaceSpeed),
        "{:?}",
        report.violations.iter().map(|v| v.kind).collect::<Vec<_>>()
    );
    assert_eq!(plan.steps.first().map(|m| m.plan.index), Some(2), "the task again from insert");
}

/// `rules` resolved again against another world (the tables' entries, the same margin).
fn resolved(
    rules: &tasks::validate::PhaseRules,
    c: &planner::collision::SceneCollision,
) -> tasks::validate::PhaseRules {
    rules
        .iter()
        .map(|(phase, (h, t))| {
            (*phase, (*h, c.model.allowed_contacts(t.margin(), t.entries().to_vec()).expect("table")))
        })
        .collect()
}

#[test]
fn a_mouth_too_small_before_the_insertion_aborts() {
    // The head come 60 mm nearer as in
    // `a_head_come_nearer_before_the_insertion_replans_the_remainder`, a little later (the swab
    // nearer the face: the plan is no longer proven), and the mouth closed to 25 mm: the gap
    // under the uvula (2.5 mm) no longer takes the swab tip with the margin (7 mm), so nothing
    // is planned into it: the retreat to park.
    let (planner, procedure) = planned();
    let at = 5.2;
    let mut p = planner.clone();
    let report = HeadReport { world_from_head: moved(planner, [60.0, 0.0, 0.0], 0.0), mouth_opening: Some(25.0) };
    let r = p.replan(procedure, at, report, &ReplanSettings::default()).expect("answer");
    assert_eq!(r.decision, Decision::Abort, "{}", r.reason());
    assert!(
        matches!(&r.refused[1], (Decision::Replanned, Refusal::MouthTooSmall { opening_mm, .. }) if *opening_mm == 25.0),
        "{:?}",
        r.refused
    );
    let Some(NewPlan::Retreat(retreat)) = &r.plan else { panic!("the retreat") };
    // The retreat checked against the closed mouth by the validator.
    let rules = procedure.continuation_rules(at, &p.collision().touch_nothing).expect("rules");
    let join = Continues::from_schedule(&procedure.schedule, at, procedure.period).expect("join");
    let options = ValidateOptions { continues: Some(&join), ..ValidateOptions::default() };
    let report = validate_with_rules(p.scene(), p.collision(), &retreat.schedule, &rules, &options).expect("validates");
    assert!(
        report.violations.iter().all(|v| v.kind == ViolationKind::FaceSpeed),
        "{:?}",
        report.violations.iter().map(|v| v.kind).collect::<Vec<_>>()
    );
}

#[test]
fn a_mouth_closed_far_from_the_swab_continues_and_onto_it_leaves_nothing_proven() {
    let (planner, procedure) = planned();
    let home = *planner.head_pose();
    let closed = HeadReport { world_from_head: home, mouth_opening: Some(10.0) };
    // At the holder (1 s) and at the tube (33 s) a closed mouth changes nothing near the robot.
    for at in [1.0, 33.0] {
        let mut p = planner.clone();
        let r = p.replan(procedure, at, closed, &exact()).expect("answer");
        assert_eq!(r.decision, Decision::Continue, "{at}: {}", r.reason());
    }
    // Sampling (16 s), the tongue rises 17.5 mm onto the swab: no motion is proven.
    let mut p = planner.clone();
    let e = p.replan(procedure, 16.0, closed, &exact()).expect_err("nothing proven");
    let ReplanError::NoRetreat { refused } = e else { panic!("{e}") };
    assert!(
        matches!(&refused[0], (Decision::Continue, Refusal::NotCertified { failure: Some(f), .. }) if f.pair.as_ref().is_some_and(|[_, b]| b.contains("tongue"))),
        "{:?}",
        refused[0]
    );
    assert!(matches!(refused[3].1, Refusal::MouthTooSmall { .. }), "{:?}", refused[3]);
}

#[test]
fn a_bad_mouth_opening_changes_nothing() {
    let (planner, procedure) = planned();
    let mut p = planner.clone();
    let moved_head = moved(planner, [1.0, 0.0, 0.0], 0.0);
    for bad in [f64::NAN, 0.0, -3.0, f64::INFINITY] {
        let report = HeadReport { world_from_head: moved_head, mouth_opening: Some(bad) };
        let e = p.replan(procedure, 1.0, report, &exact()).expect_err("refused");
        assert!(matches!(e, ReplanError::Pose(tasks::PlannerError::MouthOpening(_))), "{bad}: {e}");
        assert_eq!(p.head_pose(), planner.head_pose(), "{bad}: the pose is not taken");
        assert_eq!(p.scene().head.params.mouth.height.0, 45.0);
    }
}

/// The escape (`tasks::replan`): the head come 0.8 mm toward the swab, along the posterior
/// wall's normal, while the tip presses the wall 1 mm deep: it now presses 1.8 mm, beyond the
/// contact's allowance (1 mm + 0.5), so no motion from there keeps it (the plan, the
/// re-anchored one, the way out and the ordinary retreat are all refused at their first
/// motion); the answer is the retreat allowed the state's press plus 0.1 mm, 0.4 mm deeper (the
/// wall is a flat face, so the arithmetic is the geometry's), the margin kept. The validator,
/// given the escape's rules, finds the retreat free against the moved head.
#[test]
fn a_head_come_onto_the_pressing_tip_escapes_allowed_that_press() {
    let (planner, procedure) = planned();
    let model = &planner.collision().model;
    let lm = &planner.scene().head.landmarks;
    // A state of the wall's strokes pressing its full 1 mm (contacts.csv's press).
    let (sample, _) = procedure.step_interval(3).expect("sample");
    let k = procedure
        .schedule
        .rows
        .iter()
        .position(|r| {
            r.t > sample && {
                let s = model.state(&r.angles, r.stage.unwrap_or(0.0)).expect("state");
                let c = model.clearance(&s, Some(&planner.collision().swab), &planner.collision().touch_nothing);
                c.distance < -0.999
            }
        })
        .expect("a full press");
    let at = procedure.schedule.rows[k].t;
    let s =
        model.state(&procedure.schedule.rows[k].angles, procedure.schedule.rows[k].stage.unwrap_or(0.0)).expect("s");
    let bare = model.clearance(&s, Some(&planner.collision().swab), &planner.collision().touch_nothing);
    let pair = bare.closest.as_ref().map(planner::collision::pair_names).expect("pair");
    assert_eq!(pair[1], "posterior_wall", "{pair:?}");
    let press = -bare.distance;
    let n = lm.posterior_wall.normal.into_inner();
    let onto = Translation3::from(n * 0.8) * planner.head_pose();
    let mut p = planner.clone();
    let r = p.replan(procedure, at, onto, &exact()).expect("answer");
    assert_eq!(r.decision, Decision::Abort, "{}", r.reason());
    let e = r.escape.expect("an escape");
    let want = press + 0.8 - (1.0 + tasks::steps::PRESS_TOLERANCE) + tasks::replan::ESCAPE_SLACK_MM;
    assert!((e.deeper - want).abs() < 0.02, "{} mm deeper, {want} by hand", e.deeper);
    assert_eq!((e.margin, r.margin), (planner.scene().margin, planner.scene().margin));
    let Some(NewPlan::Retreat(retreat)) = &r.plan else { panic!("the retreat") };
    let rules = procedure.continuation_rules(at, &p.collision().touch_nothing).expect("rules");
    let rules = tasks::replan::loosened(p.collision(), &rules, e.margin, e.deeper).expect("loosened");
    let join = Continues::from_schedule(&procedure.schedule, at, procedure.period).expect("join");
    let options = ValidateOptions { continues: Some(&join), ..ValidateOptions::default() };
    let report = validate_with_rules(p.scene(), p.collision(), &retreat.schedule, &rules, &options).expect("validates");
    assert!(report.violations.is_empty(), "{:?}", report.violations);
    // Without the escape's rules the validator sees the press beyond the allowance.
    let plain = procedure.continuation_rules(at, &p.collision().touch_nothing).expect("rules");
    let report = validate_with_rules(p.scene(), p.collision(), &retreat.schedule, &plain, &options).expect("validates");
    assert!(report.violations.iter().any(|v| v.kind == ViolationKind::Allowance), "{:?}", report.violations);
}
