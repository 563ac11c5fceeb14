//! `--head FILE` on `run` and `dry-run`: a measured head replaces the scene's, the output lists
//! the assumed anatomy, and a bad head file is a located error with status 2 and no files.

mod support;

use support::{swabplan, temp_dir};

/// The clinic's head as a camera would give it (the pose of scenes/clinic.yaml), mouth measured.
const CLINIC_HEAD: &str =
    "pose:\n  position: [700, 0, 1200]\n  rpy_deg: [0, 0, 180]\npitch_deg: 10\nmouth: { height: 45 }\n";

fn write(dir: &std::path::Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).expect("head file");
    p.to_str().expect("utf-8").to_string()
}

#[test]
fn dry_run_with_a_measured_head_lists_the_assumed_anatomy() {
    let dir = temp_dir("cli-head-ok");
    let head = write(
        &dir,
        "head.json",
        r#"{"pose": {"position": [700, 0, 1200], "rpy_deg": [0, 0, 180]}, "pitch_deg": 10, "mouth": {"height": 45}, "tonsils": {"gap": 22.4}}"#,
    );
    let out = swabplan(&["dry-run", "scenes/clinic.yaml", "--head", &head, "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    assert_eq!(v["head"]["file"], head.as_str());
    let assumed: Vec<&str> = v["head"]["assumed"].as_array().expect("list").iter().filter_map(|x| x.as_str()).collect();
    assert_eq!(assumed.len(), 49 - 2, "{assumed:?}");
    assert!(
        assumed.contains(&"tonsils.height") && !assumed.contains(&"tonsils.gap") && !assumed.contains(&"mouth.height")
    );
    // The scene's own head: no `head` key (nothing was assumed on the command line's behalf).
    let own = swabplan(&["dry-run", "scenes/clinic.yaml", "--json"]);
    let own: serde_json::Value = serde_json::from_slice(&own.stdout).expect("JSON");
    assert!(own.get("head").is_none());
    // The clinic's own head written as a measurement plans the same procedure.
    assert_eq!(v["duration_s"], own["duration_s"]);
    let table = swabplan(&["dry-run", "scenes/clinic.yaml", "--head", &head]);
    let text = String::from_utf8_lossy(&table.stdout);
    assert!(
        text.lines().next().is_some_and(|l| l.starts_with("head: measured") && l.contains("tonsils.height")),
        "{text}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn run_with_a_measured_head_records_it_in_the_report() {
    let dir = temp_dir("cli-head-run");
    let head = write(&dir, "head.yaml", CLINIC_HEAD);
    let out_dir = dir.join("out");
    let out = swabplan(&["run", "scenes/clinic.yaml", "--head", &head, "--out", out_dir.to_str().expect("utf-8")]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out_dir.join("report.json")).expect("report")).expect("JSON");
    assert_eq!(report["head"]["file"], head.as_str());
    assert_eq!(report["head"]["assumed"].as_array().map(Vec::len), Some(48));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_head_files_exit_2_located_and_write_nothing() {
    let dir = temp_dir("cli-head-bad");
    let pose = "pose:\n  position: [700, 0, 1200]\n  rpy_deg: [0, 0, 180]\n";
    let cases = [
        ("typo.yaml", format!("{pose}mouth: {{ height: 45 }}\ntonsil: {{ gap: 20 }}\n"), ":5:1: tonsil: unknown field"),
        (
            "nan.yaml",
            "pose:\n  position: [700, 0, .nan]\n  rpy_deg: [0, 0, 180]\nmouth: { height: 45 }\n".into(),
            ":2:22: pose.position[2]: expected a number from -10000 to 10000",
        ),
        ("no_mouth.yaml", pose.to_string(), ":1:1: mouth.height: missing"),
    ];
    for (name, text, expected) in cases {
        let head = write(&dir, name, &text);
        let out_dir = dir.join(format!("out-{name}"));
        for args in [
            vec!["run", "scenes/clinic.yaml", "--head", &head, "--out", out_dir.to_str().expect("utf-8")],
            vec!["dry-run", "scenes/clinic.yaml", "--head", &head],
        ] {
            let out = swabplan(&args);
            let stderr = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(2), "{name}: {stderr}");
            assert!(stderr.contains(&format!("{head}{expected}")), "{name}: {stderr}");
            assert!(out.stdout.is_empty(), "{name}: nothing printed");
        }
        assert!(!out_dir.exists(), "{name}: no output directory");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn schema_head_requires_the_pose_and_the_mouth_opening() {
    let out = swabplan(&["schema", "head"]);
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(v["schema_version"], tasks::SCHEMA_VERSION);
    assert_eq!(v["required"], serde_json::json!(["pose", "mouth"]));
    assert_eq!(v["properties"]["mouth"]["required"], serde_json::json!(["height"]));
    assert_eq!(v["properties"]["pose"]["required"], serde_json::json!(["position"]));
    assert_eq!(v["additionalProperties"], false);
    assert!(v["properties"]["tonsils"].is_object());
    // The scene schema is still the default and keeps `head` optional-free as before.
    let scene: serde_json::Value = serde_json::from_slice(&swabplan(&["schema"]).stdout).expect("JSON");
    assert!(scene["properties"]["head"].is_object() && scene["properties"]["robot"].is_object());
}
