//! OMPL's benchmark log format, the text `ompl_benchmark_statistics.py` turns into the SQLite
//! database Planner Arena opens (the grammar in OMPL's `doc/markdown/benchmark.md`, "The
//! benchmark logfile format"): a preamble (version, experiment, host, date, the setup as a
//! `<<<| ... |>>>` block, seed, time and memory limits, runs per planner, total time, the enum
//! types), then per planner its name, its common properties, the names and types of the
//! properties of each run, one line per run (`value; ` each, empty when not measured) and `.`.
//!
//! Each run here is one query and seed; its properties: `query ENUM` and `status ENUM` (the
//! enums `query|NAME|...` and `status|solved|KIND|...`), `seed INTEGER`, `solved BOOLEAN`,
//! `time REAL` (s: goal inverse kinematics and planning; a failed run's whole attempt),
//! `simplification time REAL` (s, smoothing), `solution length REAL` (displacement bound, mm),
//! `tip travel REAL` (mm), `solution clearance REAL` (smallest certified clearance, mm),
//! `iterations INTEGER`, `graph states INTEGER` (tree or roadmap nodes).

use std::fmt::Write;
use std::path::Path;
use std::time::{SystemTime, UNIX_EPOCH};

/// What a solved run measured.
#[derive(Debug, Clone, Copy)]
pub struct Measured {
    pub time_s: f64,
    pub smoothing_s: f64,
    pub length: f64,
    pub tip_travel_mm: f64,
    pub clearance_mm: f64,
    pub iterations: usize,
    pub nodes: usize,
    /// Each stage's wall time (ms), for the per-query results (the log keeps `time_s` and
    /// `smoothing_s`).
    pub stages: planner::pipeline::StageTimes,
}

/// One run: a query (its index) with a seed; a failure is its kind and the attempt's time (s).
#[derive(Debug, Clone)]
pub struct Run {
    pub query: usize,
    pub seed: u64,
    pub outcome: Result<Measured, (&'static str, f64)>,
}

/// One planner's runs.
pub struct PlannerRuns {
    pub name: &'static str,
    pub iterations: usize,
    pub runs: Vec<Run>,
}

/// One `bench` invocation: OMPL's experiment.
pub struct Experiment<'a> {
    pub scene: &'a Path,
    pub queries: &'a [String],
    pub seeds: u64,
    /// Wall time of all runs (s).
    pub total_s: f64,
    pub planners: &'a [PlannerRuns],
}

/// The `status` enum's values: `solved`, then every failure kind of `PlanFailure::kind`.
const STATUS: [&str; 7] =
    ["solved", "start_in_collision", "goal_in_collision", "unreachable", "no_path", "time_limit", "internal"];

/// The per-run properties, in the order of each run's values.
const PROPERTIES: [&str; 11] = [
    "query ENUM",
    "status ENUM",
    "seed INTEGER",
    "solved BOOLEAN",
    "time REAL",
    "simplification time REAL",
    "solution length REAL",
    "tip travel REAL",
    "solution clearance REAL",
    "iterations INTEGER",
    "graph states INTEGER",
];

