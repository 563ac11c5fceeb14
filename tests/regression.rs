//! The planner's regression suite: every scene of scenes/regression/ (format and bounds in its
//! README.md) planned with its expectation's seed, checked against its expectation, planned a
//! second time for identical bytes, and compared with its golden file in tests/golden/.
//!
//! The golden files change only deliberately:
//! `SWABPLAN_UPDATE_GOLDEN=1 cargo test --test regression` rewrites them from this run.

mod support;

use support::swabplan;

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::Output;
use std::sync::OnceLock;

use tasks::regression::{
    compare_golden, golden_path, golden_text, run_scene, scene_files, update_requested, ExpectedOutcome, Observed,
    SceneRun, INVALID_SCENE, UPDATE_ENV,
};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn scenes_dir() -> PathBuf {
    root().join("scenes/regression")
}

fn golden_dir() -> PathBuf {
    root().join("tests/golden")
}

/// Every scene, run twice (the runs are shared by the tests of this file).
fn runs() -> &'static [(SceneRun, SceneRun)] {
    static RUNS: OnceLock<Vec<(SceneRun, SceneRun)>> = OnceLock::new();
    RUNS.get_or_init(|| {
        let files = scene_files(&scenes_dir()).expect("scenes/regression/ lists");
        files
            .iter()
            .map(|f| {
                let first = run_scene(f).unwrap_or_else(|e| panic!("invalid regression scene: {e}"));
                let second = run_scene(f).unwrap_or_else(|e| panic!("invalid regression scene: {e}"));
                (first, second)
            })
            .collect()
    })
}

#[test]
fn every_scene_meets_its_expectation() {
    let mut failures = Vec::new();
    for (run, _) in runs() {
        for m in run.mismatches() {
            failures.push(format!("{}: {m}", run.name));
        }
    }
    assert!(failures.is_empty(), "{} mismatch(es):\n{}", failures.len(), failures.join("\n"));
}

#[test]
fn two_runs_of_a_scene_give_identical_bytes() {
    for (a, b) in runs() {
        assert!(
            a.csv.is_some() == matches!(a.observed, Observed::Success),
            "{}: a CSV exactly when it succeeds",
            a.name
        );
        assert_eq!(a.observed, b.observed, "{}: outcome", a.name);
        if a.csv != b.csv {
            let (x, y) = (a.csv.as_deref().unwrap_or(""), b.csv.as_deref().unwrap_or(""));
            let at = x.lines().zip(y.lines()).position(|(l, m)| l != m);
            panic!("{}: the two schedule.csv differ (first at data line {at:?})", a.name);
        }
        assert_eq!(golden_text(a), golden_text(b), "{}: the golden records differ", a.name);
    }
}

