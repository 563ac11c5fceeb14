//! The speed rule near the face on the `yaw_left_20` variant, whose `tube` motion passes the
//! swab 21–25 mm from the face: planned without the rule, the independent validator finds the
//! tool and swab there at up to about 260 mm/s (the figure the issue measured on the swab tip:
//! "up to 264 mm/s"), far above the 42–50 mm/s the rule allows at that distance; planned with
//! it, the schedule passes.

use tasks::sequencer::{Phase, Procedure, SequenceOptions};
use tasks::validate::{validate_with_plan, ValidateOptions, ValidationReport, ViolationKind};
use tasks::Planner;

const YAW_LEFT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../scenes/variants/yaw_left_20.yaml");

fn check(planner: &Planner, procedure: &Procedure) -> ValidationReport {
    validate_with_plan(
        planner.scene(),
        planner.collision(),
        procedure,
        &procedure.schedule,
        &ValidateOptions::default(),
    )
    .expect("validates")
}

#[test]
fn yaw_left_20_meets_the_rule_and_fails_it_without() {
    let planner = Planner::load(YAW_LEFT).unwrap_or_else(|e| panic!("{e}"));
    let with = planner.plan(&SequenceOptions::default()).unwrap_or_else(|f| panic!("{}", f.error));
    let report = check(&planner, &with);
    assert!(report.valid, "{:#?}", &report.violations[..report.violations.len().min(5)]);
    let peak = report.summary.peak_face_speed.as_ref().expect("the swab comes near the face");
    assert!(peak.ratio <= 1.0 + 1e-9);

    let off = SequenceOptions { near_face: None, ..SequenceOptions::default() };
    let without = planner.plan(&off).unwrap_or_else(|f| panic!("{}", f.error));
    let report = check(&planner, &without);
    let face: Vec<_> = report.violations.iter().filter(|v| v.kind == ViolationKind::FaceSpeed).collect();
    assert!(!face.is_empty(), "planned without the rule, the schedule should break it");
    assert!(report.violations.iter().all(|v| v.kind == ViolationKind::FaceSpeed), "{:?}", report.violations);
    // During `tube`, 20-26 mm from the face (a cap of d / 0.5 s = 40-52 mm/s), over 200 mm/s.
    let near: Vec<_> = face
        .iter()
        .filter(|v| with_phase(&without, v.t).kind().map(|k| k.name()) == Some("tube"))
        .filter(|v| (40.0..=52.0).contains(&v.limit.unwrap()))
        .collect();
    let fastest = near.iter().map(|v| v.value.unwrap()).fold(0.0, f64::max);
    assert!(fastest > 200.0 && fastest < 300.0, "{fastest}: {near:?}");
    // Slower with the rule, by seconds, not minutes.
    let cost = with.schedule.duration() - without.schedule.duration();
    assert!(cost > 0.0 && cost < 10.0, "{cost}");
}

fn with_phase(procedure: &Procedure, t: f64) -> Phase {
    procedure.phase_at(t).expect("a planned time")
}
