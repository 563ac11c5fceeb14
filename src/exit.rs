//! Exit statuses and the one-line error report.

use std::process::ExitCode;

use files::FileError;
use kinematics::KinematicsError;

/// Marks an error as invalid input (exit status 2) when no typed error in its chain says so.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct InvalidInput(pub String);

/// Marks an error as "no solution" (exit status 3).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct NoSolution(pub String);

/// Marks a command stopped early by a signal after printing what finished (exit status 1,
/// [`INTERRUPTED`]; `crate::deadline::OnSignal::Finish`).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct Interrupted(pub String);

pub const INVALID: u8 = 2;
pub const NO_SOLUTION: u8 = 3;
/// Stopped by SIGINT or SIGTERM (`crate::deadline`): "anything else".
pub const INTERRUPTED: u8 = 1;

/// The exit status an error calls for, from the typed errors in its chain.
pub fn status(error: &anyhow::Error) -> u8 {
    for cause in error.chain() {
        if cause.is::<InvalidInput>() || cause.is::<FileError>() || cause.is::<clap::Error>() {
            return INVALID;
        }
        if cause.is::<NoSolution>() {
            return NO_SOLUTION;
        }
        if cause.is::<Interrupted>() {
            return INTERRUPTED;
        }
        if let Some(k) = cause.downcast_ref::<KinematicsError>() {
            return match k {
                // No configuration has these cable lengths, or reaches this target.
                KinematicsError::Unreachable { .. }
                | KinematicsError::InconsistentCables { .. }
                | KinematicsError::CablesBeyondLimit { .. } => NO_SOLUTION,
                _ => INVALID,
            };
        }
    }
    1
}

/// Prints `swabplan: <cause>: <cause>...` on one line and returns the exit status.
pub fn report(error: &anyhow::Error) -> ExitCode {
    // The reader went away (`swabplan ... | head`): nothing to tell anyone.
    let broken_pipe = error
        .chain()
        .any(|c| c.downcast_ref::<std::io::Error>().is_some_and(|e| e.kind() == std::io::ErrorKind::BrokenPipe));
    if broken_pipe {
        return ExitCode::from(1);
    }
    let line = error.chain().map(|c| c.to_string()).collect::<Vec<_>>().join(": ");
    eprintln!("swabplan: {}", line.replace('\n', " "));
    ExitCode::from(status(error))
}

/// A usage error from the argument parser: help and version asked for go to stdout with
/// status 0; no command at all is status 2, the help on stderr.
pub fn usage(e: clap::Error) -> ExitCode {
    use clap::error::ErrorKind;
    if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
        let _ = crate::output::print_line(e.to_string().trim_end());
        return ExitCode::SUCCESS;
    }
    // No command (bare `swabplan`) or a command missing its subcommand: a usage error, the
    // help on stderr.
    if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
        eprintln!("{}", e.to_string().trim_end());
        return ExitCode::from(INVALID);
    }
    // clap's message spans several lines before its usage block; keep it on one line.
    let text = e.to_string();
    let message: Vec<&str> = text
        .lines()
        .map(str::trim)
        .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
        .filter(|l| !l.is_empty())
        .collect();
    eprintln!("swabplan: {} (see swabplan --help)", message.join(" ").trim_start_matches("error: "));
    ExitCode::from(INVALID)
}
