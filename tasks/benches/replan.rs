//! The still-certified check of issue 13's first decision: the clinic plan's next 0.5 s proven
//! against the head where it is (`Planner::certify_remainder`), from times cycling through the
//! schedule every 0.5 s (target ≤ 1 ms).

use std::hint::black_box;
use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};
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
}

criterion_group!(benches, bench);
criterion_main!(benches);
