//! `swabplan validate` on schedules written by hand: exit statuses, the JSON report, located
//! file errors.

mod support;

use support::{first_step_cell, json, swabplan};

use std::path::PathBuf;
use std::process::Output;

fn dir() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("swabplan-cli-validate-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A scene with nothing near the robot: head, holder and tube far away.
fn free_scene() -> PathBuf {
    let robot = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes/robots/cruciform.yaml");
    let text = format!(
        "robot: {}\nbase: {{ position: [0, 0, 0] }}\nhead: {{ pose: {{ position: [3000, 0, 0] }} }}\n\
         holder: {{ pose: {{ position: [-3000, 0, 0] }}, size: [40, 40, 70], hole_radius: 4, hole_depth: 35 }}\n\
         tube: {{ pose: {{ position: [0, 3000, 0] }}, inner_radius: 7, outer_radius: 8, height: 100, medium_height: 20, rack: {{ size: [60, 60, 50] }} }}\n",
        robot.display()
    );
    let file = dir().join("free.yaml");
    write_whole(&file, text.as_bytes());
    file
}

/// The paper's chord formula for the cruciform robot when only α1 bends: cables on section 1 at
/// θ = 0° / 180° (δ = ±15), c3/c4 on section 2 at 90°/270° (δ = 0 over section 1), c5..c8 at
/// 45°, 225°, 135°, 315° (δ = 15 cos θ over section 1); the straight sections add S + d.
fn lengths(alpha1: f64) -> [f64; 8] {
    let chord = |delta: f64| {
        if alpha1 == 0.0 {
            60.0
        } else {
            2.0 * (50.0 / alpha1 - delta) * (alpha1 / 2.0).sin() + 10.0
        }
    };
    let c = |theta: f64| 15.0 * theta.to_radians().cos();
    [
        chord(15.0),
        chord(-15.0),
        chord(0.0) + 64.0,
        chord(0.0) + 64.0,
        chord(c(45.0)) + 124.0,
        chord(c(225.0)) + 124.0,
        chord(c(135.0)) + 188.0,
        chord(c(315.0)) + 188.0,
    ]
}

/// α1 from 0 to 0.2 rad over `duration` s (smoothstep: at rest at both ends), rows every 10 ms.
fn schedule_csv(name: &str, duration: f64) -> PathBuf {
    let mut text = String::from("t,alpha1,alpha2,alpha3,alpha4,c1,c2,c3,c4,c5,c6,c7,c8\n");
    let n = (duration / 0.01).round() as usize;
    for k in 0..=n {
        let t = if k == n { duration } else { k as f64 * 0.01 };
        let u = t / duration;
        let a = 0.2 * u * u * (3.0 - 2.0 * u);
        let l: Vec<String> = lengths(a).iter().map(|x| x.to_string()).collect();
        text.push_str(&format!("{t},{a},0,0,0,{}\n", l.join(",")));
    }
    let file = dir().join(name);
    write_whole(&file, text.as_bytes());
    file
}

/// Tests run in parallel and rewrite the same files: write aside, then rename, so that no
/// reader ever sees a half-written file.
fn write_whole(file: &std::path::Path, bytes: &[u8]) {
    static N: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = N.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let tmp = file.with_extension(format!("{n}.tmp"));
    std::fs::write(&tmp, bytes).unwrap();
    std::fs::rename(&tmp, file).unwrap();
}

#[test]
fn a_slow_hand_made_schedule_is_valid() {
    let scene = free_scene();
    let csv = schedule_csv("slow.csv", 5.0);
    let out = swabplan(&["validate", scene.to_str().unwrap(), csv.to_str().unwrap(), "--json"]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let v = json(&out);
    assert_eq!(v["schema_version"], tasks::SCHEMA_VERSION);
    assert_eq!(v["valid"], true);
    assert_eq!(v["violations"], serde_json::json!([]));
    assert_eq!(v["summary"]["duration"], 5.0);
    assert_eq!(v["summary"]["rows"], 501);
    assert_eq!(v["summary"]["peak_cable_speed"]["limit"], 30.0);
    assert!(v["summary"]["min_clearance"]["mm"].as_f64().unwrap() > 2.0);
    // The text form says so too.
    let out = swabplan(&["validate", scene.to_str().unwrap(), csv.to_str().unwrap(), "--attached"]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stdout).starts_with("valid: 0 violations"));
}

#[test]
fn a_too_fast_schedule_exits_3_naming_the_cable_and_time() {
    let scene = free_scene();
    let csv = schedule_csv("fast.csv", 0.1);
    let out = swabplan(&["validate", scene.to_str().unwrap(), csv.to_str().unwrap(), "--json"]);
    assert_eq!(out.status.code(), Some(3), "{}", String::from_utf8_lossy(&out.stderr));
    let v = json(&out);
    assert_eq!(v["valid"], false);
    let fast = v["violations"]
        .as_array()
        .unwrap()
        .iter()
        .find(|x| x["kind"] == "cable_speed" && x["what"] == "c1")
        .expect("c1 too fast");
    let t = fast["t"].as_f64().unwrap();
    assert!(t > 0.0 && t < 0.1 && fast["t_end"].as_f64().unwrap() > t, "{fast}");
    assert!(fast["value"].as_f64().unwrap() > 30.0 && fast["limit"] == 30.0);
    assert!(String::from_utf8_lossy(&out.stderr).contains("violation"));
}

#[test]
fn bad_csv_files_exit_2_with_file_line_and_column() {
    let scene = free_scene();
    let good = std::fs::read_to_string(schedule_csv("base.csv", 0.05)).unwrap();
    let lines: Vec<String> = good.lines().map(str::to_string).collect();
    let cases = {
        let mut wrong_header = lines.clone();
        wrong_header[0] = wrong_header[0].replace("c3,c4", "c4,c3");
        let mut not_a_number = lines.clone();
        not_a_number[2] = not_a_number[2].replacen(',', ",x", 1);
        let mut backwards = lines.clone();
        backwards.swap(3, 4);
        [("header.csv", wrong_header, 1, 37), ("number.csv", not_a_number, 3, 6), ("backwards.csv", backwards, 5, 1)]
    };
    for (name, text, line, column) in cases {
        let file = dir().join(name);
        std::fs::write(&file, text.join("\n")).unwrap();
        let out = swabplan(&["validate", scene.to_str().unwrap(), file.to_str().unwrap(), "--json"]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{name}: {err}");
        let at = format!("{}:{line}:{column}: ", file.display());
        assert!(err.contains(&at), "{name}: expected {at} in {err}");
        assert!(out.stdout.is_empty());
    }
    // A missing file is invalid input as well.
    let out = swabplan(&["validate", scene.to_str().unwrap(), "/nonexistent/s.csv"]);
    assert_eq!(out.status.code(), Some(2));
}

/// `run`'s schedule of the clinic scene (seed 0), planned once for this binary.
fn run_schedule() -> &'static PathBuf {
    static CSV: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    CSV.get_or_init(|| {
        let out_dir = dir().join("procedure-run");
        let out = swabplan(&["run", "scenes/clinic.yaml", "--out", out_dir.to_str().unwrap()]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        out_dir.join("schedule.csv")
    })
}

fn validate(file: &std::path::Path, extra: &[&str]) -> Output {
    let mut args = vec!["validate", "scenes/clinic.yaml", file.to_str().unwrap(), "--json"];
    args.extend_from_slice(extra);
    swabplan(&args)
}

#[test]
fn a_run_schedule_validates_with_the_procedure_rules_and_not_with_the_wrong_ones() {
    // `run`'s schedule: without rules the swab is not modelled at all (the closest pair is the
    // robot's own); with `--procedure` it is, step by step, and the schedule is valid.
    let csv = run_schedule();
    let with_rules = validate(csv, &["--procedure"]);
    assert!(with_rules.status.success(), "{}", String::from_utf8_lossy(&with_rules.stdout));
    let v = json(&with_rules);
    assert_eq!((v["valid"].clone(), v["procedure"].clone()), (true.into(), true.into()));
    let pair = v["summary"]["min_clearance"]["pair"][0].as_str().unwrap_or_default().to_string();
    assert!(pair.starts_with("swab_"), "the swab is modelled: closest {pair}");
    // The whole swab held on every row is wrong before the grasp and during the sampling.
    assert_eq!(validate(csv, &["--attached"]).status.code(), Some(3));
    // Without `--procedure` the phases are read but not used, and a warning says so.
    let plain = validate(csv, &[]);
    let warning = String::from_utf8_lossy(&plain.stderr);
    assert!(warning.contains("without --procedure its phases are not used"), "{warning}");
    assert!(warning.contains("--procedure is probably meant"), "{warning}");
    // Rules need the step column.
    let no_step = schedule_csv("procedure-no-step", 1.0);
    assert_eq!(validate(&no_step, &["--procedure"]).status.code(), Some(2));
}

#[test]
fn a_phase_that_is_not_the_planned_one_is_invalid_input_at_its_row() {
    let text = std::fs::read_to_string(run_schedule()).unwrap();
    let (line, column) = first_step_cell(&text, "sample");
    let at = |o: &Output| {
        let err = String::from_utf8_lossy(&o.stderr).to_string();
        assert_eq!(o.status.code(), Some(2), "{err}");
        err
    };
    // A mistyped phase in the mouth rows: the reader refuses the first one.
    let typo = dir().join("procedure-samply.csv");
    std::fs::write(&typo, text.replace(",sample,", ",samply,")).unwrap();
    let err = at(&validate(&typo, &["--procedure"]));
    assert!(err.contains(&format!("procedure-samply.csv:{line}:{column}: ")), "{err}");
    assert!(err.contains("unknown phase `samply`"), "{err}");
    // Without `--procedure` too: an unknown phase is a bad cell.
    let err = at(&validate(&typo, &[]));
    assert!(err.contains(&format!("procedure-samply.csv:{line}:{column}: ")), "{err}");
    // A known phase on the wrong row: the first sample row written `tube`.
    let lines: Vec<String> = text
        .split_inclusive('\n')
        .enumerate()
        .map(|(i, l)| if i + 1 == line { l.replacen(",sample,", ",tube,", 1) } else { l.to_string() })
        .collect();
    let wrong = dir().join("procedure-tube-on-sample.csv");
    std::fs::write(&wrong, lines.concat()).unwrap();
    let err = at(&validate(&wrong, &["--procedure"]));
    assert!(err.contains(&format!("procedure-tube-on-sample.csv:{line}:{column}: step: expected `sample`")), "{err}");
    assert!(err.contains("found `tube`"), "{err}");
    // Every sample row renamed `insert`: invalid at the first of them, before any check.
    let renamed = dir().join("procedure-renamed.csv");
    std::fs::write(&renamed, text.replace(",sample,", ",insert,")).unwrap();
    let err = at(&validate(&renamed, &["--procedure"]));
    assert!(err.contains(&format!("procedure-renamed.csv:{line}:{column}: step: expected `sample`")), "{err}");
}

#[test]
fn a_schedule_with_crlf_line_ends_reads() {
    let text = std::fs::read_to_string(run_schedule()).unwrap();
    assert!(!text.contains('\r'));
    let crlf = dir().join("procedure-crlf.csv");
    std::fs::write(&crlf, text.replace('\n', "\r\n")).unwrap();
    let o = validate(&crlf, &["--procedure"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(json(&o)["valid"], true);
}

/// The schedule's data lines edited by `edit(row index, cells)`; the header kept.
fn edited(name: &str, from: &std::path::Path, edit: &dyn Fn(usize, &mut Vec<String>) -> bool) -> PathBuf {
    let text = std::fs::read_to_string(from).unwrap();
    let mut lines = text.lines();
    let mut out = format!("{}\n", lines.next().unwrap());
    for (i, line) in lines.enumerate() {
        let mut cells: Vec<String> = line.split(',').map(str::to_string).collect();
        if edit(i, &mut cells) {
            out.push_str(&cells.join(","));
            out.push('\n');
        }
    }
    let file = dir().join(name);
    write_whole(&file, out.as_bytes());
    file
}

fn violations(o: &Output) -> Vec<serde_json::Value> {
    json(o)["violations"].as_array().cloned().unwrap_or_default()
}

#[test]
fn a_row_missing_from_the_middle_is_a_gap() {
    let scene = free_scene();
    let csv = schedule_csv("gap-whole.csv", 2.0);
    // Row 100 is t = 1.00 s: without it, 0.99 s is followed by 1.01 s.
    let gap = edited("gap.csv", &csv, &|i, _| i != 100);
    let o = swabplan(&["validate", scene.to_str().unwrap(), gap.to_str().unwrap(), "--json"]);
    assert_eq!(o.status.code(), Some(3), "{}", String::from_utf8_lossy(&o.stdout));
    let v = violations(&o);
    assert_eq!(v.len(), 1, "{v:?}");
    assert_eq!((v[0]["kind"].as_str(), v[0]["what"].as_str()), (Some("gap"), Some("t")));
    assert_eq!(
        (v[0]["t"].as_f64(), v[0]["t_end"].as_f64(), v[0]["limit"].as_f64()),
        (Some(0.99), Some(1.01), Some(0.01))
    );
    assert!((v[0]["value"].as_f64().unwrap() - 0.02).abs() < 1e-12);
    // The whole schedule has none.
    let o = swabplan(&["validate", scene.to_str().unwrap(), csv.to_str().unwrap(), "--json"]);
    assert_eq!(o.status.code(), Some(0));
}

#[test]
fn repeated_cable_length_violations_are_one_per_run_and_the_tolerance_is_settable() {
    let scene = free_scene();
    let csv = schedule_csv("runs-whole.csv", 4.0);
    // c1 (column 5) 2e-6 mm long on rows 100..=199 and 300..=349, c2 on row 250 alone: three
    // runs, 151 rows (ungrouped, 151 violations).
    let bump = |cells: &mut Vec<String>, c: usize| {
        let x: f64 = cells[c].parse().unwrap();
        cells[c] = format!("{}", x + 2e-6);
    };
    let runs = edited("runs.csv", &csv, &|i, cells| {
        if (100..200).contains(&i) || (300..350).contains(&i) {
            bump(cells, 5);
        }
        if i == 250 {
            bump(cells, 6);
        }
        true
    });
    let s = scene.to_str().unwrap();
    let o = swabplan(&["validate", s, runs.to_str().unwrap(), "--json"]);
    assert_eq!(o.status.code(), Some(3));
    let got: Vec<(String, f64, Option<f64>)> = violations(&o)
        .iter()
        .map(|v| {
            assert_eq!(v["kind"], "cable_length", "{v}");
            let value = v["value"].as_f64().unwrap();
            assert!(value > 1e-6 && value < 3e-6 && v["limit"] == 1e-6, "{v}");
            (v["what"].as_str().unwrap().to_string(), v["t"].as_f64().unwrap(), v["t_end"].as_f64())
        })
        .collect();
    let rows: Vec<Option<u64>> = violations(&o).iter().map(|v| v["rows"].as_u64()).collect();
    assert_eq!(rows, [Some(100), None, Some(50)]);
    assert_eq!(
        got,
        [("c1".to_string(), 1.0, Some(1.99)), ("c2".to_string(), 2.5, None), ("c1".to_string(), 3.0, Some(3.49))]
    );
    // With a tolerance above the bump the file is valid; a negative one is invalid input.
    let o = swabplan(&["validate", s, runs.to_str().unwrap(), "--json", "--tolerance", "5e-6"]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stdout));
    let o = swabplan(&["validate", s, runs.to_str().unwrap(), "--tolerance", "-1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--tolerance"));
}
