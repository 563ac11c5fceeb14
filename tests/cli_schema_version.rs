//! Every JSON object the program prints carries the one current `schema_version`
//! (`tasks::SCHEMA_VERSION`): the quick commands, `bench --json` and `dry-run --json` (success
//! and failure) here; the commands that need planned files first are checked against the same
//! constant in their own tests ([`CHECKED`] says where). A command the program lists in its help
//! but neither [`CHECKED`] nor [`NO_JSON`] does fails [`every_command_has_its_schema_version_checked`].

mod support;

use std::process::Command;

/// Every command and the test file that checks its JSON objects' `schema_version`.
const CHECKED: [(&str, &str); 19] = [
    ("fk", "cli_schema_version"),
    ("cables", "cli_schema_version"),
    ("ik", "cli_schema_version"),
    ("check", "cli_schema_version"),
    ("clearance", "cli_schema_version"),
    ("schema", "cli_schema_version"),
    ("workspace", "cli_schema_version"),
    ("bench", "cli_schema_version"),
    ("dry-run", "cli_schema_version"),
    ("plan", "cli_plan"),
    ("validate", "cli_validate"),
    ("run", "cli_run"),
    ("abort", "cli_abort"),
    ("replan", "cli_replan"),
    ("sweep", "cli_sweep"),
    ("sweep-merge", "cli_sweep_shard"),
    ("suite", "regression"),
    ("place", "cli_place"),
    ("serve", "cli_serve"),
];

/// The commands that print no JSON object at all (`completions`: a shell script), and the
/// arguments that show it.
const NO_JSON: [(&str, &[&str]); 1] = [("completions", &["completions", "bash"])];

fn swabplan(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_swabplan"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the binary runs")
}

fn lines(args: &[&str]) -> Vec<serde_json::Value> {
    lines_with_status(args, 0)
}

/// The JSON lines `args` print, exiting with `status`.
fn lines_with_status(args: &[&str], status: i32) -> Vec<serde_json::Value> {
    let out = swabplan(args);
    assert_eq!(out.status.code(), Some(status), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    let v: Vec<serde_json::Value> = if args[0] == "schema" {
        vec![serde_json::from_str(&text).expect("one JSON document")]
    } else {
        text.lines().map(|l| serde_json::from_str(l).expect("each line is JSON")).collect()
    };
    assert!(!v.is_empty(), "{args:?} printed nothing");
    v
}

#[test]
fn every_quick_command_prints_the_current_schema_version() {
    const UNIT: &str = "scenes/robots/series-unit.yaml";
    let fk = lines(&["fk", "--robot", UNIT, "--angles", "30,-20", "--deg"]);
    let tip: Vec<String> =
        fk[0]["tip"]["position"].as_array().expect("fk's tip").iter().map(|x| x.to_string()).collect();
    let cables: Vec<String> = fk[0]["cables"]
        .as_array()
        .expect("fk's cables")
        .iter()
        .map(|c| c["length"].as_f64().expect("a cable length").to_string())
        .collect();
    let mut all = fk;
    all.extend(lines(&["ik", "--robot", UNIT, "--target", &tip.join(",")]));
    all.extend(lines(&["cables", "--robot", UNIT, "--lengths", &cables.join(",")]));
    all.extend(lines(&["workspace", "--robot", UNIT]));
    all.extend(lines(&["check", "scenes/clinic.yaml"]));
    all.extend(lines(&["clearance", "scenes/clinic.yaml", "--angles", "0,0,0,0,0"]));
    all.extend(lines(&["schema"]));
    assert!(all.len() >= 6);
    for v in &all {
        assert_eq!(v["schema_version"], tasks::SCHEMA_VERSION, "{v}");
    }
    assert_eq!(tasks::SCHEMA_VERSION, 2, "the rename of path_length bumped it to 2");
}

#[test]
fn bench_and_dry_run_json_carry_the_current_schema_version() {
    let bench =
        lines(&["bench", "scenes/clinic.yaml", "--queries", "1", "--seeds", "1", "--iterations", "2000", "--json"]);
    assert_eq!(bench.len(), 4, "one object per planner, then one per query");
    let ok = lines(&["dry-run", "scenes/regression/free_space.yaml", "--json"]);
    assert_eq!(ok[0]["success"], true, "{}", ok[0]);
    // A failing procedure (exit 3) still prints its object, with the version.
    let failed = lines_with_status(&["dry-run", "scenes/regression/start_in_collision.yaml", "--json"], 3);
    assert_eq!(failed[0]["success"], false, "{}", failed[0]);
    for v in bench.iter().chain(&ok).chain(&failed) {
        assert_eq!(v["schema_version"], tasks::SCHEMA_VERSION, "{v}");
    }
}

#[test]
fn every_command_has_its_schema_version_checked() {
    let out = swabplan(&["--help"]);
    assert!(out.status.success());
    let help = String::from_utf8_lossy(&out.stdout).to_string();
    let commands = support::help_commands(&help);
    let mut listed: Vec<&str> = commands.clone();
    listed.sort_unstable();
    let mut checked: Vec<&str> = CHECKED.iter().map(|(c, _)| *c).chain(NO_JSON.iter().map(|(c, _)| *c)).collect();
    checked.sort_unstable();
    for (command, args) in NO_JSON {
        let out = swabplan(args);
        assert!(out.status.success(), "{command}");
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(!text.is_empty() && !text.lines().any(|l| l.starts_with('{')), "{command} prints JSON: {text}");
    }
    assert_eq!(listed, checked, "every command of `swabplan --help` needs its schema_version check");
    // Each named test file exists and compares with the constant.
    for (command, file) in CHECKED {
        let path = format!("{}/tests/{file}.rs", env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{command}: {path}: {e}"));
        assert!(text.contains("tasks::SCHEMA_VERSION"), "{command}: {file}.rs never checks the version");
        assert!(text.contains(&format!("\"{command}\"")), "{command}: {file}.rs never runs it");
    }
}
