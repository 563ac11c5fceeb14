//! The planning time of an abort from motion (`Planner::abort`) from every second of the clinic
//! schedule (0.5, 1.5, ... s), each the best of 5 runs, and their median: the per-time
//! distribution behind `benches/abort.rs`, whose cycling benchmark reports their mean.
//! `cargo run --release -p swabplan-tasks --example abort_times [SCENE]`.

use std::path::PathBuf;
use std::time::Instant;

use tasks::{Planner, SequenceOptions};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let scene = std::env::args()
        .nth(1)
        .map_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenes/clinic.yaml"), PathBuf::from);
    let planner = Planner::load(&scene)?;
    let options = SequenceOptions::default();
    let procedure = planner.plan(&options).map_err(|f| f.error.to_string())?;
    let schedule = &procedure.schedule;
    let mut ms = Vec::new();
    let mut at = 0.5;
    while at < schedule.duration() {
        let mut best = f64::INFINITY;
        for _ in 0..5 {
            let t0 = Instant::now();
            let r = planner.abort(&procedure, schedule, at, &options)?;
            best = best.min(t0.elapsed().as_secs_f64() * 1e3);
            std::hint::black_box(r);
        }
        println!("{at} s: {best:.2} ms");
        ms.push(best);
        at += 1.0;
    }
    ms.sort_by(f64::total_cmp);
    let q = |f: f64| ms[((ms.len() - 1) as f64 * f).round() as usize];
    println!("{} times: median {:.2} ms, p90 {:.2} ms, max {:.2} ms", ms.len(), q(0.5), q(0.9), q(1.0));
    Ok(())
}
