//! `swabplan bench`: every planner over a fixed query set from the scene's landmarks
//! (`planner::pipeline::bench_queries`: park → in front of the mouth at three standoffs with the
//! swab on the corridor axis, park → below the mouth), several seeds each.

use std::path::PathBuf;

use anyhow::Result;
use planner::pipeline::{bench_queries, plan_motion, MotionRequest, PlannerChoice};
use serde::Serialize;

use crate::exit::InvalidInput;
use crate::output::{print_json, print_line};

#[derive(clap::Args)]
pub struct Args {
    /// Scene file (YAML).
    scene: PathBuf,
    /// How many queries of the fixed set to run (at most its size, 4).
    #[arg(long, default_value_t = 4)]
    queries: usize,
    /// Seeds per query.
    #[arg(long, default_value_t = 10)]
    seeds: u64,
    /// Iteration limit of each run.
    #[arg(long, default_value_t = 10_000)]
    iterations: usize,
    /// One JSON object per planner instead of the table.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct PlannerJson {
    planner: &'static str,
    runs: usize,
    successes: usize,
    success_rate: f64,
    planning_ms_median: f64,
    planning_ms_p95: f64,
    smoothing_ms_median: f64,
    smoothing_ms_p95: f64,
    displacement_bound_mm_median: f64,
    tip_travel_mm_median: f64,
    queries: Vec<&'static str>,
}

/// The `p`-quantile by the nearest-rank rule (NaN for no values).
fn quantile(values: &mut [f64], p: f64) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    values.sort_by(f64::total_cmp);
    let rank = ((p * values.len() as f64).ceil() as usize).clamp(1, values.len());
    values[rank - 1]
}

pub fn run(args: &Args) -> Result<()> {
    let planner = super::scene::load(&args.scene)?;
    let (scene, collision) = (planner.scene(), planner.collision());
    if args.queries == 0 || args.seeds == 0 || args.iterations == 0 {
        return Err(InvalidInput("--queries, --seeds and --iterations must be at least 1".into()).into());
    }
    let all = bench_queries(scene);
    if args.queries > all.len() {
        return Err(InvalidInput(format!(
            "--queries {}: the fixed set has {} queries ({})",
            args.queries,
            all.len(),
            all.iter().map(|q| q.name).collect::<Vec<_>>().join(", ")
        ))
        .into());
    }
    let queries: Vec<_> = all.into_iter().take(args.queries).collect();
    let planners = [PlannerChoice::RrtConnect, PlannerChoice::RrtStar, PlannerChoice::Prm { roadmap: None }];
    let mut rows = Vec::new();
    for planner in &planners {
        let (mut plan_ms, mut smooth_ms, mut lengths, mut travels) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let mut runs = 0;
        for q in &queries {
            for seed in 0..args.seeds {
                let mut r = MotionRequest::new(q.start.clone(), q.goal.clone());
                r.attached = q.attached;
                r.planner = planner.clone();
                r.seed = seed;
                r.iterations = args.iterations;
                runs += 1;
                if let Ok(plan) = plan_motion(scene, collision, &r) {
                    plan_ms.push(plan.times.resolve_ms + plan.times.planning_ms);
                    smooth_ms.push(plan.times.smoothing_ms);
                    lengths.push(plan.displacement_bound_mm);
                    travels.push(plan.tip_travel_mm);
                }
            }
        }
        let successes = plan_ms.len();
        rows.push(PlannerJson {
            planner: planner.name(),
            runs,
            successes,
            success_rate: successes as f64 / runs as f64,
            planning_ms_median: quantile(&mut plan_ms, 0.5),
            planning_ms_p95: quantile(&mut plan_ms, 0.95),
            smoothing_ms_median: quantile(&mut smooth_ms, 0.5),
            smoothing_ms_p95: quantile(&mut smooth_ms, 0.95),
            displacement_bound_mm_median: quantile(&mut lengths, 0.5),
            tip_travel_mm_median: quantile(&mut travels, 0.5),
            queries: queries.iter().map(|q| q.name).collect(),
        });
    }
    if args.json {
        for row in &rows {
            print_json(row)?;
        }
        return Ok(());
    }
    print_line(&format!(
        "{:<12} {:>8} {:>11} {:>9} {:>11} {:>9} {:>11}",
        "planner", "success", "plan ms p50", "p95", "smooth p50", "p95", "length p50"
    ))?;
    for r in &rows {
        print_line(&format!(
            "{:<12} {:>7.0}% {:>11.3} {:>9.3} {:>11.3} {:>9.3} {:>11.1}",
            r.planner,
            100.0 * r.success_rate,
            r.planning_ms_median,
            r.planning_ms_p95,
            r.smoothing_ms_median,
            r.smoothing_ms_p95,
            r.displacement_bound_mm_median
        ))?;
    }
    print_line(&format!(
        "{} queries x {} seeds; planning includes the goal's inverse kinematics: {}",
        queries.len(),
        args.seeds,
        queries.iter().map(|q| q.name).collect::<Vec<_>>().join(", ")
    ))
}
