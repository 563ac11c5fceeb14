//! Issue 13's answers on the clinic plan:
//! - `replan/certify_next_0.5s`: the still-certified check of the first decision, the next 0.5 s
//!   proven against the head where it is (`Planner::certify_remainder`), from times cycling
//!   through the schedule every 0.5 s (target ≤ 1 ms);
//! - `replan/continue_head_update`: a whole `Planner::replan` answering `continue` (the head
//!   moved 1 mm, the default uncertainty), re-pose included;
//! - `replan/replanned_remainder`: a whole answer re-planning the remainder (the head 60 mm
//!   nearer 1.05 s into `insert`, before the insertion; target ≤ 100 ms);
//! - `replan/reanchored_2deg`, `replan/reanchored_5deg`: the head turned 2° (5°: the most
//!   re-anchoring follows) while sampling, a report known exactly: the rest of the mouth
//!   motions moved with the head (target ≤ 20 ms);
//! - `replan/retreat_and_retry`: the head 6 mm farther and turned 6° while sampling.

use std::hint::black_box;
use std::path::Path;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use planner::scene::PoseUncertainty;
use tasks::replan::{Decision, ReplanSettings};
use tasks::{Planner, SequenceOptions};

fn bench(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/clinic.yaml");
    let planner = Planner::load(&path).expect("clinic.yaml");
    let procedure = planner.plan(&SequenceOptions::default()).expect("the clinic procedure plans");
    let end = procedure.schedule.duration();
    let times: Vec<f64> = (0..).map(|k| f64::from(k) * 0.5).take_while(|t| *t + 0.5 <= end).collect();
    // Every one must hold before it is timed.
    for &t in &times {
        let c = planner.certify_remainder(&procedure, t, t + 0.5, 0.0).expect("certify");
        assert!(c.holds(), "{t}: {:?}", c.failure);
    }
    let mut k = 0;
    c.bench_function("replan/certify_next_0.5s", |b| {
        b.iter(|| {
            let t = times[k % times.len()];
            k += 1;
            black_box(planner.certify_remainder(&procedure, t, t + 0.5, 0.0)).is_ok()
        })
    });
    let home = *planner.head_pose();
    let exact = ReplanSettings { uncertainty: Some(PoseUncertainty::exact()), head_speed: 0.0, ..Default::default() };
    let turned = |d: [f64; 3], yaw_deg: f64| {
        home * Isometry3::from_parts(
            Translation3::new(d[0], d[1], d[2]),
            UnitQuaternion::from_euler_angles(0.0, 0.0, yaw_deg.to_radians()),
        )
    };
    // The cases of `tests/replan_decide.rs`, their times from the steps' starts as there.
    let nearer_at = procedure.step_interval(2).expect("insert").0 + 1.05;
    let retreat_at = procedure.step_interval(3).expect("sample").0 + 1.49;
    let cases = [
        (
            "replan/continue_head_update",
            8.0,
            home * Translation3::new(0.0, 1.0, 0.0),
            ReplanSettings::default(),
            Decision::Continue,
        ),
        (
            "replan/replanned_remainder",
            nearer_at,
            home * Translation3::new(60.0, 0.0, 0.0),
            ReplanSettings::default(),
            Decision::Replanned,
        ),
        ("replan/reanchored_2deg", 16.0, turned([0.0; 3], 2.0), exact.clone(), Decision::Reanchored),
        ("replan/reanchored_5deg", 16.0, turned([0.0; 3], 5.0), exact.clone(), Decision::Reanchored),
        ("replan/retreat_and_retry", retreat_at, turned([-6.0, 0.0, 0.0], 6.0), exact, Decision::RetreatAndRetry),
    ];
    let mut group = c.benchmark_group("replan");
    group.sample_size(10);
    for (name, at, pose, settings, expected) in cases {
        let mut p = planner.clone();
        let r = p.replan(&procedure, at, pose, &settings).expect("an answer");
        assert_eq!(r.decision, expected, "{name}: {}", r.reason());
        group.bench_function(name.trim_start_matches("replan/"), |b| {
            // The clone (the planner at the plan's head) is set up outside the timing.
            b.iter_batched(
                || planner.clone(),
                |mut p| black_box(p.replan(&procedure, at, pose, &settings)).is_ok(),
                BatchSize::LargeInput,
            )
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