/// The log's text.
pub fn write(e: &Experiment) -> String {
    let mut s = String::new();
    let runs = e.queries.len() as u64 * e.seeds;
    // `writeln!` into a String cannot fail.
    let _ = writeln!(s, "swabplan version {}", env!("CARGO_PKG_VERSION"));
    let _ = writeln!(s, "Experiment {}", experiment_name(e.scene));
    let _ = writeln!(s, "Running on {}", hostname());
    let _ = writeln!(s, "Starting at {}", utc_now());
    let _ = writeln!(s, "<<<|");
    let _ = writeln!(s, "swabplan bench: scene {}", e.scene.display());
    let _ = writeln!(s, "queries: {}", e.queries.join(", "));
    let _ = writeln!(s, "seeds per query: 0 to {}", e.seeds.saturating_sub(1));
    let _ =
        writeln!(s, "each run: goal inverse kinematics, sampling planner, smoothing, time scaling, certified check");
    let _ = writeln!(s, "|>>>");
    let _ = writeln!(s, "0 is the random seed");
    // No per-run time limit: each run has an iteration limit (the planners' common property).
    let _ = writeln!(s, "0 seconds per run");
    let _ = writeln!(s, "0 MB per run");
    let _ = writeln!(s, "{runs} runs per planner");
    let _ = writeln!(s, "{} seconds spent to collect the data", e.total_s);
    let _ = writeln!(s, "2 enum types");
    let _ = writeln!(s, "query|{}", e.queries.join("|"));
    let _ = writeln!(s, "status|{}", STATUS.join("|"));
    let _ = writeln!(s, "{} planners", e.planners.len());
    for p in e.planners {
        let _ = writeln!(s, "{}", p.name);
        let _ = writeln!(s, "1 common properties");
        let _ = writeln!(s, "iterations limit = {}", p.iterations);
        let _ = writeln!(s, "{} properties for each run", PROPERTIES.len());
        for prop in PROPERTIES {
            let _ = writeln!(s, "{prop}");
        }
        let _ = writeln!(s, "{} runs", p.runs.len());
        for r in &p.runs {
            let values = run_values(r);
            for v in &values {
                let _ = write!(s, "{v}; ");
            }
            s.push('\n');
        }
        let _ = writeln!(s, ".");
    }
    s
}

/// One run's values in [`PROPERTIES`]' order; empty where not measured.
fn run_values(r: &Run) -> Vec<String> {
    let status = match &r.outcome {
        Ok(_) => 0,
        Err((kind, _)) => STATUS.iter().position(|s| s == kind).unwrap_or(STATUS.len() - 1),
    };
    let head = vec![r.query.to_string(), status.to_string(), r.seed.to_string()];
    let tail = match &r.outcome {
        Ok(m) => vec![
            "1".into(),
            m.time_s.to_string(),
            m.smoothing_s.to_string(),
            m.length.to_string(),
            m.tip_travel_mm.to_string(),
            if m.clearance_mm.is_finite() { m.clearance_mm.to_string() } else { String::new() },
            m.iterations.to_string(),
            m.nodes.to_string(),
        ],
        Err((_, time_s)) => {
            let mut v = vec!["0".to_string(), time_s.to_string()];
            v.resize(8, String::new());
            v
        }
    };
    head.into_iter().chain(tail).collect()
}

/// The experiment's name: the scene file's name (one word, as the format's line takes the last
/// word of `Experiment NAME`).
fn experiment_name(scene: &Path) -> String {
    let stem = scene.file_stem().map_or_else(|| "scene".into(), |s| s.to_string_lossy().into_owned());
    let name: String = stem.chars().map(|c| if c.is_whitespace() { '_' } else { c }).collect();
    format!("swabplan-bench-{name}")
}

/// The machine's name (Linux), else `unknown`: one word, as the format wants.
fn hostname() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .ok()
        .map(|h| h.trim().replace(char::is_whitespace, "_"))
        .filter(|h| !h.is_empty())
        .unwrap_or_else(|| "unknown".into())
}

/// Now as `YYYY-MM-DD HH:MM:SS UTC`.
fn utc_now() -> String {
    let secs = SystemTime::now().duration_since(UNIX_EPOCH).map_or(0, |d| d.as_secs());
    let (days, rest) = ((secs / 86_400) as i64, secs % 86_400);
    // Civil date from days since 1970-01-01 (Howard Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!("{year:04}-{month:02}-{day:02} {:02}:{:02}:{:02} UTC", rest / 3600, rest % 3600 / 60, rest % 60)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_run_has_every_value_after_time_empty() {
        let r = Run { query: 1, seed: 3, outcome: Err(("no_path", 0.25)) };
        assert_eq!(run_values(&r), ["1", "4", "3", "0", "0.25", "", "", "", "", "", ""]);
    }
}
