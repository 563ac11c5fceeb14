//! Parsing of numbers given on the command line and on standard input.

use anyhow::Result;

use crate::exit::InvalidInput;

/// A `--seed` that is not a whole number from 0 to 2^64 − 1 (clap reports it).
#[derive(Debug, thiserror::Error)]
#[error("expected a non-negative integer (0 to {max}), got `{text}`", max = u64::MAX)]
pub struct SeedError {
    text: String,
    #[source]
    source: std::num::ParseIntError,
}

/// Parses `--seed`: a whole number from 0 to 2^64 − 1 (a negative number is accepted by clap as
/// a value, so that it gets this message instead of being taken for a flag).
pub fn parse_seed(text: &str) -> std::result::Result<u64, SeedError> {
    text.trim().parse().map_err(|source| SeedError { text: text.to_string(), source })
}

/// Parses `--start-time`: `now` (the wall clock when the command starts) or an RFC 3339 date
/// and time; the log time (ns since 1970-01-01T00:00:00Z) of the recording's `t = 0`.
pub fn parse_start_time(text: &str) -> std::result::Result<u64, tasks::mcap_export::StartTimeError> {
    if text.trim() != "now" {
        return tasks::mcap_export::parse_rfc3339(text.trim());
    }
    let now = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_err(|_| {
        tasks::mcap_export::StartTimeError { text: text.into(), what: "the clock is before 1970".into() }
    })?;
    let ns = u64::try_from(now.as_nanos()).unwrap_or(u64::MAX);
    // Through the parser's range check (u32 seconds).
    let seconds = ns / 1_000_000_000;
    if seconds >= 1 << 32 {
        return Err(tasks::mcap_export::StartTimeError { text: text.into(), what: "the clock is past 2106".into() });
    }
    Ok(ns)
}

/// Parses `a,b,c` into numbers; `what` names the option in the error. Each must lie within
/// ±10 000 (mm, rad, degrees or seconds), the range of every number in the files
/// (`files::values::Finite`): nothing a command takes comes near it.
pub fn numbers(text: &str, what: &str) -> Result<Vec<f64>> {
    text.split(',')
        .map(|p| {
            let p = p.trim();
            let v = p
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| InvalidInput(format!("{what}: `{p}` is not a finite number")))?;
            if !files::values::Finite::accepts(v) {
                return Err(InvalidInput(format!("{what}: expected a number from -10000 to 10000, got `{p}`")).into());
            }
            Ok(v)
        })
        .collect()
}

/// Parses exactly `n` comma-separated numbers.
pub fn fixed<const N: usize>(text: &str, what: &str) -> Result<[f64; N]> {
    let v = numbers(text, what)?;
    <[f64; N]>::try_from(v.as_slice())
        .map_err(|_| InvalidInput(format!("{what}: expected {N} comma-separated numbers, got {}", v.len())).into())
}

/// Angles from the command line, converted from degrees when `deg` is set.
pub fn angles(text: &str, deg: bool, what: &str) -> Result<Vec<f64>> {
    let v = numbers(text, what)?;
    Ok(if deg { v.into_iter().map(f64::to_radians).collect() } else { v })
}

/// Runs `each` on every non-blank line of standard input, naming the line number in errors.
pub fn for_each_stdin_line(mut each: impl FnMut(&str) -> Result<()>) -> Result<()> {
    use std::io::BufRead;
    for (i, line) in std::io::stdin().lock().lines().enumerate() {
        let line = line.map_err(|e| InvalidInput(format!("standard input line {}: {e}", i + 1)))?;
        if line.trim().is_empty() {
            continue;
        }
        each(line.trim()).map_err(|e| {
            let msg = e.chain().map(|c| c.to_string()).collect::<Vec<_>>().join(": ");
            match crate::exit::status(&e) {
                crate::exit::INVALID => {
                    anyhow::Error::new(InvalidInput(format!("standard input line {}: {msg}", i + 1)))
                }
                _ => e.context(format!("standard input line {}", i + 1)),
            }
        })?;
    }
    Ok(())
}
