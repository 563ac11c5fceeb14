//! `bench --queries FILE` and `bench --log FILE` (issue 14): queries of every goal kind from a
//! YAML file with their expected outcome, per-query results, a mismatch reported with status 3,
//! bad files at their `FILE:LINE:COLUMN`, and the runs in OMPL's benchmark log format, read
//! here by a small reader written from the format's grammar (OMPL's `doc/markdown/benchmark.md`,
//! "The benchmark logfile format"), not by the program's writer.

mod support;

use std::path::Path;

use serde_json::Value;
use support::{swabplan, temp_dir};

const EXAMPLE: &str = "scenes/bench/clinic-queries.yaml";

fn json_lines(out: &std::process::Output) -> Vec<Value> {
    String::from_utf8_lossy(&out.stdout).lines().map(|l| serde_json::from_str(l).expect("JSON line")).collect()
}

/// What the reader found in a log.
#[derive(Debug)]
struct Log {
    experiment: String,
    runs_per_planner: usize,
    enums: Vec<Vec<String>>,
    /// Per planner: its name, its property names (with types) and its runs' values.
    planners: Vec<(String, Vec<String>, Vec<Vec<String>>)>,
}

/// Reads OMPL's benchmark log by its grammar; panics with the line where it does not fit.
fn read_log(text: &str) -> Log {
    let mut lines = text.lines().peekable();
    let mut next = |what: &str| lines.next().unwrap_or_else(|| panic!("log ends before {what}")).to_string();
    let version = next("the version");
    assert!(version.split_whitespace().nth(1) == Some("version"), "version line: {version}");
    let experiment = next("the experiment");
    let experiment = experiment.strip_prefix("Experiment ").expect("`Experiment NAME`").to_string();
    assert!(next("the host").starts_with("Running on "));
    assert!(next("the date").starts_with("Starting at "));
    assert_eq!(next("the setup"), "<<<|");
    while next("the end of the setup") != "|>>>" {}
    let count = |line: String, suffix: &str| -> f64 {
        let v = line.strip_suffix(suffix).unwrap_or_else(|| panic!("`{line}` should end with `{suffix}`"));
        v.trim().parse().unwrap_or_else(|_| panic!("`{line}`: a number before `{suffix}`"))
    };
    count(next("the seed"), " is the random seed");
    count(next("the time limit"), " seconds per run");
    count(next("the memory limit"), " MB per run");
    let runs_per_planner = count(next("the run count"), " runs per planner") as usize;
    assert!(count(next("the total time"), " seconds spent to collect the data") > 0.0);
    let n_enums = count(next("the enum count"), " enum types") as usize;
    let enums: Vec<Vec<String>> =
        (0..n_enums).map(|_| next("an enum").split('|').map(str::to_string).collect()).collect();
    let n_planners = count(next("the planner count"), " planners") as usize;
    let mut planners = Vec::new();
    for _ in 0..n_planners {
        let name = next("a planner name");
        let common = count(next("the common properties"), " common properties") as usize;
        for _ in 0..common {
            assert!(next("a common property").contains(" = "));
        }
        let n_props = count(next("the property count"), " properties for each run") as usize;
        let props: Vec<String> = (0..n_props).map(|_| next("a property")).collect();
        for p in &props {
            let ty = p.rsplit(' ').next().unwrap();
            assert!(["BOOLEAN", "INTEGER", "REAL", "ENUM"].contains(&ty), "property type of `{p}`");
        }
        let n_runs = count(next("the run count"), " runs") as usize;
        let mut runs = Vec::new();
        for _ in 0..n_runs {
            let line = next("a run");
            let body = line.strip_suffix("; ").unwrap_or_else(|| panic!("a run ends with `; `: {line}"));
            runs.push(body.split("; ").map(str::to_string).collect::<Vec<_>>());
        }
        assert_eq!(next("the planner's end"), ".");
        planners.push((name, props, runs));
    }
    assert!(lines.next().is_none(), "nothing after the last planner");
    Log { experiment, runs_per_planner, enums, planners }
}