#[test]
fn every_run_matches_its_golden_file() {
    let dir = golden_dir();
    let update = update_requested();
    if update {
        std::fs::create_dir_all(&dir).expect("tests/golden/");
    }
    let mut problems = Vec::new();
    let mut names = BTreeSet::new();
    for (run, _) in runs() {
        let path = golden_path(&dir, run);
        names.insert(path.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default());
        let fresh = golden_text(run);
        match std::fs::read_to_string(&path) {
            Ok(stored) if stored == fresh => {}
            Ok(_) | Err(_) if update => {
                std::fs::write(&path, &fresh).unwrap_or_else(|e| panic!("writing {}: {e}", path.display()));
                eprintln!("updated {}", path.display());
            }
            Ok(stored) => {
                // Within the numeric tolerance (another machine's rounding) is a match.
                if let Err(at) = compare_golden(&stored, &fresh) {
                    problems.push(format!(
                        "{}: differs from this run at {at}; if the change is intended, rewrite it with \
                         {UPDATE_ENV}=1 cargo test --test regression",
                        path.display()
                    ));
                }
            }
            Err(e) => problems.push(format!(
                "{}: no golden file ({e}); create it with {UPDATE_ENV}=1 cargo test --test regression",
                path.display()
            )),
        }
    }
    // A golden file whose scene is gone would silently stop guarding anything.
    if let Ok(entries) = std::fs::read_dir(&dir) {
        for e in entries.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            if name.ends_with(".golden") && !names.contains(&name) {
                problems.push(format!("tests/golden/{name}: no scene of that name in scenes/regression/; delete it"));
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn every_failure_kind_the_suite_expects_is_produced_with_its_reason() {
    // Expected kind → the scenes expecting it, and whether one produced it with a reason.
    let mut expected: BTreeMap<String, Vec<String>> = BTreeMap::new();
    let mut produced: BTreeMap<String, Vec<String>> = BTreeMap::new();
    for (run, _) in runs() {
        let kind = match &run.expectation.outcome {
            ExpectedOutcome::Success => continue,
            ExpectedOutcome::Failure { kind, .. } => kind.name().to_string(),
            ExpectedOutcome::InvalidScene => INVALID_SCENE.to_string(),
        };
        expected.entry(kind.clone()).or_default().push(run.name.clone());
        let got = match &run.observed {
            Observed::Failure { kind, reason, .. } => Some((kind.name().to_string(), reason)),
            Observed::InvalidScene { reason } => Some((INVALID_SCENE.to_string(), reason)),
            Observed::Success => None,
        };
        if let Some((k, reason)) = got {
            assert!(!reason.trim().is_empty(), "{}: failure {k} with an empty reason", run.name);
            produced.entry(k).or_default().push(format!("{}: {reason}", run.name));
        }
    }
    for (kind, scenes) in &expected {
        let got = produced.get(kind);
        assert!(got.is_some(), "failure kind {kind} is expected by {scenes:?} but no scene produced it");
        eprintln!("{kind}: {}", got.map(|g| g.join(" | ")).unwrap_or_default());
    }
    // The issue's list: these failures must each be pinned by a scene.
    for kind in ["start_in_collision", "goal_in_collision", "unreachable", "no_path", INVALID_SCENE] {
        assert!(expected.contains_key(kind), "no regression scene expects {kind}");
    }
}

#[test]
fn the_suite_covers_the_issue_list() {
    let names: BTreeSet<&str> = runs().iter().map(|(r, _)| r.name.as_str()).collect();
    assert!(names.len() >= 20, "{} scenes", names.len());
    for required in [
        "free_space",
        "ball_fig10b",
        "mouth_36",
        "mouth_70",
        "depth_78",
        "depth_100",
        "pitch_up_15",
        "pitch_down_15",
        "yaw_left_20",
        "yaw_right_20",
        "narrow_arch_corridor",
        "cluttered_table",
        "tube_out_of_reach",
        "start_in_collision",
        "goal_in_collision",
        "swab_too_long_for_tube",
    ] {
        assert!(names.contains(required), "scenes/regression/{required}.yaml is missing");
    }
    let tube = runs().iter().find(|(r, _)| r.name == "tube_out_of_reach").map(|(r, _)| r).expect("scene");
    assert_eq!(
        tube.expectation.outcome,
        ExpectedOutcome::Failure { kind: tasks::steps::FailureKind::Unreachable, step: "tube".into() }
    );
}

#[test]
fn a_changed_schedule_or_outcome_is_caught_by_the_golden_comparison() {
    let (run, _) = runs().iter().find(|(r, _)| r.name == "free_space").expect("free_space");
    let stored = golden_text(run);
    // One cable length in one row a micrometre longer: the hash line differs.
    let mut changed = run.clone();
    let csv = changed.csv.clone().expect("a schedule");
    let row = csv.lines().nth(7).expect("row 7").to_string();
    let mut cells: Vec<String> = row.split(',').map(str::to_string).collect();
    let v: f64 = cells[6].parse().expect("a number");
    cells[6] = format!("{}", v + 1e-3);
    changed.csv = Some(csv.replacen(&row, &cells.join(","), 1));
    let at = compare_golden(&stored, &golden_text(&changed)).expect_err("a changed row must show").to_string();
    assert!(at.contains("csv column sums"), "{at}");
    // A failure instead of a success: the outcome line.
    let mut failed = run.clone();
    failed.observed = Observed::Failure {
        kind: tasks::steps::FailureKind::NoPath,
        index: 2,
        step: "move".into(),
        reason: "no path".into(),
    };
    assert!(compare_golden(&stored, &golden_text(&failed)).expect_err("differs").to_string().starts_with("line 4:"));
}

// ---- the `swabplan suite` command -----------------------------------------------------------

/// A folder with copies of some regression scenes (the robot file made absolute), and `extra`
/// files (name, text).
fn suite_dir(tag: &str, scenes: &[&str], extra: &[(&str, String)]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("swabplan-suite-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    let robot = root().join("scenes/robots/cruciform.yaml");
    for s in scenes {
        let text = std::fs::read_to_string(scenes_dir().join(format!("{s}.yaml"))).expect("scene");
        let text = text.replace("robot: ../robots/cruciform.yaml", &format!("robot: {}", robot.display()));
        std::fs::write(dir.join(format!("{s}.yaml")), text).expect("copy");
    }
    for (name, text) in extra {
        std::fs::write(dir.join(name), text).expect("write");
    }
    dir
}

fn lines(out: &Output) -> Vec<serde_json::Value> {
    String::from_utf8_lossy(&out.stdout).lines().map(|l| serde_json::from_str(l).expect("JSON line")).collect()
}

const CHEAP: [&str; 3] = ["tube_before_grasp", "goal_in_collision", "swab_too_long_for_tube"];

#[test]
fn suite_passes_prints_json_with_schema_version_and_exits_0() {
    let dir = suite_dir("pass", &CHEAP, &[]);
    let d = dir.to_str().expect("utf-8");
    let out = swabplan(&["suite", d, "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v = lines(&out);
    assert_eq!(v.len(), 4, "three scenes and the summary");
    assert!(v.iter().all(|o| o["schema_version"] == tasks::SCHEMA_VERSION));
    let by: BTreeMap<&str, &serde_json::Value> =
        v[..3].iter().map(|o| (o["scene"].as_str().expect("scene"), o)).collect();
    assert_eq!(by["tube_before_grasp"]["got"], "precondition@tube");
    assert_eq!(by["tube_before_grasp"]["step_index"], 1);
    assert_eq!(by["goal_in_collision"]["kind"], "goal_in_collision");
    assert_eq!(by["swab_too_long_for_tube"]["got"], INVALID_SCENE);
    assert!(by["swab_too_long_for_tube"]["reason"]
        .as_str()
        .expect("reason")
        .starts_with("swab_too_long_for_tube.yaml:"));
    assert!(v[..3].iter().all(|o| o["pass"] == true && o["mismatches"].as_array().is_some_and(|m| m.is_empty())));
    assert_eq!(v[3]["passed"], 3);
    assert_eq!(v[3]["success"], true);

    // The table: a header, one line per scene, the count.
    let table = swabplan(&["suite", d]);
    assert!(table.status.success());
    let text = String::from_utf8_lossy(&table.stdout);
    assert!(text.lines().next().is_some_and(|h| h.starts_with("scene") && h.contains("expected")), "{text}");
    assert_eq!(text.lines().filter(|l| l.ends_with("  pass")).count(), 3, "{text}");
    assert!(text.contains("3 of 3 scenes pass"), "{text}");

    // Golden files: missing is a failure (1); written with --update-golden; then they match.
    let golden = dir.join("golden");
    let g = golden.to_str().expect("utf-8");
    let missing = swabplan(&["suite", d, "--golden", g]);
    assert_eq!(missing.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&missing.stdout).contains("create it with --update-golden"));
    assert!(swabplan(&["suite", d, "--golden", g, "--update-golden"]).status.success());
    let again = swabplan(&["suite", d, "--golden", g, "--json"]);
    assert!(again.status.success(), "{}", String::from_utf8_lossy(&again.stdout));
    assert!(lines(&again)[..3].iter().all(|o| o["golden"] == "match"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn suite_exits_1_when_a_scene_misses_its_expectation_and_2_for_invalid_input() {
    let tube = std::fs::read_to_string(scenes_dir().join("tube_before_grasp.yaml")).expect("scene");
    let robot = root().join("scenes/robots/cruciform.yaml");
    let tube = tube.replace("robot: ../robots/cruciform.yaml", &format!("robot: {}", robot.display()));
    // Expects the wrong step.
    let wrong = tube.replace("step: tube }", "step: grasp }");
    let dir = suite_dir("fail", &["goal_in_collision"], &[("wrong_step.yaml", wrong)]);
    let out = swabplan(&["suite", dir.to_str().expect("utf-8")]);
    assert_eq!(out.status.code(), Some(1), "{}", String::from_utf8_lossy(&out.stdout));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("wrong_step: expected precondition@grasp, got precondition@tube"), "{text}");
    assert!(String::from_utf8_lossy(&out.stderr).contains("1 of 2 scenes do not meet their expectation"));

    // A malformed expectation: status 2, the error located in its file.
    let bad = tube.replace("outcome: { failure: precondition, step: tube }", "outcome: { failure: lost, step: tube }");
    let line = bad.lines().position(|l| l.contains("failure: lost")).expect("line") + 1;
    let column = bad.lines().nth(line - 1).and_then(|l| l.find("lost")).expect("column") + 1;
    let dir2 = suite_dir("invalid", &["goal_in_collision"], &[("bad_expect.yaml", bad)]);
    let out = swabplan(&["suite", dir2.to_str().expect("utf-8")]);
    assert_eq!(out.status.code(), Some(2));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains(&format!("bad_expect.yaml:{line}:{column}: expect.outcome.failure: expected a failure kind")),
        "{text}"
    );
    // No expectation at all, and an empty folder: status 2.
    let none = tube.split("\nexpect:").next().expect("text").to_string();
    let dir3 = suite_dir("none", &[], &[("no_expect.yaml", none)]);
    let out = swabplan(&["suite", dir3.to_str().expect("utf-8")]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stdout).contains("needs an `expect:` block"));
    let empty = suite_dir("empty", &[], &[]);
    assert_eq!(swabplan(&["suite", empty.to_str().expect("utf-8")]).status.code(), Some(2));
    for d in [dir, dir2, dir3, empty] {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn the_golden_directory_is_where_the_readme_says() {
    // scenes/regression/README.md documents tests/golden/ and the update flag.
    let readme = std::fs::read_to_string(scenes_dir().join("README.md")).expect("README");
    assert!(readme.contains("tests/golden/") && readme.contains(UPDATE_ENV), "README.md documents the golden files");
    assert!(Path::new(&golden_dir()).is_dir() || update_requested(), "tests/golden/ exists");
}
