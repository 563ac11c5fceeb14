//! `swabplan`: the command-line program of the swab-procedure planner.
//!
//! Exit status, for every command: 0 success, 2 invalid input or usage, 3 no solution,
//! 1 anything else; the error is one line on stderr. Every JSON object printed carries
//! `"schema_version"`.
//!
//! Every command runs under an overall time limit (`--time-limit SECONDS`, default
//! [`Command::default_time_limit`], which each command's `--help` states: [`cli_command`]);
//! past it, or on SIGINT/SIGTERM, the program removes its temporary output files and stops
//! (status 3, resp. 1): see [`deadline`]. `sweep` and `suite` print what finished on the first
//! SIGINT/SIGTERM instead ([`Command::on_signal`]).
//!
//! Every command's `--help` ends with one example (`after_help`); the tests below parse each.

mod commands;
mod deadline;
mod exit;
mod input;
mod output;

use std::process::ExitCode;

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};

#[derive(Parser)]
#[command(name = "swabplan", version, about = "Task-level motion planner for the cruciform continuum robot")]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Overall time limit in seconds (each command's --help gives its default). Past it the
    /// command removes its temporary files, writes nothing more and exits with status 3.
    #[arg(long, global = true, value_name = "SECONDS", allow_hyphen_values = true, value_parser = deadline::parse_seconds)]
    time_limit: Option<f64>,
}

#[derive(Subcommand)]
enum Command {
    /// Forward kinematics: tip, tool, section ends and cable lengths of a configuration.
    #[command(after_help = "Example: swabplan fk --robot scenes/robots/cruciform.yaml --angles 30,-20,10,0 --deg")]
    Fk(commands::fk::Args),
    /// Angles from measured absolute cable lengths (the inverse cable map).
    #[command(
        after_help = "Example: swabplan cables --robot scenes/robots/series-unit.yaml --lengths 54.54,64.96,126.30,121.07"
    )]
    Cables(commands::cables::Args),
    /// Inverse kinematics: angles that reach a tip or tool position (and axis cone).
    #[command(
        after_help = "Example: swabplan ik --robot scenes/robots/cruciform.yaml --target 130.6,-60.4,212.1 --tool"
    )]
    Ik(commands::ik::Args),
    /// Validate a scene file and summarise it (objects, head regions, margin, start state).
    #[command(after_help = "Example: swabplan check scenes/clinic.yaml")]
    Check(commands::check::Args),
    /// Signed clearance of configurations against a scene, with the closest pair.
    #[command(after_help = "Example: swabplan clearance scenes/clinic.yaml --angles 0,10,0,-10 --deg")]
    Clearance(commands::clearance::Args),
    /// Plan one motion: sampling planner, smoothing, time scaling, cable-length schedule.
    #[command(
        after_help = "Example: swabplan plan scenes/clinic.yaml --from-start --to 0,20,0,-20 --deg --out motion.csv"
    )]
    Plan(commands::plan::Args),
    /// Check a cable-length schedule against the scene and the robot's limits.
    #[command(after_help = "Example: swabplan validate scenes/clinic.yaml out/schedule.csv --procedure")]
    Validate(commands::validate::Args),
    /// Benchmark the planners on a scene.
    #[command(after_help = "Example: swabplan bench scenes/clinic.yaml --queries 2 --seeds 3")]
    Bench(commands::bench::Args),
    /// Print the JSON Schema of scene files (`schema head`: of measured head files; `schema serve`:
    /// of the service's requests and answers).
    #[command(after_help = "Example: swabplan schema head")]
    Schema(commands::schema::Args),
    /// Exact reachable bounds of the tip and cable-length ranges over the angle limits.
    #[command(after_help = "Example: swabplan workspace --robot scenes/robots/series-unit.yaml --plot workspace.svg")]
    Workspace(commands::workspace::Args),
    /// Plan the scene's whole procedure and write the MCAP, schedules, report and plot.
    #[command(after_help = "Example: swabplan run scenes/clinic.yaml --out out/")]
    Run(commands::run::Args),
    /// Plan the scene's whole procedure, write nothing, print the report per step.
    #[command(after_help = "Example: swabplan dry-run scenes/clinic.yaml --seed 3")]
    DryRun(commands::dry_run::Args),
    /// Search the platform's adjustments for a placement with which the whole task plans.
    #[command(
        after_help = "Example: swabplan place scenes/clinic.yaml --head scenes/heads/wide_patient_63.yaml --out placed.yaml"
    )]
    Place(commands::place::Args),
    /// Plan a certified retreat to park from a procedure's schedule at a given time.
    #[command(after_help = "Example: swabplan abort scenes/clinic.yaml out/schedule.csv --at 12.5 --out retreat.csv")]
    Abort(commands::abort::Args),
    /// Answer a head report at a given time: continue, re-plan, retreat and retry, or abort.
    #[command(
        after_help = "Example: swabplan replan scenes/clinic.yaml out/schedule.csv --at 8 --head-pose 701,1,1200,0,10,180 --out replanned.csv"
    )]
    Replan(commands::replan::Args),
    /// Run the procedure over sampled patients (anatomy and head pose) for several margins.
    #[command(after_help = "Example: swabplan sweep scenes/clinic.yaml --variants 4 --margins 1,3")]
    Sweep(commands::sweep::Args),
    /// Put the shards of `sweep --shard K/N` back together: the single run's output.
    #[command(after_help = "Example: swabplan sweep-merge shard-1.jsonl shard-2.jsonl --json")]
    SweepMerge(commands::sweep_merge::Args),
    /// Run a directory of regression scenes and compare each with its stated expectation.
    #[command(after_help = "Example: swabplan suite scenes/regression --golden tests/golden")]
    Suite(commands::suite::Args),
    /// The planning service: the planner loaded once, one JSON request per line on stdin, one
    /// answer per line on stdout (README.md, "Planning service").
    #[command(after_help = "Example: swabplan serve scenes/clinic.yaml --out service/")]
    Serve(commands::serve::Args),
    /// Print a shell completion script (bash, zsh, fish, elvish, powershell) on stdout.
    #[command(after_help = "Example: swabplan completions bash")]
    Completions(commands::completions::Args),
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
            Command::Completions(_) => "completions",
        }
    }

    /// The time limit without `--time-limit` of the command named `name` (seconds; `None` for
    /// a name that is no command): generous but finite. Long for the commands that plan or
    /// certify many motions and for those that read `--stdin` streams; none for the
    /// long-running service (`serve`), which a given limit ends as a whole. Keyed by name so
    /// that each command's `--help` can state it ([`cli_command`]); the tests check that every
    /// command has one.
    fn default_time_limit(name: &str) -> Option<f64> {
        Some(match name {
            "serve" => f64::INFINITY,
            "run" | "dry-run" | "place" | "plan" | "validate" | "bench" | "abort" | "replan" | "sweep"
            | "sweep-merge" | "suite" | "fk" | "clearance" => deadline::LONG_DEFAULT_S,
            "cables" | "ik" | "check" | "schema" | "workspace" | "completions" => deadline::SHORT_DEFAULT_S,
            _ => return None,
        })
    }

    /// What the first SIGINT/SIGTERM does: the commands of many independent runs that write no
    /// file finish the runs under way and print what finished; the others stop at once.
    fn on_signal(&self) -> deadline::OnSignal {
        match self {
            Command::Sweep(_) | Command::Suite(_) => deadline::OnSignal::Finish,
            _ => deadline::OnSignal::Exit,
        }
    }
}

