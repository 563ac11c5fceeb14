//! `swabplan serve SCENE --out DIR`: the planning service. The scene's planner is loaded once;
//! one JSON request per line on stdin, one JSON answer per line on stdout, in request order
//! (README.md, "Planning service"; `swabplan schema serve`).
//!
//! Files:
//! - `protocol`: the requests and answers (serde types) and their JSON Schema;
//! - `parse`: one input line to a request, or to its error message (line, column, field);
//! - `io`: the reader thread and its queue (a newer head update supersedes the queued ones),
//!   the writer thread that owns stdout;
//! - `session`: the state machine on the planning thread (plan, gate, hold, resume, aborts);
//! - `head`: [`head::answer_head`], the answer to a head update (the replan decisions).
//!
//! Exit status: 0 after `shutdown` or the end of input, 2 when the scene or head file is
//! invalid at start, 1 when reading stdin or writing stdout fails.

mod head;
mod io;
mod parse;
pub mod protocol;
mod session;

use std::path::PathBuf;
use std::sync::Arc;

use anyhow::{Context, Result};
use tasks::sequencer::SequenceOptions;

use io::{spawn_reader, spawn_writer, Item, Queue};
use session::{Next, Outputs, Session, Settings};

#[derive(clap::Args)]
pub struct Args {
    /// Scene file (YAML).
    scene: PathBuf,
    /// Directory the schedules are written to (created when missing): `0001-plan.csv`, ...
    #[arg(long)]
    out: PathBuf,
    /// A measured head file (YAML or JSON; `swabplan schema head`) replacing the scene's head.
    #[arg(long, value_name = "FILE")]
    head: Option<PathBuf>,
    /// Seed of the planning of the task and of every free motion.
    #[arg(long, default_value_t = 0, allow_negative_numbers = true, value_parser = crate::input::parse_seed)]
    seed: u64,
    /// The service's latency (ms): the oldest a head report is while its answer is executed
    /// (one 30 Hz camera frame to arrive, about 10 ms to answer, one frame until the next).
    #[arg(long, default_value_t = tasks::replan::DEFAULT_LATENCY_S * 1e3, value_parser = non_negative)]
    latency_ms: f64,
    /// Bound on the head's speed (mm/s), for certifications against a reported head.
    #[arg(long, default_value_t = 30.0, value_parser = non_negative)]
    head_speed_mm_s: f64,
}

/// A non-negative, finite number (clap reports the error).
fn non_negative(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        _ => Err(format!("expected a non-negative finite number, got `{text}`")),
    }
}

pub fn run(args: &Args) -> Result<()> {
    let planner = super::scene::load_with_head(&args.scene, args.head.as_deref())?;
    std::fs::create_dir_all(&args.out).with_context(|| format!("creating {}", args.out.display()))?;
    let settings = Settings {
        seed: args.seed,
        latency_ms: args.latency_ms,
        head_speed_mm_s: args.head_speed_mm_s,
        options: SequenceOptions { seed: args.seed, ..SequenceOptions::default() },
    };
    let mut session = Session::new(planner, settings, Outputs::new(args.out.clone()));
    let queue = Arc::new(Queue::default());
    spawn_reader(std::io::stdin(), Arc::clone(&queue)).context("starting the reader thread")?;
    let (send, writer) = spawn_writer(std::io::stdout()).context("starting the writer thread")?;
    let mut read_error = None;
    loop {
        let (line, next) = match queue.pop() {
            Item::Line(parsed) => session.answer(parsed),
            Item::Superseded { id, by_line } => (session.superseded(id, by_line), Next::Continue),
            Item::End => (session.end_of_input(), Next::Stop),
            Item::ReadError(e) => {
                read_error = Some(e);
                break;
            }
        };
        // A closed channel: the writer stopped at a write error, which its join reports.
        if send.send(line).is_err() || next == Next::Stop {
            break;
        }
    }
    drop(send);
    match writer.join() {
        Ok(result) => result.context("writing the answers to stdout")?,
        Err(_) => anyhow::bail!("the writer thread stopped"),
    }
    match read_error {
        Some(e) => Err(anyhow::Error::new(e).context("reading the requests from stdin")),
        None => Ok(()),
    }
}
