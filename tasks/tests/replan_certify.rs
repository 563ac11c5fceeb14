//! Whether the clinic plan is still certified once the head moved (`Planner::certify_remainder`):
//! against the head where it was planned for, with the head grown up to what the head's
//! nearest pair (inside the mouth) leaves, and against heads moved by amounts whose effect is plain from the
//! geometry (the grasp happens at the tray, far from the head; 40 mm toward the robot puts the
//! face where the swab enters).

mod support;

use nalgebra::Translation3;
use planner::collision::{AllowedContact, AllowedContacts, FailureReason, PartId};
use planner::scene::{PoseUncertainty, HEAD_MESH_GROUP, HEAD_REGIONS};
use tasks::replan::CertifyError;
use tasks::sequencer::Procedure;
use tasks::validate::{validate_with_plan, ValidateOptions};
use tasks::Planner;

fn planned() -> &'static (Planner, Procedure) {
    support::planned_clinic()
}

/// The independent validator's smallest clearance of the whole schedule and where.
fn validator_min(planner: &Planner, procedure: &Procedure) -> (f64, f64) {
    let options = ValidateOptions::default();
    let report = validate_with_plan(planner.scene(), planner.collision(), procedure, &procedure.schedule, &options)
        .expect("validates");
    let m = report.summary.min_clearance.expect("motions");
    (m.mm, m.t)
}

/// The smallest clearance of the head's pairs over the plan's rows, with each row's phase rules
/// (the head alone: every other group may be touched), and where: measured row by row, not by
/// the certification under test.
fn head_min(planner: &Planner, procedure: &Procedure) -> (f64, f64) {
    let model = &planner.collision().model;
    let world = model.world();
    let others: Vec<String> =
        world.groups().filter(|g| !HEAD_REGIONS.contains(g) && *g != HEAD_MESH_GROUP).map(String::from).collect();
    let parts: Vec<PartId> =
        (0..PartId::count(model.dof())).filter_map(|i| PartId::from_index(i, model.dof())).collect();
    let mut least = (f64::INFINITY, 0.0);
    for row in &procedure.schedule.rows {
        let (holding, rules) = &procedure.phases[&procedure.phase_at(row.t).expect("a phase")];
        let mut entries = rules.entries().to_vec();
        for g in &others {
            for &p in &parts {
                if !entries.iter().any(|e| e.part == p && &e.group == g) {
                    entries.push(AllowedContact::new(p, g.clone(), 1e3));
                }
            }
        }
        let head_only = AllowedContacts::new(world, model.dof(), rules.margin(), entries).expect("table");
        let state = model.state(&row.angles, row.stage.unwrap_or(0.0)).expect("state");
        let c = model.clearance(&state, holding.part(planner.collision()), &head_only);
        if c.distance < least.0 {
            least = (c.distance, row.t);
        }
    }
    least
}

#[test]
fn the_unmoved_plan_holds_up_to_the_margin_the_head_leaves() {
    let (planner, procedure) = planned();
    let end = procedure.schedule.duration();
    let all = planner.certify_remainder(procedure, 0.0, end, 0.0).expect("certify");
    assert!(all.holds(), "{:?}", all.failure);
    assert_eq!(all.certified_until, end);
    assert_eq!(all.motions, procedure.schedule.rows.len() - 1);
    let (c, _) = validator_min(planner, procedure);
    assert!((all.min_clearance - c).abs() < 1e-9, "{} vs the validator's {c}", all.min_clearance);
    // Only the head grows: the slack is what its nearest pair leaves beyond the margin.
    let (h, t) = head_min(planner, procedure);
    let slack = h - planner.scene().margin;
    assert!(slack > 0.1, "{slack}");
    // Widened by a little less than the slack: still proven; a little more: not, at the latest
    // where the head's smallest clearance is (between rows it may dip a little lower).
    let below = planner.certify_remainder(procedure, 0.0, end, slack - 0.1).expect("certify");
    assert!(below.holds(), "{:?}", below.failure);
    let above = planner.certify_remainder(procedure, 0.0, end, slack + 0.1).expect("certify");
    let f = above.failure.as_ref().expect("fails");
    assert_eq!(f.reason, FailureReason::Margin, "{f:?}");
    assert!(f.t0 <= t && above.certified_until == f.t0, "{f:?} vs {t}");
}

