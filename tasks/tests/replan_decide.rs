//! The answers to head updates on the clinic plan (`Planner::replan`), each new plan checked by
//! the independent validator against the moved head, cases chosen so that the expected decision
//! is plain from the geometry:
//! - the head where it was: the plan is free (the validator says so), so it continues;
//! - the head 60 mm toward the robot while the swab, outside the mouth, speeds toward it on the
//!   free motion before the insertion: within 0.5 s it would come within the margin of the
//!   face, so the remainder is planned again (`replanned`), from a stop along the path;
//! - the head turned 5° while the swab presses the posterior wall: the wall turns away under
//!   it, the plan is no longer proven and the swab is in the mouth, so it backs out along the
//!   moved corridor and tries again (`retreat_and_retry`);
//! - the same with the scene's default uncertainty (4 mm of widening, more than the plan keeps
//!   inside the mouth): nothing is proven, not even the retreat, and the answer says why.

mod support;

use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use planner::scene::PoseUncertainty;
use tasks::replan::{Decision, NewPlan, Refusal, ReplanError, ReplanSettings};
use tasks::sequencer::{Phase, Procedure};
use tasks::validate::{validate_with_plan, Continues, ValidateOptions, ViolationKind};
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
    let at = 4.89;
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

#[test]
fn a_turned_head_while_sampling_backs_out_and_tries_again() {
    let (planner, procedure) = planned();
    let at = 16.0;
    let mut p = planner.clone();
    let r = p.replan(procedure, at, moved(planner, [0.0; 3], 5.0), &exact()).expect("answer");
    assert_eq!(r.decision, Decision::RetreatAndRetry, "{}", r.reason());
    let refused: Vec<Decision> = r.refused.iter().map(|(d, _)| *d).collect();
    assert_eq!(refused, [Decision::Continue, Decision::Replanned, Decision::Reanchored]);
    assert!(matches!(r.refused[1].1, Refusal::InMouth));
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
    assert_eq!(
        order,
        [Decision::Continue, Decision::Replanned, Decision::Reanchored, Decision::RetreatAndRetry, Decision::Abort]
    );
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
