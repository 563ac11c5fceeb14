//! The closed-loop simulation of the clinic procedure with a moving head (`tasks::simulate`):
//! `RUNS` seeded runs (seeds 0..RUNS) on all cores, one JSON line per run, then the totals.
//!
//! `cargo run --release -p swabplan-tasks --example closed_loop -- [RUNS] [HEAD_SPEED_MM_S]`
//! (defaults 200 and 30). Reports are the true head one frame late, with no measurement error
//! (their uncertainty 0): the widening is the head-speed bound times the oldest a report is
//! while its answer is executed (two 30 Hz frames and 10 ms: 76.7 ms).

use planner::scene::PoseUncertainty;
use rayon::prelude::*;
use tasks::replan::ReplanSettings;
use tasks::simulate::{run, LoopSettings, Outcome};
use tasks::{Planner, SequenceOptions};

/// The version of this program's JSON lines (each run's, the totals').
const SCHEMA_VERSION: u32 = 1;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let runs: u64 = args.next().map(|a| a.parse()).transpose()?.unwrap_or(200);
    let speed: f64 = args.next().map(|a| a.parse()).transpose()?.unwrap_or(30.0);
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/../scenes/clinic.yaml");
    let planner = Planner::load(scene)?;
    let procedure = planner.plan(&SequenceOptions::default()).map_err(|f| f.error)?;
    let settings = LoopSettings {
        replan: ReplanSettings {
            uncertainty: Some(PoseUncertainty::exact()),
            head_speed: speed,
            latency: LoopSettings::latency(30.0, 0.010),
            ..Default::default()
        },
        ..Default::default()
    };
    // Each run's outcome on stderr as it ends (with its wall time, which stdout never carries),
    // so that a long sweep shows where it is.
    let stats: Vec<_> = (0..runs)
        .into_par_iter()
        .map(|seed| {
            let t0 = std::time::Instant::now();
            let r = run(&planner, &procedure, seed, &settings);
            let outcome = r.as_ref().map(|s| format!("{:?} after {} ticks", s.outcome, s.ticks));
            eprintln!(
                "seed {seed}: {} in {:.1} s",
                outcome.unwrap_or_else(|e| e.to_string()),
                t0.elapsed().as_secs_f64()
            );
            r
        })
        .collect();
    let mut n = [0usize; 4];
    let (mut below_zero, mut below_margin, mut beyond_allowance, mut min) = (0, 0, 0, f64::INFINITY);
    let (mut within_bound, mut escapes) = (0, 0);
    let mut decisions = std::collections::BTreeMap::new();
    let mut closing = std::collections::BTreeMap::new();
    let mut ends = std::collections::BTreeMap::new();
    for s in &stats {
        let s = s.as_ref().map_err(|e| e.to_string())?;
        let mut line = serde_json::to_value(s)?;
        if let Some(o) = line.as_object_mut() {
            o.insert("schema_version".into(), SCHEMA_VERSION.into());
        }
        println!("{line}");
        n[match s.outcome {
            Outcome::Finished => 0,
            Outcome::Aborted => 1,
            Outcome::NoRetreat => 2,
            Outcome::Unfinished => 3,
        }] += 1;
        below_zero += s.below_zero;
        within_bound += s.below_zero_within_bound;
        escapes += s.escapes;
        below_margin += s.below_margin;
        beyond_allowance += s.beyond_allowance;
        min = f64::min(min, s.min_clearance);
        if let Some(e) = &s.no_retreat {
            let why = e.plan_failure.unwrap_or("other");
            let side = if e.within_bound { "within_bound" } else { "head_outran_bound" };
            *ends.entry(format!("{side}/{why}")).or_insert(0usize) += 1;
        }
        if s.mouth_closes_mm > 0.0 {
            *closing.entry(format!("{:?}", s.outcome)).or_insert(0usize) += 1;
        }
        for (d, c) in &s.decisions {
            *decisions.entry(*d).or_insert(0usize) += c;
        }
    }
    println!(
        "{}",
        serde_json::json!({
            "schema_version": SCHEMA_VERSION, "runs": runs, "head_speed_mm_s": speed, "finished": n[0], "aborted": n[1], "no_retreat": n[2], "unfinished": n[3],
            "ticks_below_zero": below_zero, "ticks_below_zero_within_bound": within_bound, "ticks_below_margin": below_margin, "ticks_beyond_allowance": beyond_allowance, "min_clearance": min, "escapes": escapes,
            "decisions": decisions, "mouth_closing_runs_by_outcome": closing, "no_retreat_by_cause": ends,
        })
    );
    Ok(())
}
