//! Runs the clinic procedure repeatedly, for profilers (`perf record`), with per-step timings.

use std::path::Path;
use std::time::Instant;

use tasks::{Planner, SequenceOptions};

fn main() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/clinic.yaml");
    let planner = Planner::load(&path).expect("clinic.yaml");
    let options = SequenceOptions::default();
    let n: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(10);
    let mut last = Instant::now();
    let mut times = Vec::new();
    for _ in 0..n {
        let mut steps = Vec::new();
        let t0 = Instant::now();
        let r = planner.plan_with_progress(&options, &mut |p| {
            let now = Instant::now();
            steps.push((p.index, p.kind.to_string(), now - last));
            last = now;
        });
        times.push(t0.elapsed());
        assert!(r.is_ok());
        if times.len() == 1 {
            for (i, k, d) in &steps {
                eprintln!("before step {i} {k}: {d:?}");
            }
        }
        last = Instant::now();
    }
    times.sort();
    eprintln!("median {:?}", times[times.len() / 2]);
}
