//! `swabplan`: the command-line program of the swab-procedure planner.
//!
//! Exit status, for every command: 0 success, 2 invalid input or usage, 3 no solution,
//! 1 anything else; the error is one line on stderr. Every JSON object printed carries
//! `"schema_version"`.
//!
//! Every command runs under an overall time limit (`--time-limit SECONDS`, default
//! [`Command::default_time_limit`]); past it, or on SIGINT/SIGTERM, the program removes its
//! temporary output files and stops (status 3, resp. 1): see [`deadline`].

mod commands;
mod deadline;
mod exit;
mod input;
mod output;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(name = "swabplan", version, about = "Task-level motion planner for the cruciform continuum robot")]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Overall time limit in seconds (default 600 for run, dry-run, plan, validate, bench, abort,
    /// replan, sweep, suite, place, fk and clearance; none for serve, whose whole session it
    /// bounds; 60 for the others). Past it the command removes its temporary files, writes
    /// nothing more and exits with status 3.
    #[arg(long, global = true, value_name = "SECONDS", allow_hyphen_values = true, value_parser = deadline::parse_seconds)]
    time_limit: Option<f64>,
}

#[derive(Subcommand)]
enum Command {
    /// Forward kinematics: tip, tool, section ends and cable lengths of a configuration.
    Fk(commands::fk::Args),
    /// Angles from measured absolute cable lengths (the inverse cable map).
    Cables(commands::cables::Args),
    /// Inverse kinematics: angles that reach a tip or tool position (and axis cone).
    Ik(commands::ik::Args),
    /// Validate a scene file and summarise it (objects, head regions, margin, start state).
    Check(commands::check::Args),
    /// Signed clearance of configurations against a scene, with the closest pair.
    Clearance(commands::clearance::Args),
    /// Plan one motion: sampling planner, smoothing, time scaling, cable-length schedule.
    Plan(commands::plan::Args),
    /// Check a cable-length schedule against the scene and the robot's limits.
    Validate(commands::validate::Args),
    /// Benchmark the planners on a scene.
    Bench(commands::bench::Args),
    /// Print the JSON Schema of scene files (`schema head`: of measured head files; `schema serve`:
    /// of the service's requests and answers).
    Schema(commands::schema::Args),
    /// Exact reachable bounds of the tip and cable-length ranges over the angle limits.
    Workspace(commands::workspace::Args),
    /// Plan the scene's whole procedure and write the MCAP, schedules, report and plot.
    Run(commands::run::Args),
    /// Plan the scene's whole procedure, write nothing, print the report per step.
    DryRun(commands::dry_run::Args),
    /// Search the platform's adjustments for a placement with which the whole task plans.
    Place(commands::place::Args),
    /// Plan a certified retreat to park from a procedure's schedule at a given time.
    Abort(commands::abort::Args),
    /// Answer a head report at a given time: continue, re-plan, retreat and retry, or abort.
    Replan(commands::replan::Args),
    /// Run the procedure over sampled patients (anatomy and head pose) for several margins.
    Sweep(commands::sweep::Args),
    /// Put the shards of `sweep --shard K/N` back together: the single run's output.
    SweepMerge(commands::sweep_merge::Args),
    /// Run a directory of regression scenes and compare each with its stated expectation.
    Suite(commands::suite::Args),
    /// The planning service: the planner loaded once, one JSON request per line on stdin, one
    /// answer per line on stdout (README.md, "Planning service").
    Serve(commands::serve::Args),
}

impl Command {
    /// The command's name on the command line.
    fn name(&self) -> &'static str {
        match self {
            Command::Fk(_) => "fk",
            Command::Cables(_) => "cables",
            Command::Ik(_) => "ik",
            Command::Check(_) => "check",
            Command::Clearance(_) => "clearance",
            Command::Plan(_) => "plan",
            Command::Validate(_) => "validate",
            Command::Bench(_) => "bench",
            Command::Schema(_) => "schema",
            Command::Workspace(_) => "workspace",
            Command::Run(_) => "run",
            Command::DryRun(_) => "dry-run",
            Command::Place(_) => "place",
            Command::Abort(_) => "abort",
            Command::Replan(_) => "replan",
            Command::Sweep(_) => "sweep",
            Command::SweepMerge(_) => "sweep-merge",
            Command::Suite(_) => "suite",
            Command::Serve(_) => "serve",
        }
    }

    /// The time limit without `--time-limit` (seconds): generous but finite. Long for the
    /// commands that plan or certify many motions and for those that read `--stdin` streams;
    /// none for the long-running service (`serve`), which a given limit ends as a whole.
    fn default_time_limit(&self) -> f64 {
        match self {
            Command::Serve(_) => f64::INFINITY,
            Command::Run(_)
            | Command::DryRun(_)
            | Command::Place(_)
            | Command::Plan(_)
            | Command::Validate(_)
            | Command::Bench(_)
            | Command::Abort(_)
            | Command::Replan(_)
            | Command::Sweep(_)
            | Command::SweepMerge(_)
            | Command::Suite(_)
            | Command::Fk(_)
            | Command::Clearance(_) => deadline::LONG_DEFAULT_S,
            Command::Cables(_) | Command::Ik(_) | Command::Check(_) | Command::Schema(_) | Command::Workspace(_) => {
                deadline::SHORT_DEFAULT_S
            }
        }
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return exit::usage(e),
    };
    let limit = cli.time_limit.unwrap_or_else(|| cli.command.default_time_limit());
    if let Err(e) = deadline::start(cli.command.name(), limit) {
        return exit::report(&anyhow::Error::new(e).context("starting the time-limit watchdog"));
    }
    let result = match cli.command {
        Command::Fk(args) => commands::fk::run(&args),
        Command::Cables(args) => commands::cables::run(&args),
        Command::Workspace(args) => commands::workspace::run(&args),
        Command::Schema(args) => commands::schema::run(&args),
        Command::Ik(args) => commands::ik::run(&args),
        Command::Check(args) => commands::check::run(&args),
        Command::Plan(args) => commands::plan::run(&args),
        Command::Validate(args) => commands::validate::run(&args),
        Command::Bench(args) => commands::bench::run(&args),
        Command::Clearance(args) => commands::clearance::run(&args),
        Command::Run(args) => commands::run::run(&args),
        Command::DryRun(args) => commands::dry_run::run(&args),
        Command::Place(args) => commands::place::run(&args),
        Command::Abort(args) => commands::abort::run(&args),
        Command::Replan(args) => commands::replan::run(&args),
        Command::Sweep(args) => commands::sweep::run(&args),
        Command::SweepMerge(args) => commands::sweep_merge::run(&args),
        Command::Suite(args) => commands::suite::run(&args),
        Command::Serve(args) => commands::serve::run(&args),
    };
    // From here on the watchdog stays out of the way (or, if it already fired, ends the process).
    deadline::finish();
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => exit::report(&e),
    }
}
