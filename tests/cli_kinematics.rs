//! The kinematics commands as other tools script them: JSON keys, exit statuses, one-line errors.

use std::io::Write;
use std::process::{Command, Output, Stdio};

fn swabplan(args: &[&str], stdin: Option<&str>) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_swabplan"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary runs");
    if let Some(text) = stdin {
        child.stdin.take().expect("stdin").write_all(text.as_bytes()).expect("write stdin");
    }
    drop(child.stdin.take());
    child.wait_with_output().expect("the binary finishes")
}

fn json_lines(out: &Output) -> Vec<serde_json::Value> {
    String::from_utf8_lossy(&out.stdout).lines().map(|l| serde_json::from_str(l).expect("each line is JSON")).collect()
}

fn one_line_error(out: &Output) -> String {
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(err.trim_end().lines().count(), 1, "one line on stderr: {err}");
    assert!(!err.contains("panicked"), "{err}");
    err
}

const UNIT: &str = "scenes/robots/series-unit.yaml";
const ROBOT: &str = "scenes/robots/cruciform.yaml";

#[test]
fn fk_prints_the_documented_keys() {
    let out = swabplan(&["fk", "--robot", UNIT, "--angles", "30,-20", "--deg"], None);
    assert_eq!(out.status.code(), Some(0));
    let v = &json_lines(&out)[0];
    assert_eq!(v["schema_version"], tasks::SCHEMA_VERSION);
    let a = v["angles"].as_array().unwrap();
    assert!((a[0].as_f64().unwrap() - 30f64.to_radians()).abs() < 1e-15);
    // Eq. (44) by hand for y: R2(1 − cos α2) + d2 sin α2 at α2 = −20°.
    let a2 = -20f64.to_radians();
    let y = 50.0 / a2 * (1.0 - a2.cos()) + 14.0 * a2.sin();
    assert!((v["tip"]["position"][1].as_f64().unwrap() - y).abs() < 1e-9);
    assert!(v["tip"]["axis"].as_array().unwrap().len() == 3);
    assert!(v.get("tool").is_none(), "the series unit has no tool");
    let s = &v["sections"][1];
    for key in ["arc_length", "connector", "plane", "limit", "spans", "end_position"] {
        assert!(s.get(key).is_some(), "section key {key}");
    }
    assert!((s["plane"].as_f64().unwrap() - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    let c = &v["cables"][2];
    assert_eq!(c["name"], "l3");
    assert_eq!(c["section"], 2);
    for key in ["angle", "radius", "length", "delta"] {
        assert!(c.get(key).is_some(), "cable key {key}");
    }
    // Eq. (41) by hand.
    let a1 = 30f64.to_radians();
    let l3 = 2.0 * 50.0 / a1 * (a1 / 2.0).sin() + 2.0 * (50.0 / a2 - 15.0) * (a2 / 2.0).sin() + 24.0;
    assert!((c["length"].as_f64().unwrap() - l3).abs() < 1e-9);
    assert!((c["delta"].as_f64().unwrap() - (l3 - 124.0)).abs() < 1e-9);
}

#[test]
fn fk_with_a_tool_prints_it() {
    let out = swabplan(&["fk", "--robot", ROBOT, "--angles", "0,0,0,0"], None);
    assert_eq!(out.status.code(), Some(0));
    let v = &json_lines(&out)[0];
    assert_eq!(v["tool"]["position"][2].as_f64(), Some(248.0 + 15.0));
    assert_eq!(v["cables"].as_array().unwrap().len(), 8);
}

#[test]
fn fk_stdin_prints_one_object_per_line_and_names_a_bad_line() {
    let out = swabplan(&["fk", "--robot", UNIT, "--stdin"], Some("0,0\n0.1,-0.2\n"));
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(json_lines(&out).len(), 2);
    let out = swabplan(&["fk", "--robot", UNIT, "--stdin"], Some("0,0\n\n0.1\n"));
    assert_eq!(out.status.code(), Some(2));
    let err = one_line_error(&out);
    assert!(err.contains("line 3") && err.contains("expected 2 angles"), "{err}");
}

#[test]
fn fk_rejects_bad_input_with_status_2() {
    for args in [
        vec!["fk", "--robot", UNIT, "--angles", "0,0,0"],
        vec!["fk", "--robot", UNIT, "--angles", "90,0", "--deg"],
        vec!["fk", "--robot", UNIT, "--angles", "a,b"],
        vec!["fk", "--robot", "no/such.yaml", "--angles", "0,0"],
        vec!["fk", "--robot", UNIT],
        vec!["no-such-command"],
    ] {
        let out = swabplan(&args, None);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        one_line_error(&out);
    }
}

#[test]
fn fk_with_too_few_or_too_many_angles_names_both_counts() {
    for (angles, got) in [("1,2,3", 3), ("0,0,0,0,0", 5)] {
        let out = swabplan(&["fk", "--robot", ROBOT, "--angles", angles], None);
        assert_eq!(out.status.code(), Some(2), "{angles}");
        let err = one_line_error(&out);
        assert!(err.contains(&format!("expected 4 angles (one per section), got {got}")), "{err}");
        assert!(out.stdout.is_empty(), "nothing on stdout: {}", String::from_utf8_lossy(&out.stdout));
    }
}

#[test]
fn a_broken_robot_file_is_reported_with_its_position() {
    let dir = std::env::temp_dir().join(format!("swabplan-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("bad.yaml");
    std::fs::write(&file, "sections:\n  - arc_length: 50\n    connector: -1\n").unwrap();
    let out = swabplan(&["fk", "--robot", file.to_str().unwrap(), "--angles", "0"], None);
    assert_eq!(out.status.code(), Some(2));
    let err = one_line_error(&out);
    assert!(err.contains("bad.yaml:3:16: sections[0].connector: expected a number from 0 to 10000"), "{err}");
}

#[test]
fn cables_round_trip_and_inconsistent_lengths() {
    // Lengths of a known configuration, by eqs. (35), (36), (41), (42).
    let (a1, a2) = (0.5f64, -0.3f64);
    let (r1, r2) = (50.0 / a1, 50.0 / a2);
    let l = [
        2.0 * (r1 - 15.0) * (a1 / 2.0).sin() + 10.0,
        2.0 * (r1 + 15.0) * (a1 / 2.0).sin() + 10.0,
        2.0 * r1 * (a1 / 2.0).sin() + 2.0 * (r2 - 15.0) * (a2 / 2.0).sin() + 24.0,
        2.0 * r1 * (a1 / 2.0).sin() + 2.0 * (r2 + 15.0) * (a2 / 2.0).sin() + 24.0,
    ];
    let text = l.iter().map(|v| format!("{v:.12}")).collect::<Vec<_>>().join(",");
    let out = swabplan(&["cables", "--robot", UNIT, "--lengths", &text], None);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let v = &json_lines(&out)[0];
    assert_eq!(v["schema_version"], tasks::SCHEMA_VERSION);
    assert!((v["angles"][0].as_f64().unwrap() - a1).abs() < 1e-9);
    assert!((v["angles"][1].as_f64().unwrap() - a2).abs() < 1e-9);
    assert!(v["residual"].as_f64().unwrap() < 1e-9);
    // Cable 2 paid out 1 mm: an antagonistic pair that no shape explains.
    let bad = format!("{},{},{},{}", l[0], l[1] + 1.0, l[2], l[3]);
    let out = swabplan(&["cables", "--robot", UNIT, "--lengths", &bad], None);
    assert_eq!(out.status.code(), Some(3));
    let err = one_line_error(&out);
    assert!(err.contains("inconsistent cable lengths") && err.contains("tolerance of 0.05 mm"), "{err}");
    // A looser tolerance accepts it.
    let out = swabplan(&["cables", "--robot", UNIT, "--lengths", &bad, "--tolerance", "1"], None);
    assert_eq!(out.status.code(), Some(0));
    let out = swabplan(&["cables", "--robot", UNIT, "--lengths", "60,60,124"], None);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn workspace_prints_bounds_and_writes_the_files() {
    let dir = std::env::temp_dir().join(format!("swabplan-ws-{}", std::process::id()));
    let csv = dir.join("sub/points.csv");
    let svg = dir.join("plot.svg");
    let out = swabplan(
        &["workspace", "--robot", UNIT, "--points", csv.to_str().unwrap(), "--plot", svg.to_str().unwrap()],
        None,
    );
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let v = &json_lines(&out)[0];
    assert_eq!(v["schema_version"], tasks::SCHEMA_VERSION);
    // Eq. (13): the straight unit is the highest tip; eq. (44) at 85° the widest y.
    assert!((v["z"][1].as_f64().unwrap() - 124.0).abs() < 1e-9);
    let a = 85f64.to_radians();
    let y = 50.0 / a * (1.0 - a.cos()) + 14.0 * a.sin();
    assert!((v["y"][1].as_f64().unwrap() - y).abs() < 1e-9);
    assert_eq!(v["cables"].as_object().unwrap().keys().collect::<Vec<_>>(), ["l1", "l2", "l3", "l4"]);
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.starts_with("x,y,z,alpha1,alpha2\n"));
    assert!(std::fs::read_to_string(&svg).unwrap().contains("<svg"));
    // No temporary file is left beside the outputs.
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains("tmp"))
        .collect();
    assert!(leftovers.is_empty());
}

#[test]
fn ik_reaches_a_forward_kinematics_target_and_reports_unreachable_ones() {
    // A tool pose by fk, then ik back to it with its axis inside a 5° cone.
    let fk = swabplan(&["fk", "--robot", ROBOT, "--angles", "0.3,-0.5,0.8,0.2"], None);
    let v = &json_lines(&fk)[0];
    let p: Vec<String> = (0..3).map(|k| v["tool"]["position"][k].as_f64().unwrap().to_string()).collect();
    let u: Vec<String> = (0..3).map(|k| v["tool"]["axis"][k].as_f64().unwrap().to_string()).collect();
    let out = swabplan(
        &["ik", "--robot", ROBOT, "--tool", "--target", &p.join(","), "--axis", &u.join(","), "--axis-tol-deg", "5"],
        None,
    );
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let s = &json_lines(&out)[0];
    assert_eq!(s["schema_version"], tasks::SCHEMA_VERSION);
    assert!(s["position_error"].as_f64().unwrap() <= 1e-6);
    assert!(s["axis_error_deg"].as_f64().unwrap() <= 5.0 + 1e-6);
    // Check the answer with fk, independently of ik's own report.
    let angles: Vec<String> = s["angles"].as_array().unwrap().iter().map(|a| a.as_f64().unwrap().to_string()).collect();
    let back = &json_lines(&swabplan(&["fk", "--robot", ROBOT, "--angles", &angles.join(",")], None))[0];
    for k in 0..3 {
        let d = back["tool"]["position"][k].as_f64().unwrap() - v["tool"]["position"][k].as_f64().unwrap();
        assert!(d.abs() < 1e-6);
    }
    // Position only: axis_error_deg is null.
    let out = swabplan(&["ik", "--robot", ROBOT, "--target", "-40,20,200"], None);
    assert_eq!(out.status.code(), Some(0));
    assert!(json_lines(&out)[0]["axis_error_deg"].is_null());
    // Beyond the 248 mm straight tip (but within twice it, tests/cli_ranges.rs has farther):
    // unreachable, exit 3, and the distance is at least 400 − 248 mm.
    let out = swabplan(&["ik", "--robot", ROBOT, "--target", "0,0,400"], None);
    assert_eq!(out.status.code(), Some(3));
    let err = one_line_error(&out);
    assert!(err.contains("unreachable") && err.contains("152.0000 mm"), "{err}");
    // No tool on the series unit; a malformed target.
    assert_eq!(swabplan(&["ik", "--robot", UNIT, "--tool", "--target", "0,0,100"], None).status.code(), Some(2));
    assert_eq!(swabplan(&["ik", "--robot", ROBOT, "--target", "0,0"], None).status.code(), Some(2));
    assert_eq!(
        swabplan(&["ik", "--robot", ROBOT, "--target", "0,0,100", "--axis", "0,0,1"], None).status.code(),
        Some(2)
    );
}

#[test]
fn negative_numbers_after_an_option_are_its_value_not_a_flag() {
    // `--angles -10,5`: the value starts with a hyphen (this worked before; kept so).
    let out = swabplan(&["fk", "--robot", UNIT, "--angles", "-10,5", "--deg"], None);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let angles = json_lines(&out)[0]["angles"].clone();
    assert!((angles[0].as_f64().expect("angle") - (-10f64).to_radians()).abs() < 1e-15, "{angles}");
    assert!((angles[1].as_f64().expect("angle") - 5f64.to_radians()).abs() < 1e-15, "{angles}");

    // `--lengths -60,...` reaches the length check instead of clap's "unexpected argument".
    let out = swabplan(&["cables", "--robot", UNIT, "--lengths", "-60,60,124,124"], None);
    assert_eq!(out.status.code(), Some(2));
    let err = one_line_error(&out);
    assert!(!err.contains("unexpected argument"), "{err}");
    assert!(err.contains("cable length 1 is not a finite positive number"), "{err}");

    // `--tolerance -1` reaches the tolerance check.
    let out = swabplan(&["cables", "--robot", UNIT, "--lengths", "60,60,124,124", "--tolerance", "-1"], None);
    assert_eq!(out.status.code(), Some(2));
    let err = one_line_error(&out);
    assert!(err.contains("--tolerance must be a number ≥ 0 mm, got -1"), "{err}");
}
