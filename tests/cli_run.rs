//! `swabplan run` and `swabplan dry-run`: the files a run writes, their determinism, a failing
//! step's exit status, and the dry run on every head variant.

mod support;

use support::{json, swabplan, temp_dir};

use std::path::{Path, PathBuf};
use std::process::Output;

const FILES: [&str; 6] =
    ["procedure.mcap", "schedule.csv", "schedule.json", "report.json", "schedule.svg", "contacts.csv"];

fn run_into(dir: &Path, seed: &str) -> Output {
    let out = dir.to_str().expect("utf-8 path");
    swabplan(&["run", "scenes/clinic.yaml", "--out", out, "--seed", seed])
}

#[test]
fn run_writes_every_file_and_the_same_seed_gives_the_same_bytes() {
    let (a, b) = (temp_dir("cli-run-a"), temp_dir("cli-run-b"));
    let out = run_into(&a, "7");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v = json(&out);
    assert_eq!(v["schema_version"], tasks::SCHEMA_VERSION);
    assert_eq!(v["success"], true);
    assert_eq!(v["steps"], 8);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("[6/8] planning `break`") && !stderr.contains('\u{1b}'), "{stderr}");
    for f in FILES {
        assert!(a.join(f).is_file(), "{f} written");
    }
    let names: Vec<String> =
        std::fs::read_dir(&a).expect("dir").map(|e| e.expect("entry").file_name().to_string_lossy().into()).collect();
    assert_eq!(names.len(), FILES.len(), "no temporary files left: {names:?}");
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(a.join("report.json")).expect("report")).expect("JSON");
    assert_eq!(report["steps"].as_array().map(Vec::len), Some(8));
    assert!(std::fs::read_to_string(a.join("schedule.svg")).expect("svg").contains("suction_on"));
    assert!(run_into(&b, "7").status.success());
    assert_eq!(v["files"], serde_json::json!(FILES));
    for f in ["schedule.csv", "procedure.mcap", "contacts.csv"] {
        assert!(std::fs::read(a.join(f)).expect("a") == std::fs::read(b.join(f)).expect("b"), "{f} differs");
    }
    let _ = (std::fs::remove_dir_all(&a), std::fs::remove_dir_all(&b));
}

