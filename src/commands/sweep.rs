//! `swabplan sweep`: the scene's whole procedure over sampled patients (anatomy and head pose,
//! `tasks::sweep::patient`) at each margin asked for and the scene's own, on all cores; prints
//! the success rate per margin, the failures grouped by step and reason and the smallest
//! clearance's distribution, as a table or, with --json, one JSON object. Progress on stderr
//! (a bar on a terminal, a few plain lines otherwise). Exit 0 whenever the sweep ran, failures
//! included: they are what it measures.
//!
//! The JSON output depends only on the scene, the seed, the number of variants and the margins,
//! not on the number of threads: the wall time goes to stderr.
//!
//! With `--shard K/N` it runs only shard K's patients and prints JSON lines for
//! `swabplan sweep-merge` (`tasks::sweep::shard`) instead of the summary.
//!
//! On SIGINT/SIGTERM (`crate::deadline::OnSignal::Finish`) the runs under way finish, no new
//! one starts, and the summary of the patients whose every run finished is printed, marked as
//! interrupted (the JSON's `interrupted` and `finished`); exit status 1. A shard prints
//! nothing then: its lines are whole or not at all.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;
use tasks::mcap_export::sha256_hex;
use tasks::sweep::shard::{patient_lines, HeaderTag, LoaderRefusal};
use tasks::sweep::{
    run_sweep_of_until, summarise, Outcome, Sex, Shard, ShardError, ShardHeader, Spread, Summary, SweepError,
    SweepSettings,
};

use crate::exit::{Interrupted, InvalidInput};
use crate::output::{print_json, print_line, SCHEMA_VERSION};

#[derive(clap::Args)]
pub struct Args {
    /// Scene file (YAML).
    scene: PathBuf,
    /// Number of patients (at least 1): even-numbered ones men, odd-numbered ones women.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    variants: u64,
    /// Seed of the patients and of every run's planner.
    #[arg(long, default_value_t = 0, allow_negative_numbers = true, value_parser = crate::input::parse_seed)]
    seed: u64,
    /// Margins to run at, comma-separated mm (each ≥ 0); the scene's own margin is always run,
    /// and is the one `success_rate` reports.
    #[arg(long, value_delimiter = ',', value_parser = parse_margin)]
    margins: Vec<f64>,
    /// One JSON object instead of the table.
    #[arg(long)]
    json: bool,
    /// Place the platform for each patient (`swabplan place`'s search) instead of planning the
    /// file's layout.
    #[arg(long)]
    place: bool,
    /// Run shard K of N (1 ≤ K ≤ N) only: the patients i with i mod N = K − 1 of the single
    /// run's, written as JSON lines (a header, then one line per patient) for
    /// `swabplan sweep-merge`, whatever --json says.
    #[arg(long, value_parser = parse_shard)]
    shard: Option<Shard>,
    /// The head-pose population: `clinic` (pitch ±15°, yaw ±20°, position ±10 mm) or `wide`
    /// (pitch ±20°, yaw ±30°, position ±50 mm), changes from the scene's head pose.
    #[arg(long, value_enum, default_value_t = SpreadArg::Clinic)]
    spread: SpreadArg,
}

/// `--spread`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum SpreadArg {
    Clinic,
    Wide,
}

impl From<SpreadArg> for Spread {
    fn from(s: SpreadArg) -> Self {
        match s {
            SpreadArg::Clinic => Spread::Clinic,
            SpreadArg::Wide => Spread::Wide,
        }
    }
}

/// A `--margins` value that is not a margin (clap prints it after the argument's name).
#[derive(Debug, thiserror::Error)]
enum MarginError {
    #[error("`{text}` is not a number; expected margins in mm such as 1,2,3.5")]
    NotANumber {
        text: String,
        #[source]
        source: std::num::ParseFloatError,
    },
    #[error("`{text}`: expected a finite margin of at least 0 mm")]
    OutOfRange { text: String },
}

fn parse_margin(text: &str) -> Result<f64, MarginError> {
    let t = text.trim();
    let m: f64 = t.parse().map_err(|source| MarginError::NotANumber { text: t.to_string(), source })?;
    if !(m.is_finite() && m >= 0.0) {
        return Err(MarginError::OutOfRange { text: t.to_string() });
    }
    Ok(m + 0.0) // -0 is 0
}

