//! The closed-loop simulation (`tasks::simulate`): its measure against the true head agrees with
//! the independent validator when the head stands still (the plan finishes with the validator's
//! smallest clearance, every answer `continue`), a run repeats exactly from its seed, no tick
//! is executed past what the last answer proved, and in five runs nothing touches the true head
//! unless the head outran the speed bound. The 200-run sweep is `--ignored` (its
//! numbers are in BENCHMARKS.md, from `cargo run --release -p swabplan-tasks --example
//! closed_loop`).

mod support;

use planner::scene::PoseUncertainty;
use tasks::replan::ReplanSettings;
use tasks::sequencer::Procedure;
use tasks::simulate::{run, HeadMotionSettings, LoopSettings, Outcome};
use tasks::validate::{validate_with_plan, ValidateOptions};
use tasks::Planner;

fn planned() -> &'static (Planner, Procedure) {
    support::planned_clinic()
}

fn settings(head_speed: f64, head: HeadMotionSettings) -> LoopSettings {
    LoopSettings {
        replan: ReplanSettings {
            uncertainty: Some(PoseUncertainty::exact()),
            head_speed,
            latency: LoopSettings::latency(30.0, 0.010),
            ..Default::default()
        },
        head,
        ..Default::default()
    }
}

#[test]
fn a_still_head_finishes_with_the_validators_smallest_clearance() {
    let (planner, procedure) = planned();
    let still = HeadMotionSettings { sway_mm: 0.0, sway_deg: 0.0, jerks: (0, 0), ..Default::default() };
    let s = run(planner, procedure, 7, &settings(0.0, still)).expect("runs");
    assert_eq!(s.outcome, Outcome::Finished, "{s:?}");
    assert_eq!(s.ticks, procedure.schedule.rows.len());
    assert!(s.decisions.keys().all(|d| *d == "continue") && s.decisions["continue"] > 1000, "{:?}", s.decisions);
    let report = validate_with_plan(
        planner.scene(),
        planner.collision(),
        procedure,
        &procedure.schedule,
        &ValidateOptions::default(),
    )
    .expect("validates");
    let v = report.summary.min_clearance.expect("motions").mm;
    // The validator's minimum is over the motions between rows, the simulation's over the rows.
    assert!(s.min_clearance >= v - 1e-6 && s.min_clearance - v < 0.05, "{} vs {v}", s.min_clearance);
    assert_eq!((s.below_margin, s.below_zero, s.beyond_allowance, s.beyond_certified), (0, 0, 0, 0));
}

#[test]
fn a_moving_head_repeats_from_its_seed_and_never_runs_past_what_was_proven() {
    let (planner, procedure) = planned();
    let s = settings(30.0, HeadMotionSettings::default());
    for seed in [0, 1] {
        let a = run(planner, procedure, seed, &s).expect("runs");
        let b = run(planner, procedure, seed, &s).expect("runs");
        assert_eq!(serde_json::to_string(&a).expect("json"), serde_json::to_string(&b).expect("json"));
        assert_eq!(a.beyond_certified, 0, "{a:?}");
        assert!(a.ticks > 0 && a.jerks.len() >= 2);
    }
}

/// Five seeded runs (the CI share of the 200): with a bound that covers the head's
/// jerks (120 mm/s), no tick comes within 0 of the true head; with the default 30 mm/s, none
/// does while the head moved within the widening since its last report (a tick below 0 there
/// would be a collision the planner missed; the others are the head outrunning the bound).
#[test]
fn five_runs_touch_the_true_head_only_when_it_outruns_the_bound() {
    let (planner, procedure) = planned();
    for seed in 0..5 {
        let covered = run(planner, procedure, seed, &settings(120.0, HeadMotionSettings::default())).expect("runs");
        assert_eq!((covered.below_zero, covered.beyond_certified), (0, 0), "{covered:?}");
        let default = run(planner, procedure, seed, &settings(30.0, HeadMotionSettings::default())).expect("runs");
        assert_eq!((default.below_zero_within_bound, default.beyond_certified), (0, 0), "{default:?}");
    }
}

/// 200 runs with the default bound (30 mm/s): every run repeats from its seed and no tick runs
/// past what was proven; the outcomes and the ticks against the true head are printed (and
/// recorded in BENCHMARKS.md): they are measurements, not asserted.
#[test]
#[ignore = "200 runs: about 2 minutes in release"]
fn two_hundred_runs() {
    let (planner, procedure) = planned();
    let s = settings(30.0, HeadMotionSettings::default());
    for seed in 0..200 {
        let r = run(planner, procedure, seed, &s).expect("runs");
        assert_eq!((r.beyond_certified, r.below_zero_within_bound), (0, 0));
        println!("{}", serde_json::to_string(&r).expect("json"));
    }
}
