//! Hold and resume (`tasks::hold`) on the clinic procedure, planned once: a hold from motion
//! stops along the schedule's path and continues the schedule (the validator's `continues`);
//! its resumption follows the original path from the rest point (every resumed row of the
//! interrupted motion lies on the original rows' polyline, in order, and ends where the motion
//! ended), then replays the rest of the plan row for row, and validates with its phase rules.

mod support;

use tasks::hold::ResumeError;
use tasks::schedule::Schedule;
use tasks::sequencer::{Procedure, SequenceOptions};
use tasks::validate::{validate_with_plan, Continues, ValidateOptions};
use tasks::Planner;

fn planned() -> &'static (Planner, Procedure) {
    support::planned_clinic()
}

fn config(s: &Schedule, i: usize) -> Vec<f64> {
    let r = &s.rows[i];
    let mut q = r.angles.clone();
    q.extend(r.stage);
    q
}

fn dist_to_segment(p: &[f64], a: &[f64], b: &[f64]) -> (f64, f64) {
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| y - x).collect();
    let len2: f64 = d.iter().map(|v| v * v).sum();
    let s = if len2 > 0.0 {
        (p.iter().zip(a).zip(&d).map(|((p, a), d)| (p - a) * d).sum::<f64>() / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let e: f64 = p.iter().zip(a).zip(&d).map(|((p, a), d)| (p - (a + d * s)).powi(2)).sum::<f64>().sqrt();
    (e, s)
}

/// The time in the middle of the first motion that is moving fast there (the middle of the
/// first free motion: the move to the holder).
fn mid_motion(p: &Procedure) -> (usize, f64) {
    let i = p.spans.iter().position(|s| s.ticks.1 - s.ticks.0 > 40).expect("a long motion");
    let s = &p.spans[i];
    (i, p.period.seconds((s.ticks.0 + s.ticks.1) / 2))
}

#[test]
fn a_hold_from_motion_stops_on_the_path_and_continues_the_schedule() {
    let (planner, p) = planned();
    let options = SequenceOptions::default();
    let (_, at) = mid_motion(p);
    let hold = planner.hold(p, at, &options).expect("hold");
    assert!(hold.stop.speed_mm_s > 1.0, "moving at {at}: {:?}", hold.stop);
    assert!(hold.stop.time_s > 0.0);
    // Its first row is the procedure's row at `at`.
    let k = p.period.nearest(at).expect("tick") as usize;
    assert_eq!(hold.schedule.rows[0].angles, p.schedule.rows[k].angles);
    let join = Continues::from_schedule(&p.schedule, hold.at, p.period).expect("join");
    let vo = ValidateOptions { continues: Some(&join), ..ValidateOptions::default() };
    let report = validate_with_plan(planner.scene(), planner.collision(), p, &hold.schedule, &vo).expect("validates");
    assert!(report.valid, "{:?}", report.violations);
    // Its last row is where it rests, at rest.
    let last = hold.schedule.rows.len() - 1;
    assert_eq!(config(&hold.schedule, last), hold.rest);
}

#[test]
fn the_resumption_follows_the_original_path_then_replays_the_plan() {
    let (planner, p) = planned();
    let options = SequenceOptions::default();
    let (i, at) = mid_motion(p);
    let hold = planner.hold(p, at, &options).expect("hold");
    let resumed = planner.resume(p, &hold, &options).expect("resume");
    let r = &resumed.schedule;
    assert_eq!(config(r, 0), hold.rest, "starts where the hold rests");
    // The interrupted motion's original rows from the hold's tick to its end.
    let (k, k1) = (p.period.nearest(at).expect("tick") as usize, p.spans[i].ticks.1 as usize);
    let original: Vec<Vec<f64>> = (k..=k1).map(|j| config(&p.schedule, j)).collect();
    let first_resumed = &resumed.spans[0];
    assert_eq!(first_resumed.phase, p.spans[i].phase);
    let n = first_resumed.ticks.1 as usize;
    // Every row of the resumed motion on the original polyline, never going back along it.
    let mut progress = 0.0;
    for j in 0..=n {
        let q = config(r, j);
        let best = original
            .windows(2)
            .enumerate()
            .map(|(seg, w)| {
                let (e, s) = dist_to_segment(&q, &w[0], &w[1]);
                (e, seg as f64 + s)
            })
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .expect("segments");
        assert!(best.0 < 1e-6, "resumed row {j} is {} off the original path", best.0);
        assert!(best.1 >= progress - 1e-9, "resumed row {j} goes back along the path");
        progress = best.1;
    }
    let (end, planned_end) = (config(r, n), original.last().expect("rows").clone());
    assert!(end.iter().zip(&planned_end).all(|(x, y)| (x - y).abs() < 1e-9), "ends where the motion ended");
    // From there on, the original plan's rows, tick for tick.
    let rest_of_plan = p.schedule.rows.len() - 1 - k1;
    assert_eq!(r.rows.len() - 1 - n, rest_of_plan);
    for d in 0..=rest_of_plan {
        let (a, b) = (config(r, n + d), config(&p.schedule, k1 + d));
        assert!(a.iter().zip(&b).all(|(x, y)| (x - y).abs() < 1e-9), "row {d} after the motion: {a:?} {b:?}");
        assert_eq!(r.rows[n + d].step, p.schedule.rows[k1 + d].step);
    }
    let report = validate_with_plan(planner.scene(), planner.collision(), &resumed, r, &ValidateOptions::default())
        .expect("validates");
    assert!(report.valid, "{:?}", report.violations);
    // The steps' events keep their place after the motion.
    let after: Vec<_> = p.events.iter().filter(|e| e.t >= p.spans[i].t1).map(|e| e.kind).collect();
    let resumed_events: Vec<_> = resumed.events.iter().map(|e| e.kind).collect();
    assert_eq!(resumed_events, after);
}

#[test]
fn a_hold_at_the_end_has_nothing_to_resume_and_a_time_past_it_is_refused() {
    let (planner, p) = planned();
    let options = SequenceOptions::default();
    let end = p.schedule.duration();
    let hold = planner.hold(p, end, &options).expect("hold at the end");
    assert_eq!(hold.stop.time_s, 0.0);
    assert!(matches!(planner.resume(p, &hold, &options), Err(ResumeError::NothingLeft)));
    assert!(planner.hold(p, end + 1.0, &options).is_err());
}
