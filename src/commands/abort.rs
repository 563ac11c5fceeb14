//! `swabplan abort SCENE SCHEDULE.csv --at T [--seed N] [--out FILE.csv]`: from the schedule's
//! state and velocity at time T, a stop along the schedule's path, then a certified retreat out
//! of the mouth (or the tube) to park (see `tasks::abort`); the retreat's CSV continues the
//! schedule at T. What the tool holds at T comes from planning the scene's task with `--seed`;
//! the schedule must be that procedure's (every row's phase the planned one, every row its
//! configuration; else exit 2 at the first row that is not). Prints `{"success", "from_step",
//! "at", "holding", "duration_s", "min_clearance", "stop": {"by", "time_s", "distance_mm",
//! "displacement_bound_mm", "speed_mm_s"}, "legs", "rows"}`; exit 2 for a time outside the
//! schedule or a bad file, 3 when no retreat is found (naming why) or the task cannot be planned.

use std::path::PathBuf;

use anyhow::{Context, Result};
use serde::Serialize;
use tasks::abort::AbortError;
use tasks::sequencer::SequenceOptions;

use crate::exit::{InvalidInput, NoSolution};
use crate::output::print_json;

#[derive(clap::Args)]
pub struct Args {
    /// Scene file (YAML).
    scene: PathBuf,
    /// The procedure's schedule (CSV, with its `step` column).
    schedule: PathBuf,
    /// Time of the abort (s from the schedule's start).
    #[arg(long, allow_negative_numbers = true)]
    at: f64,
    /// Seed of the planning of the scene's task (as given to `swabplan run`), whose procedure
    /// says what is held at T, and of the free motion to park.
    #[arg(long, default_value_t = 0, allow_negative_numbers = true, value_parser = crate::input::parse_seed)]
    seed: u64,
    /// Write the retreat's schedule here (CSV).
    #[arg(long)]
    out: Option<PathBuf>,
}

#[derive(Serialize)]
struct Leg {
    label: String,
    step: String,
    duration_s: f64,
    displacement_bound_mm: f64,
    tip_travel_mm: f64,
}

#[derive(Serialize)]
struct Summary {
    success: bool,
    from_step: String,
    at: f64,
    holding: String,
    duration_s: f64,
    min_clearance: f64,
    stop: tasks::abort::StopSummary,
    legs: Vec<Leg>,
    rows: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    out: Option<String>,
}

pub fn run(args: &Args) -> Result<()> {
    let planner = super::scene::load(&args.scene)?;
    if let Some(out) = &args.out {
        crate::output::location::output_file("--out", out)?;
    }
    let options = SequenceOptions { seed: args.seed, ..SequenceOptions::default() };
    // What is held at T comes from the scene's task planned with the seed, which the schedule
    // must follow row by row.
    let (procedure, file) = super::scene::planned_schedule(&planner, &args.schedule, &options)?;
    let retreat = match planner.abort(&procedure, &file.schedule, args.at, &options) {
        Ok(r) => r,
        Err(e @ AbortError::Invalid(_)) => return Err(InvalidInput(e.to_string()).into()),
        Err(e @ AbortError::NoRetreat { .. }) => {
            print_json(&serde_json::json!({ "success": false, "kind": "no_retreat", "reason": e.to_string() }))?;
            return Err(NoSolution(e.to_string()).into());
        }
        Err(e) => return Err(anyhow::anyhow!("{e}")),
    };
    if let Some(out) = &args.out {
        retreat.schedule.write_csv(out).with_context(|| format!("writing {}", out.display()))?;
    }
    print_json(&Summary {
        success: true,
        from_step: retreat.from_step.to_string(),
        at: retreat.at,
        holding: format!("{:?}", retreat.holding).to_lowercase(),
        duration_s: retreat.duration(),
        min_clearance: retreat.min_clearance,
        stop: retreat.stop.clone(),
        legs: retreat
            .pieces
            .iter()
            .map(|p| Leg {
                label: p.label.clone(),
                step: p.phase.to_string(),
                duration_s: p.trajectory.duration(),
                displacement_bound_mm: p.displacement_bound_mm,
                tip_travel_mm: p.tip_travel_mm,
            })
            .collect(),
        rows: retreat.schedule.rows.len(),
        out: args.out.as_ref().map(|p| p.display().to_string()),
    })
}
