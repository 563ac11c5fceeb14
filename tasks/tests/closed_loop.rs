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
use tasks::simulate::{run, HeadMotion, HeadMotionSettings, LoopSettings, Outcome};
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

/// The mouth closing: drawn in one run of ten (seeds 9, 19, ...), by at most 10 mm at 10 to
/// 20 mm/s, closing linearly.
#[test]
fn one_run_in_ten_closes_its_mouth_within_the_settings() {
    let s = HeadMotionSettings::default();
    for seed in 0..40u64 {
        let m = HeadMotion::draw(seed, 10, 0.01, 50.0, &s);
        assert_eq!(m.closing.is_some(), seed % 10 == 9, "{seed}");
        if let Some(c) = &m.closing {
            assert!(c.mm > 0.0 && c.mm <= 10.0 && (1.0..=49.0).contains(&c.t0), "{c:?}");
            let speed = c.mm / c.duration;
            assert!((10.0 - 1e-9..=20.0 + 1e-9).contains(&speed), "{speed} mm/s");
            assert_eq!(m.closed_by(c.t0), 0.0);
            assert!((m.closed_by(c.t0 + 0.5 * c.duration) - 0.5 * c.mm).abs() < 1e-9);
            assert!((m.closed_by(c.t0 + c.duration + 1.0) - c.mm).abs() < 1e-12);
        }
    }
}

/// A still head whose mouth closes from 45 to 27 mm or less before the insertion (the settings'
/// most raised to 20 mm), reported with the pose, a bound of 10 mm/s covering each jaw's half
/// of the closing: the gap under the uvula no longer takes the swab with the margin, so the
/// run does not go in: it aborts and follows the retreat to park, where the same run with the
/// mouth left open finishes the procedure. No tick touches the true head (rebuilt as it
/// closes) or runs past what was proven.
#[test]
fn a_mouth_closing_before_the_insertion_is_not_entered() {
    let (planner, procedure) = planned();
    let insert = procedure.step_interval(2).expect("insert").0;
    let still = HeadMotionSettings {
        sway_mm: 0.0,
        sway_deg: 0.0,
        jerks: (0, 0),
        mouth_closing_every: 1,
        mouth_closing_mm: 20.0,
        ..Default::default()
    };
    let period = procedure.period.as_seconds();
    let duration = procedure.schedule.duration();
    let seed = (0..5000u64)
        .find(|&s| {
            let c = HeadMotion::draw(s, 1, period, duration, &still).closing.expect("every run closes");
            c.mm >= 18.0 && c.t0 + c.duration < insert - 0.5
        })
        .expect("a seed closing early");
    let closing = run(planner, procedure, seed, &settings(10.0, still.clone())).expect("runs");
    assert!(closing.mouth_closes_mm >= 18.0);
    assert_eq!(closing.outcome, Outcome::Aborted, "{closing:?}");
    assert_eq!((closing.below_zero, closing.beyond_certified), (0, 0), "{closing:?}");
    let open = HeadMotionSettings { mouth_closing_every: 0, ..still };
    let open = run(planner, procedure, seed, &settings(10.0, open)).expect("runs");
    assert_eq!(open.mouth_closes_mm, 0.0);
    assert_eq!(open.outcome, Outcome::Finished, "{open:?}");
}
