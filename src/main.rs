//! `swabplan`: the command-line program of the swab-procedure planner.
//!
//! Exit status, for every command: 0 success, 2 invalid input or usage, 3 no solution,
//! 1 anything else; the error is one line on stderr. Every JSON object printed carries
//! `"schema_version"`.

mod commands;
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
    /// Print the JSON Schema of scene files.
    Schema(commands::schema::Args),
    /// Exact reachable bounds of the tip and cable-length ranges over the angle limits.
    Workspace(commands::workspace::Args),
    /// Plan the scene's whole procedure and write the MCAP, schedules, report and plot.
    Run(commands::run::Args),
    /// Plan the scene's whole procedure, write nothing, print the report per step.
    DryRun(commands::dry_run::Args),
    /// Plan a certified retreat to park from a procedure's schedule at a given time.
    Abort(commands::abort::Args),
    /// Run the procedure over sampled patients (anatomy and head pose) for several margins.
    Sweep(commands::sweep::Args),
    /// Run a directory of regression scenes and compare each with its stated expectation.
    Suite(commands::suite::Args),
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return exit::usage(e),
    };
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
        Command::Abort(args) => commands::abort::run(&args),
        Command::Sweep(args) => commands::sweep::run(&args),
        Command::Suite(args) => commands::suite::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => exit::report(&e),
    }
}
