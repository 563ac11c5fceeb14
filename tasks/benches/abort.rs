//! An abort from motion planned (`Planner::abort`: the stop along the schedule's path, the
//! retreat's guided legs, the free motion to park, assembled into its schedule) from the clinic
//! schedule, as `swabplan abort` does it without reading files; the clinic procedure planned once
//! beforehand. One benchmark cycles through every second of the schedule (0.5, 1.5, ... s), so
//! its median is the median over the schedule's times; the others pin single phases.

use std::hint::black_box;
use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};
use tasks::{Planner, SequenceOptions};

fn bench(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/clinic.yaml");
    let planner = Planner::load(&path).expect("clinic.yaml");
    let options = SequenceOptions::default();
    let procedure = planner.plan(&options).expect("the clinic procedure plans");
    let schedule = &procedure.schedule;
    let times: Vec<f64> = (0..).map(|k| k as f64 + 0.5).take_while(|t| *t < schedule.duration()).collect();
    // Every abort must succeed before it is timed.
    for &at in &times {
        planner.abort(&procedure, schedule, at, &options).expect("an abort");
    }
    let mut group = c.benchmark_group("abort");
    let mut k = 0usize;
    group.bench_function("from_every_second", |b| {
        b.iter(|| {
            let at = times[k % times.len()];
            k += 1;
            black_box(&planner).abort(&procedure, schedule, at, &options).is_ok()
        })
    });
    for (name, at) in [("insert_12_5", 12.5), ("sample_20_05", 20.05), ("tube_38", 38.0)] {
        group
            .bench_function(name, |b| b.iter(|| black_box(&planner).abort(&procedure, schedule, at, &options).is_ok()));
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
