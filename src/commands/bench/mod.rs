//! `swabplan bench`: every planner over a query set, several seeds each: the fixed set from the
//! scene's landmarks (`planner::pipeline::bench_queries`: park → in front of the mouth at three
//! standoffs with the swab on the corridor axis, park → below the mouth), or the queries of a
//! file (`--queries FILE`). Per planner and per query results; `--log FILE` writes the runs in
//! OMPL's benchmark log format.
//!
//! - `queries`: the queries file and [`queries::BenchQuery`], the one query type of both sets;
//! - `ompl_log`: OMPL's benchmark log format (what `ompl_benchmark_statistics.py` reads).

mod ompl_log;
mod queries;

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result};
use planner::pipeline::{bench_queries, plan_motion, MotionRequest, PlanFailure, PlannerChoice};
use serde::Serialize;

use super::plan::PlannerName;
use crate::exit::{InvalidInput, NoSolution};
use crate::output::{print_json, print_line};
use ompl_log::{Experiment, Measured, PlannerRuns, Run};
use queries::{BenchQuery, Expect};

#[derive(clap::Args)]
pub struct Args {
    /// Scene file (YAML).
    scene: PathBuf,
    /// The queries: a whole number N runs the first N of the fixed set (1 to 4); anything else
    /// is a queries file (YAML, e.g. scenes/bench/clinic-queries.yaml; `./4` for a file named 4).
    #[arg(long, default_value = "4")]
    queries: String,
    /// Seeds per query.
    #[arg(long, default_value_t = 10)]
    seeds: u64,
    /// A planner to run (repeatable, in the order given; default rrt-connect, rrt-star and prm).
    #[arg(long = "planner", value_enum)]
    planners: Vec<PlannerName>,
    /// Iteration limit of each run.
    #[arg(long, default_value_t = 10_000)]
    iterations: usize,
    /// One JSON object per planner, then one per query, instead of the table.
    #[arg(long)]
    json: bool,
    /// Also write every run to this file in OMPL's benchmark log format (for
    /// ompl_benchmark_statistics.py and Planner Arena).
    #[arg(long)]
    log: Option<PathBuf>,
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
    queries: Vec<String>,
}

/// One query's results over every planner and seed.
#[derive(Serialize)]
struct QueryJson {
    query: String,
    expect: Option<Expect>,
    runs: usize,
    solved: usize,
    /// `solved` (every run), `no_solution` (none) or `mixed`.
    outcome: &'static str,
    /// Whether the outcome is the expected one (`null` for the fixed set, which expects nothing).
    as_expected: Option<bool>,
    planning_ms_median: f64,
    // Over the solved runs, each stage of the pipeline apart (ms, `MotionPlan::times`): the
    // start's and goal's resolution (the goal's inverse kinematics), the planner's search alone,
    // smoothing, time scaling, the final certification, and their sum.
    resolve_ms_median: f64,
    resolve_ms_p95: f64,
    search_ms_median: f64,
    search_ms_p95: f64,
    smoothing_ms_median: f64,
    smoothing_ms_p95: f64,
    timing_ms_median: f64,
    timing_ms_p95: f64,
    verify_ms_median: f64,
    verify_ms_p95: f64,
    pipeline_ms_median: f64,
    pipeline_ms_p95: f64,
    /// `MotionPlan::tip_travel_mm`: the held swab's tip, else the tool's origin (mm).
    tool_travel_mm_median: f64,
    /// The planner's iterations (`PlanStats::iterations`; 0 for a straight motion).
    expansions_median: f64,
    /// How the failed runs failed: kind → count.
    failures: BTreeMap<&'static str, usize>,
    planners: Vec<QueryPlannerJson>,
}