/// The room the closed loop needs (issue 13): a report as exact as the simulation's camera, a
/// head at 30 mm/s and the oldest a 30 Hz report is while its answer runs (two frames and
/// 10 ms: 76.7 ms) widen the margin by 2.3 mm; the still plan certifies with it from start to
/// end, the mouth included (the insertion stops 4 mm beyond the margin short of the wall, and
/// the tonsil's pillar is wiped with it: `Region::wiped_groups`). With the default uncertainty
/// of the head file it does not (next test).
#[test]
fn an_exact_report_of_a_30_mm_s_head_certifies_the_whole_plan() {
    let (planner, procedure) = planned();
    let head = &planner.scene().head;
    let latency = tasks::simulate::LoopSettings::latency(30.0, 0.010);
    let w = PoseUncertainty::exact().widening(head.landmarks.corridor_length, 30.0, latency);
    assert!((w - 2.3).abs() < 1e-9, "{w}");
    let end = procedure.schedule.duration();
    let c = planner.certify_remainder(procedure, 0.0, end, w).expect("certify");
    assert!(c.holds(), "{:?}", c.failure);
}

#[test]
fn a_moved_head_breaks_the_motions_near_it_only() {
    let (planner, procedure) = planned();
    let home = *planner.head_pose();
    let insert = procedure.step_interval(2).expect("insert");
    let grasp = procedure.step_interval(1).expect("grasp");
    // 40 mm out of the mouth (the head frame's x), toward the robot.
    let mut toward = planner.clone();
    toward.set_head_pose(home * Translation3::new(40.0, 0.0, 0.0)).expect("pose");
    let c = toward.certify_remainder(procedure, insert.0, insert.1, 0.0).expect("certify");
    let f = c.failure.as_ref().expect("the insertion meets the moved face");
    assert!(f.t0 >= insert.0 && f.t1 <= insert.1, "{f:?}");
    // The grasp, at the tray, does not notice 5 mm.
    let mut shifted = planner.clone();
    shifted.set_head_pose(home * Translation3::new(0.0, 5.0, 0.0)).expect("pose");
    let g = shifted.certify_remainder(procedure, grasp.0, grasp.1, 0.0).expect("certify");
    assert!(g.holds(), "{:?}", g.failure);
    assert_eq!(g.certified_until, grasp.1);
    // From the middle of a tick interval: the row before it.
    let mid = planner.certify_remainder(procedure, 1.005, 1.5, 0.0).expect("certify");
    assert_eq!((mid.from, mid.certified_until, mid.motions), (1.0, 1.5, 50));
}

#[test]
fn bad_requests_are_errors() {
    let (planner, procedure) = planned();
    let end = procedure.schedule.duration();
    assert!(matches!(
        planner.certify_remainder(procedure, end + 1.0, end + 2.0, 0.0),
        Err(CertifyError::OutsideSchedule { .. })
    ));
    assert!(matches!(planner.certify_remainder(procedure, -0.5, 1.0, 0.0), Err(CertifyError::OutsideSchedule { .. })));
    assert!(matches!(planner.certify_remainder(procedure, 1.0, 2.0, f64::NAN), Err(CertifyError::BadWidening(_))));
    assert!(matches!(planner.certify_remainder(procedure, 1.0, 2.0, -1.0), Err(CertifyError::BadWidening(_))));
    assert!(matches!(planner.certify_remainder(procedure, 2.0, 1.0, 0.0), Err(CertifyError::BadHorizon { .. })));
    // Past the end: clamped to the end.
    let c = planner.certify_remainder(procedure, end - 0.5, end + 10.0, 0.0).expect("certify");
    assert_eq!((c.horizon, c.certified_until), (end, end));
}

/// scenes/README.md's arithmetic: the default uncertainty (1 mm, 1°) with a 30 mm/s head and
/// 43 ms of latency widens the margin by about 4 mm, more than the 3.2 mm the plan keeps above
/// the margin at the tonsils (the tip from the tongue), so `sample` does not certify against
/// such a report; `park`, whose
/// smallest clearance is 18 mm, does. Only the head's solids are grown: the grasp, 3 mm from
/// the holder and far from the head, certifies.
#[test]
fn the_default_uncertainty_is_too_much_for_the_mouth_and_not_for_the_park() {
    let (planner, procedure) = planned();
    let head = &planner.scene().head;
    let w = head.params.uncertainty.widening(head.landmarks.corridor_length, 30.0, 0.043);
    assert!((3.5..4.5).contains(&w), "{w}");
    let sample = procedure.step_interval(3).expect("sample");
    let s = planner.certify_remainder(procedure, sample.0, sample.1, w).expect("certify");
    assert!(s.failure.is_some_and(|f| f.reason == FailureReason::Margin && f.t0 < sample.1));
    let park = procedure.step_interval(8).expect("park");
    let p = planner.certify_remainder(procedure, park.0, park.1, w).expect("certify");
    assert!(p.holds(), "{:?}", p.failure);
    let grasp = procedure.step_interval(1).expect("grasp");
    let g = planner.certify_remainder(procedure, grasp.0, grasp.1, w).expect("certify");
    assert!(g.holds(), "{:?}", g.failure);
    assert!(g.min_clearance < planner.scene().margin + w, "the holder is nearer than margin + widening");
}