/// `--start-time RFC3339` sets the log time of t = 0: the first message is logged at it. Worked
/// by hand: 2026-12-17T10:30:00.25+01:00 is 09:30:00.25 UTC; 1970-01-01 to 2026-01-01 is 56
/// years of 365 days and 14 leap days (1972 to 2024) = 20454 days, Jan to Nov 2026 are 334 days,
/// plus 16: 20804 days = 1 797 465 600 s, plus 9.5 h (34 200 s) = 1 797 499 800 s, and 0.25 s.
/// The recording's metadata record names the scene as given, its SHA-256, seed, version, task.
#[test]
fn run_start_time_sets_the_first_log_time_and_the_metadata_says_where_it_comes_from() {
    let dir = temp_dir("cli-run-start");
    let out = swabplan(&[
        "run",
        "scenes/clinic.yaml",
        "--out",
        dir.to_str().expect("path"),
        "--start-time",
        "2026-12-17T10:30:00.25+01:00",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let bytes = std::fs::read(dir.join("procedure.mcap")).expect("the recording");
    let first = mcap::MessageStream::new(&bytes).expect("MCAP").next().expect("a message").expect("readable");
    assert_eq!(first.log_time, 1_797_499_800_250_000_000);
    let ts: serde_json::Value = serde_json::from_slice(&first.data).expect("JSON");
    let stamp = ts.get("timestamp").or_else(|| ts.pointer("/transforms/0/timestamp")).expect("a timestamp");
    assert_eq!(*stamp, serde_json::json!({"sec": 1_797_499_800u64, "nsec": 250_000_000u64}));
    let summary = mcap::Summary::read(&bytes).expect("readable").expect("a summary");
    assert_eq!(summary.metadata_indexes.len(), 1);
    let record = mcap::read::metadata(&bytes, &summary.metadata_indexes[0]).expect("metadata");
    assert_eq!(record.name, "swabplan");
    let scene = std::fs::read(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes/clinic.yaml")).expect("scene");
    let m = &record.metadata;
    assert_eq!(m.get("scene").map(String::as_str), Some("scenes/clinic.yaml"));
    assert_eq!(m.get("scene_sha256"), Some(&tasks::mcap_export::sha256_hex(&scene)));
    assert_eq!(m.get("seed").map(String::as_str), Some("0"));
    assert_eq!(m.get("version").map(String::as_str), Some(env!("CARGO_PKG_VERSION")));
    assert_eq!(m.get("task").map(String::as_str), Some("grasp,insert,sample,retract,tube,break,release,park"));
    assert_eq!(m.len(), 5, "{m:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A start time that is not `now` nor RFC 3339 is invalid input (status 2), said in one line
/// with what is expected, before anything is planned or written.
#[test]
fn a_bad_start_time_is_status_2_and_writes_nothing() {
    let dir = temp_dir("cli-run-bad-start");
    let out_dir = dir.join("out");
    for (bad, why) in [
        ("yesterday", "the year is not 4 digits"),
        ("2026-02-30T00:00:00Z", "no such day"),
        ("2026-12-17T09:30:00", "expected `Z` or an offset"),
        ("1969-12-31T23:59:59Z", "before 1970"),
    ] {
        let out =
            swabplan(&["run", "scenes/clinic.yaml", "--out", out_dir.to_str().expect("path"), "--start-time", bad]);
        assert_eq!(out.status.code(), Some(2), "{bad}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains(why) && stderr.contains("RFC 3339") && stderr.contains("--start-time"), "{stderr}");
        assert!(!stderr.contains("planning"), "refused before planning: {stderr}");
        assert!(!out_dir.exists(), "nothing written");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_tube_out_of_reach_fails_at_the_tube_step_with_status_3_and_no_files() {
    let clinic = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes/clinic.yaml");
    let text = std::fs::read_to_string(&clinic).expect("clinic");
    let moved =
        text.replace("pose: { position: [491.8, 0, 868.4] }", "pose: { position: [491.8, 700, 868.4] }").replace(
            "robot: robots/cruciform.yaml",
            &format!("robot: {}/scenes/robots/cruciform.yaml", env!("CARGO_MANIFEST_DIR")),
        );
    assert_ne!(moved, text);
    let dir = temp_dir("cli-run-tube");
    let scene = dir.join("far_tube.yaml");
    std::fs::write(&scene, moved).expect("scene");
    let out_dir = dir.join("out");
    let out = swabplan(&["run", scene.to_str().expect("path"), "--out", out_dir.to_str().expect("path")]);
    assert_eq!(out.status.code(), Some(3));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("step 5 (`tube`)") && stderr.contains("tube is out of reach"), "{stderr}");
    let failed = json(&out);
    assert_eq!(failed["success"], false);
    assert_eq!(failed["kind"], "unreachable", "{failed}");
    assert!(!out_dir.exists() || std::fs::read_dir(&out_dir).expect("dir").next().is_none(), "no partial outputs");
    let dry = swabplan(&["dry-run", scene.to_str().expect("path"), "--json"]);
    assert_eq!(dry.status.code(), Some(3));
    let v = json(&dry);
    assert_eq!((v["schema_version"].clone(), v["success"].clone()), (tasks::SCHEMA_VERSION.into(), false.into()));
    assert_eq!(v["steps"][4]["result"], "failed");
    assert_eq!(v["steps"][4]["failure"], "unreachable");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn dry_run_succeeds_on_every_head_variant_the_steps_support() {
    let variants: [(&str, Option<(&str, &str)>); 9] = [
        ("depth_78", None),
        ("depth_100", None),
        ("mouth_36", None),
        ("mouth_70", None),
        ("pitch_up_15", None),
        // Chin down: the scene's base is aimed along this head's corridor, the tube turned with it.
        ("pitch_down_15", None),
        // Face turned 20° to either side, the layout unchanged.
        ("yaw_left_20", None),
        ("yaw_right_20", None),
        // No stage: the base parked for the mouth leaves the holder out of reach of bending alone.
        ("no_stage", Some(("grasp", "out of reach without a stage"))),
    ];
    for (name, want) in variants {
        let path = format!("scenes/variants/{name}.yaml");
        let out = swabplan(&["dry-run", &path, "--json"]);
        let v = json(&out);
        assert_eq!(v["schema_version"], tasks::SCHEMA_VERSION);
        match want {
            None => assert!(out.status.success(), "{name}: {}", String::from_utf8_lossy(&out.stderr)),
            Some((step, reason)) => {
                assert_eq!(out.status.code(), Some(3), "{name}");
                let failed = v["steps"]
                    .as_array()
                    .and_then(|s| s.iter().find(|s| s["result"] == "failed"))
                    .expect("a failed step");
                assert_eq!(failed["step"], step, "{name}");
                assert!(failed["reason"].as_str().is_some_and(|r| r.contains(reason)), "{name}: {failed}");
            }
        }
    }
    // The table form, once; its stop line counts one stop per 0.1 s of the schedule.
    let out = swabplan(&["dry-run", "scenes/clinic.yaml"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    // The header, one line per step and the sample step's contact line under it, then the
    // worst stop of an abort from motion.
    assert_eq!(text.lines().count(), 11, "{text}");
    let steps: Vec<&str> = text.lines().skip(1).filter(|l| !l.starts_with("      ")).take(8).collect();
    assert!(steps.iter().all(|l| l.trim_end().ends_with("ok")), "{text}");
    let duration: f64 = steps.iter().filter_map(|l| l.split(" | ").nth(2)?.trim().parse::<f64>().ok()).sum();
    let samples = (duration * 10.0 + 1e-6).floor() as u64 + 1;
    // The clinic's 1 mm press at the default 0.68 N/mm (scenes/README.md): 0.68 N, abort 1.4 N.
    let contact = "      contact (press, expected force): posterior_wall 1 mm 0.68 N, tonsil_left 1 mm 0.68 N, \
                   tonsil_right 1 mm 0.68 N; abort at 1.4 N";
    assert!(text.lines().any(|l| l == contact), "{text}");
    assert!(
        text.lines()
            .last()
            .is_some_and(|l| l.starts_with(&format!("stop (abort from motion, every 0.1 s, {samples} times)"))),
        "{text}"
    );
}

#[test]
fn a_negative_seed_is_refused_as_not_a_non_negative_integer() {
    // Not clap's "unexpected argument '-1'": the value reaches the seed's own check.
    let commands: [&[&str]; 5] = [
        &["run", "scenes/clinic.yaml", "--out", "/nonexistent-swabplan-out"],
        &["dry-run", "scenes/clinic.yaml"],
        &["abort", "scenes/clinic.yaml", "no-such-schedule.csv", "--at", "1"],
        &["sweep", "scenes/clinic.yaml", "--variants", "2"],
        &["validate", "scenes/clinic.yaml", "no-such-schedule.csv", "--procedure"],
    ];
    for args in commands {
        let mut args = args.to_vec();
        args.extend(["--seed", "-1"]);
        let out = swabplan(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(!err.contains("unexpected argument"), "{args:?}: {err}");
        assert!(err.contains("--seed") && err.contains("expected a non-negative integer"), "{args:?}: {err}");
        assert!(out.stdout.is_empty(), "{args:?}: nothing planned");
    }
    // The largest seed is still accepted by the parser (the run then fails on the missing
    // schedule, not on the seed).
    let out = swabplan(&[
        "abort",
        "scenes/clinic.yaml",
        "no-such-schedule.csv",
        "--at",
        "1",
        "--seed",
        "18446744073709551615",
    ]);
    assert!(!String::from_utf8_lossy(&out.stderr).contains("--seed"), "{}", String::from_utf8_lossy(&out.stderr));
}

/// The text of a JSON number field as printed (not re-parsed: the printed digits are the point).
fn printed_field<'a>(line: &'a str, key: &str) -> &'a str {
    let at = line.find(&format!("\"{key}\":")).unwrap_or_else(|| panic!("{key} in {line}")) + key.len() + 3;
    let rest = &line[at..];
    &rest[..rest.find([',', '}']).expect("the number ends")]
}

#[test]
fn every_time_is_an_exact_tick_and_abort_at_the_printed_duration_works() {
    let dir = temp_dir("cli-run-ticks");
    let out = run_into(&dir, "0");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let csv = std::fs::read_to_string(dir.join("schedule.csv")).expect("csv");
    let mut last = String::new();
    for (k, line) in csv.lines().skip(1).enumerate() {
        let t = line.split(',').next().expect("t");
        // Row k at k · 0.01 s, as the shortest decimal: integer formatting, trailing zeros dropped.
        let exact = format!("{}.{:02}", k / 100, k % 100);
        let exact = exact.trim_end_matches('0').trim_end_matches('.');
        assert_eq!(t, exact, "row {k}");
        assert!(t.split('.').nth(1).is_none_or(|d| d.len() <= 2), "row {k}: {t}");
        last = t.to_string();
    }
    let stdout = String::from_utf8_lossy(&out.stdout);
    let line = stdout.lines().next().expect("the summary");
    let duration = printed_field(line, "duration_s");
    assert_eq!(duration, last, "run's duration_s is the last row's time, as printed");
    let csv_path = dir.join("schedule.csv");
    let abort = swabplan(&["abort", "scenes/clinic.yaml", csv_path.to_str().expect("utf-8"), "--at", duration]);
    assert!(abort.status.success(), "abort --at {duration}: {}", String::from_utf8_lossy(&abort.stderr));
    let first = String::from_utf8_lossy(&abort.stdout).lines().next().expect("abort's JSON").to_string();
    assert_eq!(printed_field(&first, "at"), duration);
    // Beyond the end by more than half a tick: refused as invalid input.
    let beyond = format!("{duration}6");
    let beyond = if duration.contains('.') { beyond } else { format!("{duration}.006") };
    let refused = swabplan(&["abort", "scenes/clinic.yaml", csv_path.to_str().expect("utf-8"), "--at", &beyond]);
    assert_eq!(refused.status.code(), Some(2), "--at {beyond}");
    let _ = std::fs::remove_dir_all(&dir);
}