#[derive(Serialize)]
struct QueryPlannerJson {
    planner: &'static str,
    runs: usize,
    solved: usize,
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

/// The queries `--queries` names: a count of the fixed set, or a file.
fn query_set(args: &Args, scene: &planner::scene::Scene) -> Result<Vec<BenchQuery>> {
    let text = args.queries.trim();
    if let Ok(n) = text.parse::<usize>() {
        let all = bench_queries(scene);
        if n == 0 || n > all.len() {
            let names = all.iter().map(|q| q.name).collect::<Vec<_>>().join(", ");
            return Err(InvalidInput(if n == 0 {
                "--queries, --seeds and --iterations must be at least 1".into()
            } else {
                format!("--queries {n}: the fixed set has {} queries ({names})", all.len())
            })
            .into());
        }
        return Ok(all
            .into_iter()
            .take(n)
            .map(|q| BenchQuery {
                name: q.name.into(),
                start: q.start,
                goal: q.goal,
                attached: q.attached,
                expect: None,
            })
            .collect());
    }
    Ok(queries::load(std::path::Path::new(text))?)
}

pub fn run(args: &Args) -> Result<()> {
    let planner = super::scene::load(&args.scene)?;
    let (scene, collision) = (planner.scene(), planner.collision());
    if args.seeds == 0 || args.iterations == 0 {
        return Err(InvalidInput("--queries, --seeds and --iterations must be at least 1".into()).into());
    }
    let queries = query_set(args, scene)?;
    if let Some(log) = &args.log {
        crate::output::location::output_file("--log", log)?;
    }
    let began = Instant::now();
    let planners = planner_choices(&args.planners);
    let mut all_runs: Vec<PlannerRuns> = Vec::new();
    for choice in &planners {
        let mut runs = Vec::new();
        for (qi, q) in queries.iter().enumerate() {
            for seed in 0..args.seeds {
                let mut r = MotionRequest::new(q.start.clone(), q.goal.clone());
                r.attached = q.attached;
                r.planner = choice.clone();
                r.seed = seed;
                r.iterations = args.iterations;
                let t0 = Instant::now();
                let result = plan_motion(scene, collision, &r);
                let wall_s = t0.elapsed().as_secs_f64();
                let outcome = match result {
                    Ok(plan) => Ok(Measured {
                        time_s: (plan.times.resolve_ms + plan.times.planning_ms) / 1e3,
                        smoothing_s: plan.times.smoothing_ms / 1e3,
                        length: plan.displacement_bound_mm,
                        tip_travel_mm: plan.tip_travel_mm,
                        clearance_mm: plan.min_clearance,
                        iterations: plan.planner_stats.iterations,
                        nodes: plan.planner_stats.nodes,
                        stages: plan.times,
                    }),
                    // A query the planner cannot even take is a mistake in the query, not a result.
                    Err(PlanFailure::InvalidRequest(e)) => {
                        return Err(InvalidInput(format!("{}: query `{}`: {e}", args.queries, q.name)).into())
                    }
                    Err(f) => Err((f.kind(), wall_s)),
                };
                runs.push(Run { query: qi, seed, outcome });
            }
        }
        all_runs.push(PlannerRuns { name: choice.name(), iterations: args.iterations, runs });
    }
    let total_s = began.elapsed().as_secs_f64();
    let names: Vec<String> = queries.iter().map(|q| q.name.clone()).collect();
    let rows: Vec<PlannerJson> = all_runs.iter().map(|p| planner_row(p, &names)).collect();
    let per_query: Vec<QueryJson> = queries.iter().enumerate().map(|(i, q)| query_row(i, q, &all_runs)).collect();
    if let Some(log) = &args.log {
        let experiment =
            Experiment { scene: &args.scene, queries: &names, seeds: args.seeds, total_s, planners: &all_runs };
        files::write_atomic(log, ompl_log::write(&experiment).as_bytes())
            .with_context(|| format!("--log {}: cannot write the file", log.display()))?;
    }
    if args.json {
        for row in &rows {
            print_json(row)?;
        }
        for q in &per_query {
            print_json(q)?;
        }
    } else {
        table(&rows, &per_query, args.seeds)?;
    }
    let missed: Vec<String> = per_query
        .iter()
        .filter(|q| q.as_expected == Some(false))
        .map(|q| {
            let expect = if q.expect == Some(Expect::Solved) { "solved" } else { "no_solution" };
            format!("{} (expected {expect}, {} of {} runs solved)", q.query, q.solved, q.runs)
        })
        .collect();
    if !missed.is_empty() {
        return Err(NoSolution(format!("queries not as expected: {}", missed.join(", "))).into());
    }
    Ok(())
}

/// The planners `--planner` names, each once in the order first given; all three when none is.
fn planner_choices(names: &[PlannerName]) -> Vec<PlannerChoice> {
    let all = [PlannerName::RrtConnect, PlannerName::RrtStar, PlannerName::Prm];
    let mut chosen: Vec<PlannerName> = Vec::new();
    for n in if names.is_empty() { &all[..] } else { names } {
        if !chosen.contains(n) {
            chosen.push(*n);
        }
    }
    chosen.into_iter().map(|n| n.choice(None)).collect()
}

fn planner_row(p: &PlannerRuns, names: &[String]) -> PlannerJson {
    let ok: Vec<&Measured> = p.runs.iter().filter_map(|r| r.outcome.as_ref().ok()).collect();
    let mut plan_ms: Vec<f64> = ok.iter().map(|m| m.time_s * 1e3).collect();
    let mut smooth_ms: Vec<f64> = ok.iter().map(|m| m.smoothing_s * 1e3).collect();
    let mut lengths: Vec<f64> = ok.iter().map(|m| m.length).collect();
    let mut travels: Vec<f64> = ok.iter().map(|m| m.tip_travel_mm).collect();
    let runs = p.runs.len();
    PlannerJson {
        planner: p.name,
        runs,
        successes: ok.len(),
        success_rate: ok.len() as f64 / runs as f64,
        planning_ms_median: quantile(&mut plan_ms, 0.5),
        planning_ms_p95: quantile(&mut plan_ms, 0.95),
        smoothing_ms_median: quantile(&mut smooth_ms, 0.5),
        smoothing_ms_p95: quantile(&mut smooth_ms, 0.95),
        displacement_bound_mm_median: quantile(&mut lengths, 0.5),
        tip_travel_mm_median: quantile(&mut travels, 0.5),
        queries: names.to_vec(),
    }
}

fn query_row(index: usize, q: &BenchQuery, all: &[PlannerRuns]) -> QueryJson {
    let mut failures = BTreeMap::new();
    let mut plan_ms = Vec::new();
    let mut solved_runs: Vec<&Measured> = Vec::new();
    let mut planners = Vec::new();
    let (mut runs, mut solved) = (0, 0);
    for p in all {
        let mine: Vec<&Run> = p.runs.iter().filter(|r| r.query == index).collect();
        let ok = mine.iter().filter(|r| r.outcome.is_ok()).count();
        for r in &mine {
            match &r.outcome {
                Ok(m) => {
                    plan_ms.push(m.time_s * 1e3);
                    solved_runs.push(m);
                }
                Err((kind, _)) => *failures.entry(*kind).or_insert(0) += 1,
            }
        }
        planners.push(QueryPlannerJson { planner: p.name, runs: mine.len(), solved: ok });
        runs += mine.len();
        solved += ok;
    }
    let outcome = match solved {
        0 => "no_solution",
        s if s == runs => "solved",
        _ => "mixed",
    };
    let as_expected = q.expect.map(|e| match e {
        Expect::Solved => outcome == "solved",
        Expect::NoSolution => outcome == "no_solution",
    });
    let of = |f: &dyn Fn(&Measured) -> f64| -> Vec<f64> { solved_runs.iter().map(|m| f(m)).collect() };
    let mut resolve = of(&|m| m.stages.resolve_ms);
    let mut search = of(&|m| m.stages.planning_ms);
    let mut smoothing = of(&|m| m.stages.smoothing_ms);
    let mut timing = of(&|m| m.stages.timing_ms);
    let mut verify = of(&|m| m.stages.verify_ms);
    let mut pipeline = of(&|m| m.stages.total_ms());
    let mut travel = of(&|m| m.tip_travel_mm);
    let mut expansions = of(&|m| m.iterations as f64);
    QueryJson {
        query: q.name.clone(),
        expect: q.expect,
        runs,
        solved,
        outcome,
        as_expected,
        planning_ms_median: quantile(&mut plan_ms, 0.5),
        resolve_ms_median: quantile(&mut resolve, 0.5),
        resolve_ms_p95: quantile(&mut resolve, 0.95),
        search_ms_median: quantile(&mut search, 0.5),
        search_ms_p95: quantile(&mut search, 0.95),
        smoothing_ms_median: quantile(&mut smoothing, 0.5),
        smoothing_ms_p95: quantile(&mut smoothing, 0.95),
        timing_ms_median: quantile(&mut timing, 0.5),
        timing_ms_p95: quantile(&mut timing, 0.95),
        verify_ms_median: quantile(&mut verify, 0.5),
        verify_ms_p95: quantile(&mut verify, 0.95),
        pipeline_ms_median: quantile(&mut pipeline, 0.5),
        pipeline_ms_p95: quantile(&mut pipeline, 0.95),
        tool_travel_mm_median: quantile(&mut travel, 0.5),
        expansions_median: quantile(&mut expansions, 0.5),
        failures,
        planners,
    }
}

fn table(rows: &[PlannerJson], per_query: &[QueryJson], seeds: u64) -> Result<()> {
    print_line(&format!(
        "{:<12} {:>8} {:>11} {:>9} {:>11} {:>9} {:>11}",
        "planner", "success", "plan ms p50", "p95", "smooth p50", "p95", "length p50"
    ))?;
    for r in rows {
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
    print_line("")?;
    let width = per_query.iter().map(|q| q.query.len()).max().unwrap_or(5).max(5);
    print_line(&format!(
        "{:<width$} {:>11} {:>7} {:<11} {:>11} {:>15} {:>15} {:>15} {:>15} {:>15} {:>15} {:>10} {:>10}",
        "query",
        "expect",
        "solved",
        "outcome",
        "as expected",
        "ik ms p50/p95",
        "search p50/p95",
        "smooth p50/p95",
        "timing p50/p95",
        "verify p50/p95",
        "total p50/p95",
        "travel mm",
        "expansions"
    ))?;
    let pair = |m: f64, p: f64| format!("{m:.2}/{p:.2}");
    for q in per_query {
        let expect = match q.expect {
            Some(Expect::Solved) => "solved",
            Some(Expect::NoSolution) => "no_solution",
            None => "-",
        };
        let as_expected = match q.as_expected {
            Some(true) => "yes",
            Some(false) => "NO",
            None => "-",
        };
        print_line(&format!(
            "{:<width$} {:>11} {:>7} {:<11} {:>11} {:>15} {:>15} {:>15} {:>15} {:>15} {:>15} {:>10.1} {:>10.0}",
            q.query,
            expect,
            format!("{}/{}", q.solved, q.runs),
            q.outcome,
            as_expected,
            pair(q.resolve_ms_median, q.resolve_ms_p95),
            pair(q.search_ms_median, q.search_ms_p95),
            pair(q.smoothing_ms_median, q.smoothing_ms_p95),
            pair(q.timing_ms_median, q.timing_ms_p95),
            pair(q.verify_ms_median, q.verify_ms_p95),
            pair(q.pipeline_ms_median, q.pipeline_ms_p95),
            q.tool_travel_mm_median,
            q.expansions_median
        ))?;
    }
    print_line(&format!(
        "{} queries x {} seeds x {} planners; planning includes the goal's inverse kinematics; per query, over the solved runs: each stage apart (ik: start and goal resolution), travel of the swab tip (the tool when nothing is held), planner iterations",
        per_query.len(),
        seeds,
        rows.len()
    ))
}