fn parse_shard(text: &str) -> Result<Shard, ShardError> {
    Shard::parse(text)
}

#[derive(Serialize)]
struct SweepJson<'a> {
    scene: String,
    spread: Spread,
    place: bool,
    /// Only when stopped by a signal (absent otherwise: a whole sweep's bytes are unchanged).
    #[serde(skip_serializing_if = "Option::is_none")]
    interrupted: Option<bool>,
    /// The patients summed up when interrupted: those whose every run finished.
    #[serde(skip_serializing_if = "Option::is_none")]
    finished: Option<usize>,
    #[serde(flatten)]
    summary: &'a Summary,
}

/// A sweep stopped by a signal: how many of the patients asked for finished.
#[derive(Clone, Copy, Debug)]
pub struct Stopped {
    pub finished: usize,
    pub of: usize,
}

/// `n` and `noun`, plural unless `n` is 1 ("1 margin", "3 margins").
fn count(n: usize, noun: &str) -> String {
    match (n, noun) {
        (1, _) => format!("1 {noun}"),
        (_, "man") => format!("{n} men"),
        (_, "woman") => format!("{n} women"),
        _ => format!("{n} {noun}s"),
    }
}

/// The progress display: a bar on a terminal, otherwise a plain line at every quarter.
struct Progress {
    bar: Option<ProgressBar>,
    total: usize,
    done: AtomicUsize,
    ok: AtomicUsize,
}

impl Progress {
    fn new(total: usize) -> Self {
        let bar = std::io::stderr().is_terminal().then(|| {
            let bar = ProgressBar::new(total as u64);
            if let Ok(style) = ProgressStyle::with_template(
                "{spinner} [{elapsed_precise}] {wide_bar} {pos}/{len} runs, eta {eta} {msg}",
            ) {
                bar.set_style(style);
            }
            bar
        });
        Self { bar, total, done: AtomicUsize::new(0), ok: AtomicUsize::new(0) }
    }

    fn finished(&self, o: &Outcome) {
        let ok = self.ok.fetch_add(usize::from(o.result.is_ok()), Ordering::Relaxed) + usize::from(o.result.is_ok());
        let done = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        match &self.bar {
            Some(bar) => {
                bar.set_message(format!("({ok} ok)"));
                bar.inc(1);
            }
            None => {
                let quarter = |k: usize| (k * self.total).div_ceil(4);
                if (1..=4).any(|k| done == quarter(k)) {
                    eprintln!("swabplan: sweep: {done}/{} runs done, {ok} planned", self.total);
                }
            }
        }
    }

    fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

pub fn run(args: &Args) -> Result<()> {
    let planner = super::scene::load(&args.scene)?;
    let scene = planner.scene();
    let settings = SweepSettings {
        seed: args.seed,
        variants: usize::try_from(args.variants).map_err(|_| InvalidInput("--variants is too large".into()))?,
        margins: args.margins.clone(),
        spread: args.spread.into(),
        place: args.place,
    };
    let margins = tasks::sweep::margins(scene.margin, &settings.margins).map_err(invalid)?;
    let of: Vec<usize> = match args.shard {
        Some(shard) => shard.variants(settings.variants),
        None => (0..settings.variants).collect(),
    };
    let runs = of.len().saturating_mul(margins.len());
    let progress = Progress::new(runs);
    let share = args.shard.map_or(String::new(), |s| format!("shard {s}: {} of ", of.len()));
    eprintln!(
        "swabplan: sweep: {share}{} x {} ({} mm) = {} on {}",
        count(settings.variants, "patient"),
        count(margins.len(), "margin"),
        margins.iter().map(f64::to_string).collect::<Vec<_>>().join(", "),
        count(runs, "run"),
        count(tasks::sweep::run::threads(), "thread")
    );
    let began = Instant::now();
    let stop = || crate::deadline::interrupted().is_some();
    let outcomes = run_sweep_of_until(scene, &settings, &of, &|o| progress.finished(o), &stop);
    progress.finish();
    let mut outcomes = outcomes.map_err(invalid)?;
    eprintln!("swabplan: sweep: {} in {:.1} s", count(outcomes.len(), "run"), began.elapsed().as_secs_f64());
    // A signal after the last run began interrupted nothing: the sweep is whole.
    let stopped = crate::deadline::interrupted().filter(|_| outcomes.len() < runs).map(|signal| {
        let finished = keep_finished_patients(&mut outcomes, margins.len());
        (signal, Stopped { finished, of: of.len() })
    });
    let mut times: Vec<f64> = outcomes.iter().map(|o| o.elapsed_s * 1e3).collect();
    times.sort_by(f64::total_cmp);
    let q = |p| tasks::sweep::summary::quantile(&times, p).unwrap_or(f64::NAN);
    eprintln!(
        "swabplan: sweep: per run (wall, ms, {} threads): median {:.0}, p95 {:.0}, max {:.0}",
        tasks::sweep::run::threads(),
        q(0.5),
        q(0.95),
        q(1.0)
    );
    let refusals = tasks::sweep::run::loader_refusals(scene, &margins);
    let scene_name = args.scene.display().to_string();
    if let (Some((signal, s)), Some(_)) = (&stopped, args.shard) {
        return Err(Interrupted(format!(
            "sweep: interrupted by {signal} after {} of {} patients; a shard's lines are printed whole or not \
             at all: run the shard again",
            s.finished, s.of
        ))
        .into());
    }
    if let Some(shard) = args.shard {
        let bytes = std::fs::read(&args.scene).with_context(|| format!("{scene_name}: reading it again"))?;
        let header = ShardHeader {
            schema_version: SCHEMA_VERSION,
            record: HeaderTag::Header,
            scene: scene_name,
            scene_sha256: sha256_hex(&bytes),
            version: env!("CARGO_PKG_VERSION").to_string(),
            seed: settings.seed,
            variants: settings.variants,
            margins,
            scene_margin: scene.margin,
            spread: settings.spread,
            place: settings.place,
            loader_refusals: refusals.into_iter().map(|(margin, reason)| LoaderRefusal { margin, reason }).collect(),
            shard: shard.index,
            shards: shard.count,
            patients: of.len(),
        };
        // Every line built before the first is printed: an error leaves no partial output.
        let mut lines = vec![serde_json::to_string(&header)?];
        for p in patient_lines(SCHEMA_VERSION, &outcomes) {
            lines.push(serde_json::to_string(&p)?);
        }
        return print_line(&lines.join("\n"));
    }
    let mut summary = summarise(&outcomes, settings.variants, settings.seed, scene.margin, &refusals);
    let Some((signal, stopped)) = stopped else {
        return print_summary(&scene_name, settings.spread, settings.place, &summary, args.json, None);
    };
    // The patients summed up are the finished ones: their sexes, not the whole sweep's.
    let patients = || outcomes.iter().filter(|o| o.margin == scene.margin);
    summary.men = patients().filter(|o| o.sex == Sex::Man).count();
    summary.women = patients().filter(|o| o.sex == Sex::Woman).count();
    print_summary(&scene_name, settings.spread, settings.place, &summary, args.json, Some(stopped))?;
    Err(Interrupted(format!("sweep: interrupted by {signal} after {} of {} patients", stopped.finished, stopped.of))
        .into())
}

/// Keeps the outcomes of the patients whose every one of `margins` runs finished (an
/// interrupted sweep's); returns how many patients that is.
fn keep_finished_patients(outcomes: &mut Vec<Outcome>, margins: usize) -> usize {
    let mut runs: std::collections::BTreeMap<usize, usize> = std::collections::BTreeMap::new();
    for o in outcomes.iter() {
        *runs.entry(o.variant).or_insert(0) += 1;
    }
    outcomes.retain(|o| runs.get(&o.variant) == Some(&margins));
    runs.values().filter(|&&n| n == margins).count()
}

/// Prints a sweep's summary as `sweep` does: one JSON object with `json`, else the table;
/// `stopped` marks an interrupted sweep's. `sweep-merge` prints the merged shards' with it, so
/// the bytes are the single run's.
pub fn print_summary(
    scene: &str,
    spread: Spread,
    place: bool,
    summary: &Summary,
    json: bool,
    stopped: Option<Stopped>,
) -> Result<()> {
    if json {
        return print_json(&SweepJson {
            scene: scene.to_string(),
            spread,
            place,
            interrupted: stopped.map(|_| true),
            finished: stopped.map(|s| s.finished),
            summary,
        });
    }
    table(scene, summary, stopped)
}

/// A sweep error is invalid input (exit status 2).
fn invalid(e: SweepError) -> anyhow::Error {
    InvalidInput(e.to_string()).into()
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or_else(|| "-".into(), |x| format!("{x:.digits$}"))
}

fn table(scene: &str, s: &Summary, stopped: Option<Stopped>) -> Result<()> {
    let patients = match stopped {
        None => count(s.variants, "patient"),
        Some(x) => format!("interrupted after {} of {}, the summary is theirs:", x.finished, count(x.of, "patient")),
    };
    print_line(&format!(
        "sweep of {scene}: {patients} ({}, {}), seed {}; the scene's margin {} mm",
        count(s.men, "man"),
        count(s.women, "woman"),
        s.seed,
        s.margin
    ))?;
    print_line(&format!(
        "{:>7} {:>6} {:>6} {:>8}   {:>8} {:>8} {:>8} {:>8} {:>8} {:>8}",
        "margin", "runs", "ok", "success", "clr min", "p5", "median", "p95", "max", "mean"
    ))?;
    for m in &s.by_margin {
        let c = &m.clearance.stats;
        print_line(&format!(
            "{:>7} {:>6} {:>6} {:>7.1}%   {:>8} {:>8} {:>8} {:>8} {:>8} {:>8}",
            format!("{}{}", m.margin, if m.margin == s.margin { "*" } else { "" }),
            m.runs,
            m.successes,
            100.0 * m.success_rate,
            opt(c.min, 3),
            opt(c.p5, 3),
            opt(c.median, 3),
            opt(c.p95, 3),
            opt(c.max, 3),
            opt(c.mean, 3)
        ))?;
    }
    print_line("(* the scene's margin; clearance: each successful run's smallest, in mm)")?;
    for m in &s.by_margin {
        if let Some(why) = &m.loader_refusal {
            print_line(&format!("the scene file would not load with margin {} mm: {why}", m.margin))?;
        }
    }
    let sexes: Vec<String> = s
        .by_sex
        .iter()
        .map(|x| format!("{:?} {:.1}% ({}/{})", x.sex, 100.0 * x.success_rate, x.successes, x.runs).to_lowercase())
        .collect();
    print_line(&format!("at {} mm: {}", s.margin, sexes.join(", ")))?;
    let d = &s.duration_s;
    print_line(&format!(
        "procedure duration at {} mm: min {} s, median {} s, max {} s",
        s.margin,
        opt(d.min, 1),
        opt(d.median, 1),
        opt(d.max, 1)
    ))?;
    if !s.clearance.closest.is_empty() {
        let pairs: Vec<String> =
            s.clearance.closest.iter().map(|p| format!("{}/{} {}", p.pair[0], p.pair[1], p.count)).collect();
        print_line(&format!("closest pairs at {} mm: {}", s.margin, pairs.join(", ")))?;
    }
    if let Some(p) = &s.placement {
        print_line(&format!(
            "placement at {} mm: {}/{} placed ({} at the layout), candidates tried median {} max {}",
            s.margin,
            p.placed,
            p.runs,
            p.nominal,
            opt(p.candidates_tried.median, 0),
            opt(p.candidates_tried.max, 0)
        ))?;
        for a in &p.adjustments {
            print_line(&format!(
                "  {:<6} |travel| median {} p95 {} max {} {}; at min {} max {} (of all runs: {} / {})",
                a.adjustment,
                opt(a.travel.median, 1),
                opt(a.travel.p95, 1),
                opt(a.travel.max, 1),
                a.unit,
                a.at_min,
                a.at_max,
                a.at_min_all,
                a.at_max_all
            ))?;
        }
    }
    if s.failures.is_empty() {
        return print_line("failures: none");
    }
    print_line("failures (margin, step, kind, runs: reason with its numbers as #; then one patient's own):")?;
    let kind_width = s.failures.iter().map(|f| f.kind.len()).max().unwrap_or(0);
    for f in &s.failures {
        print_line(&format!(
            "{:>7} {:>2} {:<8} {:<kind_width$} {:>8}: {}",
            f.margin,
            f.index,
            f.step,
            f.kind,
            count(f.count, "run"),
            f.reason
        ))?;
        print_line(&format!("{:>7} e.g. patient {}: {}", "", f.example_variant, f.example))?;
    }
    Ok(())
}
