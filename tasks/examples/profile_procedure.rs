//! Runs the clinic procedure repeatedly, for profilers (`perf record`): the whole plan's median
//! time and, per free motion, the median of each pipeline stage (`Piece::pipeline_times`).
//! `cargo run --release -p swabplan-tasks --example profile_procedure [RUNS] [SCENE]`.

use std::path::PathBuf;
use std::time::Instant;

use tasks::{Planner, SequenceOptions};

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let n: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(10).max(1);
    let path = std::env::args()
        .nth(2)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenes/clinic.yaml"));
    let planner = Planner::load(&path).expect("the scene loads");
    let options = SequenceOptions::default();
    let mut whole = Vec::new();
    // [free motion][stage][run]: resolve, planning, smoothing, timing, verify, total (ms).
    let mut stages: Vec<(String, [Vec<f64>; 6])> = Vec::new();
    for _ in 0..n {
        let t0 = Instant::now();
        let procedure = planner.plan(&options).expect("the procedure plans");
        whole.push(t0.elapsed().as_secs_f64() * 1e3);
        let free = procedure.steps.iter().flat_map(|s| {
            s.pieces.iter().filter_map(move |p| p.pipeline_times.map(|t| (s.plan.step.kind().name(), p.phase, t)))
        });
        for (k, (kind, phase, t)) in free.enumerate() {
            if stages.len() <= k {
                stages.push((format!("{kind} ({phase})"), Default::default()));
            }
            let total = t.total_ms();
            for (slot, v) in stages[k].1.iter_mut().zip([
                t.resolve_ms,
                t.planning_ms,
                t.smoothing_ms,
                t.timing_ms,
                t.verify_ms,
                total,
            ]) {
                slot.push(v);
            }
        }
    }
    println!("free motion | planning | smoothing | time scaling | certification | total (ms, medians of {n})");
    let mut sum = 0.0;
    for (name, v) in &mut stages {
        let m: Vec<f64> = v.iter_mut().map(|x| median(x)).collect();
        sum += m[5];
        println!("{name} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3}", m[1], m[2], m[3], m[4], m[5]);
    }
    println!("whole procedure median {:.2} ms; its free motions {sum:.2} ms", median(&mut whole));
}