#[test]
fn the_example_queries_give_their_expected_outcomes_and_an_ompl_log() {
    let dir = temp_dir("bench-queries-log");
    let log = dir.join("sub").join("bench.log");
    let out = swabplan(&[
        "bench",
        "scenes/clinic.yaml",
        "--queries",
        EXAMPLE,
        "--seeds",
        "1",
        "--json",
        "--log",
        log.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let rows = json_lines(&out);
    let planners: Vec<&Value> =
        rows.iter().filter(|r| r.get("planner").is_some() && r.get("query").is_none()).collect();
    let queries: Vec<&Value> = rows.iter().filter(|r| r.get("query").is_some()).collect();
    assert_eq!(planners.len(), 3);
    let names: Vec<&str> = queries.iter().map(|q| q["query"].as_str().unwrap()).collect();
    assert_eq!(
        names,
        ["park-to-bent", "bent-to-park-holding", "park-to-mouth-tool", "park-to-mouth-swab-tip", "swab-tip-in-torso"]
    );
    for q in &queries {
        assert_eq!(q["schema_version"], tasks::SCHEMA_VERSION);
        assert_eq!(q["runs"], 3, "3 planners x 1 seed");
        assert_eq!(q["as_expected"], true, "{q}");
    }
    assert_eq!(queries[4]["outcome"], "no_solution");
    assert_eq!(queries[4]["solved"], 0);
    assert_eq!(queries[3]["outcome"], "solved");

    let text = std::fs::read_to_string(&log).expect("the log is written");
    let parsed = read_log(&text);
    assert_eq!(parsed.experiment, "swabplan-bench-clinic");
    assert_eq!(parsed.runs_per_planner, 5, "5 queries x 1 seed");
    assert_eq!(parsed.enums[0][0], "query");
    assert_eq!(&parsed.enums[0][1..], names.as_slice());
    let names_of: Vec<&str> = parsed.planners.iter().map(|p| p.0.as_str()).collect();
    assert_eq!(names_of, ["rrt-connect", "rrt-star", "prm"]);
    for (planner, props, runs) in &parsed.planners {
        assert_eq!(runs.len(), 5, "{planner}");
        let col = |name: &str| props.iter().position(|p| p.rsplit_once(' ').unwrap().0 == name).expect(name);
        let (query, solved, time, length) = (col("query"), col("solved"), col("time"), col("solution length"));
        for (i, run) in runs.iter().enumerate() {
            assert_eq!(run.len(), props.len(), "{planner} run {i}: one value per property");
            for (v, p) in run.iter().zip(props) {
                let ok = v.is_empty()
                    || match p.rsplit(' ').next().unwrap() {
                        "BOOLEAN" => v == "0" || v == "1",
                        "INTEGER" | "ENUM" => v.parse::<u64>().is_ok(),
                        _ => v.parse::<f64>().is_ok_and(f64::is_finite),
                    };
                assert!(ok, "{planner} run {i}: `{v}` is not a {p}");
            }
            // The JSON's per-query outcomes and the log's runs agree.
            assert_eq!(run[query], i.to_string(), "one seed: run i is query i");
            let expected_solved = if i == 4 { "0" } else { "1" };
            assert_eq!(run[solved], expected_solved, "{planner} run {i}");
            assert!(run[time].parse::<f64>().unwrap() >= 0.0);
            assert_eq!(run[length].is_empty(), i == 4, "a failed run has no length");
        }
    }
}

/// The per-query stage keys (`bench`'s README paragraph), each a median and a 95th percentile.
const STAGES: [&str; 5] = ["resolve_ms", "search_ms", "smoothing_ms", "timing_ms", "verify_ms"];

#[test]
fn bench_runs_only_the_planners_named_and_reports_each_stage_per_query() {
    let out = swabplan(&[
        "bench",
        "scenes/clinic.yaml",
        "--queries",
        EXAMPLE,
        "--seeds",
        "2",
        "--planner",
        "prm",
        "--planner",
        "rrt-connect",
        "--planner",
        "prm",
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let rows = json_lines(&out);
    let planners: Vec<&str> = rows
        .iter()
        .filter(|r| r.get("query").is_none())
        .map(|r| r["planner"].as_str().expect("a planner row"))
        .collect();
    assert_eq!(planners, ["prm", "rrt-connect"], "in the order given, each once");
    let queries: Vec<&Value> = rows.iter().filter(|r| r.get("query").is_some()).collect();
    assert_eq!(queries.len(), 5);
    let num = |q: &Value, key: &str| q[key].as_f64().unwrap_or_else(|| panic!("{key} is a number in {q}"));
    for q in &queries[..4] {
        assert_eq!(q["schema_version"], tasks::SCHEMA_VERSION);
        assert_eq!(q["runs"], 4, "2 planners x 2 seeds");
        assert_eq!(q["solved"], 4, "{q}");
        let (total, total_p95) = (num(q, "pipeline_ms_median"), num(q, "pipeline_ms_p95"));
        assert!(total > 0.0 && total_p95 >= total, "{q}");
        for stage in STAGES {
            let (m, p) = (num(q, &format!("{stage}_median")), num(q, &format!("{stage}_p95")));
            assert!(m >= 0.0 && p >= m, "{stage}: median {m}, p95 {p}");
            // Each run's sum is at least each of its stages, so every order statistic is too.
            assert!(total >= m && total_p95 >= p, "{stage}: {m}/{p} above the pipeline's {total}/{total_p95}");
        }
        assert!(num(q, "tool_travel_mm_median") > 0.0, "{q}");
        assert!(num(q, "expansions_median") >= 0.0, "{q}");
    }
    // The torso query never solves: nothing to take a median of.
    let torso = queries[4];
    assert_eq!(torso["solved"], 0);
    for key in ["pipeline_ms_median", "resolve_ms_p95", "tool_travel_mm_median", "expansions_median"] {
        assert!(torso[key].is_null(), "{key}: {}", torso[key]);
    }

    let table = swabplan(&["bench", "scenes/clinic.yaml", "--queries", "1", "--seeds", "1", "--planner", "rrt-star"]);
    assert_eq!(table.status.code(), Some(0));
    let text = String::from_utf8_lossy(&table.stdout);
    assert!(text.contains("rrt-star") && !text.contains("rrt-connect") && !text.contains("\nprm"), "{text}");
    assert!(text.contains("search p50/p95") && text.contains("expansions"), "{text}");
}

#[test]
fn an_unknown_planner_is_a_usage_error() {
    let out = swabplan(&["bench", "scenes/clinic.yaml", "--queries", "1", "--seeds", "1", "--planner", "rrt"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty(), "nothing benchmarked");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("rrt-connect") && err.contains("rrt-star") && err.contains("prm"), "{err}");
}

#[test]
fn a_query_not_as_expected_is_status_3_after_the_results() {
    let dir = temp_dir("bench-queries-mismatch");
    let file = dir.join("q.yaml");
    std::fs::write(
        &file,
        "queries:\n  - name: torso\n    goal: { swab_tip: { position: [840, 0, 900] } }\n    expect: solved\n",
    )
    .unwrap();
    let out = swabplan(&["bench", "scenes/clinic.yaml", "--queries", file.to_str().unwrap(), "--seeds", "1", "--json"]);
    assert_eq!(out.status.code(), Some(3), "{}", String::from_utf8_lossy(&out.stderr));
    let rows = json_lines(&out);
    let q = rows.iter().find(|r| r["query"] == "torso").expect("the query's results are printed");
    assert_eq!(q["as_expected"], false);
    assert_eq!(q["outcome"], "no_solution");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("queries not as expected: torso (expected solved, 0 of 3 runs solved)"), "{err}");
}

/// `bench` on a queries file with `text`: status 2 and the located error.
fn refused(tag: &str, text: &str, want: &str) {
    let dir = temp_dir(&format!("bench-queries-{tag}"));
    let file = dir.join("q.yaml");
    std::fs::write(&file, text).unwrap();
    let out = swabplan(&["bench", "scenes/clinic.yaml", "--queries", file.to_str().unwrap(), "--seeds", "1"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{tag}: {err}");
    let want = format!("swabplan: {}:{want}", file.display());
    assert!(err.starts_with(&want), "{tag}: wanted `{want}`, got `{err}`");
    assert!(out.stdout.is_empty(), "{tag}: nothing benchmarked");
}

#[test]
fn bad_query_files_are_refused_at_their_line_and_column() {
    let q = |goal: &str, expect: &str| format!("queries:\n  - name: a\n    goal: {goal}\n    expect: {expect}\n");
    refused("expect", &q("{ angles_deg: [1, 0, 0, 0] }", "maybe"), "4:13: queries[0].expect: unknown variant `maybe`");
    refused(
        "two-goals",
        &q("{ angles_deg: [1, 0, 0, 0], tool: { position: [0, 0, 0] } }", "solved"),
        "3:11: queries[0].goal: expected exactly one of `angles_deg`, `tool` and `swab_tip`",
    );
    refused(
        "angle-range",
        &q("{ angles_deg: [1, 0, 7200, 0] }", "solved"),
        "3:32: queries[0].goal.angles_deg[2]: expected an angle in degrees from -360 to 360",
    );
    refused(
        "unknown",
        &q("{ angles_deg: [1, 0, 0, 0], speed: 3 }", "solved"),
        "3:39: queries[0].goal.speed: unknown field `speed`",
    );
    refused(
        "name",
        "queries:\n  - name: a b\n    goal: { angles_deg: [1, 0, 0, 0] }\n    expect: solved\n",
        "2:11: queries[0].name: expected a name of letters, digits",
    );
    refused(
        "start",
        "queries:\n  - name: a\n    start: home\n    goal: { angles_deg: [1, 0, 0, 0] }\n    expect: solved\n",
        "3:12: queries[0].start: expected `park` or { angles_deg: [...], stage: MM }, got `home`",
    );
    refused("empty", "queries: []\n", "1:10: queries: expected at least one query");
    refused("missing", "queries:\n  - name: a\n    expect: solved\n", "2:5: queries[0]: missing field `goal`");
}

#[test]
fn a_query_the_planner_cannot_take_is_invalid_input() {
    // Three angles for a four-section robot: a mistake in the query, not a benchmark result.
    refused(
        "angle-count",
        "queries:\n  - name: short\n    goal: { angles_deg: [1, 0, 0] }\n    expect: solved\n",
        " query `short`: ",
    );
}

/// The real `ompl_benchmark_statistics.py` (Debian's `ompl-demos` installs it as
/// `/usr/bin/ompl_benchmark_statistics`) turns the log into a SQLite database holding every
/// run. Not in CI: `cargo test --test cli_bench_queries -- --ignored` where it is installed
/// (with python3).
#[test]
#[ignore = "needs OMPL's ompl_benchmark_statistics script and python3"]
fn ompls_own_script_reads_the_log() {
    let script = ["/usr/bin/ompl_benchmark_statistics", "/usr/share/ompl/scripts/ompl_benchmark_statistics.py"]
        .into_iter()
        .find(|p| Path::new(p).exists())
        .expect("ompl_benchmark_statistics is installed (apt-get install ompl-demos)");
    let dir = temp_dir("bench-queries-ompl");
    let (log, db) = (dir.join("bench.log"), dir.join("bench.db"));
    let out = swabplan(&[
        "bench",
        "scenes/clinic.yaml",
        "--queries",
        EXAMPLE,
        "--seeds",
        "2",
        "--log",
        log.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let run = std::process::Command::new("python3")
        .args([script, log.to_str().unwrap(), "-d", db.to_str().unwrap()])
        .output()
        .expect("python3 runs");
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let query = "import sqlite3, sys; c = sqlite3.connect(sys.argv[1]); \
        print(c.execute('select count(*), sum(solved) from runs').fetchone()); \
        print(sorted(r[0] for r in c.execute('select name from plannerConfigs')))";
    let counted = std::process::Command::new("python3").args(["-c", query, db.to_str().unwrap()]).output().unwrap();
    let text = String::from_utf8_lossy(&counted.stdout);
    // 3 planners x 5 queries x 2 seeds; the torso query never solves: 3 x 4 x 2 solved.
    assert_eq!(text, "(30, 24)\n['prm', 'rrt-connect', 'rrt-star']\n", "{}", String::from_utf8_lossy(&counted.stderr));
}