/// The `--time-limit` help of a command whose default is `seconds`.
fn time_limit_help(command: &str, seconds: f64) -> String {
    let default = if seconds.is_finite() {
        format!("default for {command}: {seconds} s")
    } else {
        format!("default for {command}: none; given, it bounds the whole session")
    };
    format!(
        "Overall time limit in seconds ({default}). Past it the command removes its temporary files, \
         writes nothing more and exits with status 3"
    )
}

/// The program's clap command: the derived one, each command's `--time-limit` help stating
/// that command's own default from [`Command::default_time_limit`]. (`--time-limit` is global:
/// clap copies the program's into every command that has none of that id when building, so
/// each command is given its own copy, with its own help, before that; a value given after the
/// command's name still reaches the program's.)
fn cli_command() -> clap::Command {
    let mut cli = Cli::command();
    let Some(time_limit) = cli.get_arguments().find(|a| a.get_id() == "time_limit").cloned() else { return cli };
    let names: Vec<String> = cli.get_subcommands().map(|c| c.get_name().to_string()).collect();
    for name in names {
        let Some(seconds) = Command::default_time_limit(&name) else { continue };
        let arg = time_limit.clone().help(time_limit_help(&name, seconds));
        cli = cli.mut_subcommand(&name, |c| c.arg(arg));
    }
    cli
}

fn main() -> ExitCode {
    let cli = match cli_command().try_get_matches().and_then(|m| Cli::from_arg_matches(&m)) {
        Ok(cli) => cli,
        Err(e) => return exit::usage(e),
    };
    let name = cli.command.name();
    let limit = cli.time_limit.or_else(|| Command::default_time_limit(name)).unwrap_or(deadline::LONG_DEFAULT_S);
    if let Err(e) = deadline::start(name, limit, cli.command.on_signal()) {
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
        Command::Completions(args) => commands::completions::run(&args, cli_command()),
    };
    // From here on the watchdog stays out of the way (or, if it already fired, ends the process).
    deadline::finish();
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => exit::report(&e),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every command's example: the last line of its `--help`, `Example: swabplan ...`.
    fn examples() -> Vec<(String, String)> {
        let mut cli = cli_command();
        cli.get_subcommands_mut()
            .filter(|c| c.get_name() != "help")
            .map(|c| {
                let help = c.render_help().to_string();
                let last = help.trim_end().lines().last().unwrap_or_default().trim().to_string();
                (c.get_name().to_string(), last)
            })
            .collect()
    }

    #[test]
    fn every_command_has_a_default_time_limit() {
        for c in cli_command().get_subcommands().filter(|c| c.get_name() != "help") {
            assert!(Command::default_time_limit(c.get_name()).is_some(), "{} has no default time limit", c.get_name());
        }
    }

    #[test]
    fn every_example_parses_as_its_own_command() {
        let examples = examples();
        assert_eq!(examples.len(), 20, "one example per command: {examples:?}");
        for (name, line) in examples {
            let argv = line.strip_prefix("Example: ").unwrap_or_else(|| panic!("{name}: help ends with `{line}`"));
            let argv: Vec<&str> = argv.split_whitespace().collect();
            assert_eq!(argv.first(), Some(&"swabplan"), "{name}: {line}");
            assert_eq!(argv.get(1), Some(&name.as_str()), "{name}: {line}");
            let parsed = cli_command()
                .try_get_matches_from(&argv)
                .and_then(|m| Cli::from_arg_matches(&m))
                .unwrap_or_else(|e| panic!("{name}: `{line}` does not parse: {e}"));
            assert_eq!(parsed.command.name(), name);
            // The shipped files it names exist (outputs and files of an earlier run aside).
            for file in argv.iter().filter(|a| a.starts_with("scenes/") || a.starts_with("tests/")) {
                let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
                assert!(path.exists(), "{name}: `{line}` names {file}, which is not in the repository");
            }
        }
    }
}
