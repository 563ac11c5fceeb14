//! The scene commands: `check`, `clearance` and `schema`, against geometry worked by hand.

mod support;

use support::{json, swabplan};

use std::path::PathBuf;

/// A scene with the robot standing straight up at the origin, a ball beside it at a known
/// distance, and the head, holder and tube far away.
fn ball_scene(ball: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("swabplan-scene-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let robot = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes/robots/cruciform.yaml");
    let text = format!(
        "robot: {}\nbase: {{ position: [0, 0, 0] }}\nhead: {{ pose: {{ position: [3000, 0, 0] }} }}\n\
         holder: {{ pose: {{ position: [-3000, 0, 0] }}, size: [40, 40, 70], hole_radius: 4, hole_depth: 35 }}\n\
         tube: {{ pose: {{ position: [0, 3000, 0] }}, inner_radius: 7, outer_radius: 8, height: 100, medium_height: 20, rack: {{ size: [60, 60, 50] }} }}\n\
         obstacles:\n  - {{ name: ball, pose: {{ position: {ball} }}, shape: {{ sphere: {{ radius: 10 }} }} }}\n",
        robot.display()
    );
    let file = dir.join(format!("ball-{}.yaml", ball.replace([',', ' ', '[', ']'], "_")));
    // Tests run in parallel and may ask for the same scene: write aside, then rename, so no
    // reader sees a half-written file.
    let tmp =
        dir.join(format!("{}.tmp-{:?}", file.file_name().unwrap().to_string_lossy(), std::thread::current().id()));
    std::fs::write(&tmp, text).unwrap();
    std::fs::rename(&tmp, &file).unwrap();
    file
}

#[test]
fn check_summarises_the_clinic() {
    let out = swabplan(&["check", "scenes/clinic.yaml"]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let v = json(&out);
    assert_eq!(v["schema_version"], tasks::SCHEMA_VERSION);
    assert_eq!(v["valid"], true);
    assert_eq!(v["head_regions"].as_array().unwrap().len(), 16);
    assert_eq!(v["margin"], 2.0);
    assert_eq!(v["start"]["free"], true);
    assert!(v["objects"].as_array().unwrap().iter().any(|o| o["name"] == "tube"));
}

#[test]
fn every_shipped_scene_checks() {
    let mut files = vec![PathBuf::from("scenes/clinic.yaml")];
    for entry in std::fs::read_dir(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes/variants")).unwrap() {
        files.push(entry.unwrap().path());
    }
    assert!(files.len() >= 7);
    for f in files {
        let out = swabplan(&["check", f.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(0), "{}: {}", f.display(), String::from_utf8_lossy(&out.stderr));
    }
}

#[test]
fn clearance_to_a_ball_beside_the_straight_robot() {
    // Body radius 21 mm, ball radius 10 mm, centre 40 mm off the axis at z = 100 (on sheet 2,
    // which spans z 60..110): 40 − 21 − 10 = 9 mm, below the 18 mm self-clearance of the
    // straight robot's envelope.
    let out = swabplan(&["clearance", ball_scene("[40, 0, 100]").to_str().unwrap(), "--angles", "0,0,0,0"]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let v = json(&out);
    assert!((v["clearance"].as_f64().unwrap() - 9.0).abs() < 1e-3, "{v}");
    assert_eq!(v["collision"], false);
    assert_eq!(v["margin_ok"], true);
    assert_eq!(v["closest"], serde_json::json!(["section2", "ball"]));
    // Inside the 2 mm margin but not touching: 32 − 21 − 10 = 1 mm.
    let v = json(&swabplan(&["clearance", ball_scene("[32, 0, 100]").to_str().unwrap(), "--angles", "0,0,0,0"]));
    assert!(
        (v["clearance"].as_f64().unwrap() - 1.0).abs() < 1e-3 && v["margin_ok"] == false && v["collision"] == false
    );
    // Penetrating by 3 mm: signed distance −3.
    let v = json(&swabplan(&["clearance", ball_scene("[28, 0, 100]").to_str().unwrap(), "--angles", "0,0,0,0"]));
    assert!((v["clearance"].as_f64().unwrap() + 3.0).abs() < 1e-3 && v["collision"] == true, "{v}");
}

#[test]
fn the_held_swab_counts_only_when_attached() {
    // Straight up, the swab runs from the tool (263 mm) along z; a ball on the axis above it.
    let scene = ball_scene("[0, 0, 380]");
    let free = json(&swabplan(&["clearance", scene.to_str().unwrap(), "--angles", "0,0,0,0"]));
    let held = json(&swabplan(&["clearance", scene.to_str().unwrap(), "--angles", "0,0,0,0", "--attached"]));
    assert_eq!(free["collision"], false);
    assert_eq!(held["collision"], true, "{held}");
    assert!(held["closest"][0].as_str().unwrap().starts_with("swab_"));
}

#[test]
fn clearance_rejects_bad_configurations() {
    let scene = ball_scene("[40, 0, 100]");
    for angles in ["0,0,0", "0,0,0,0,5", "100,0,0,0"] {
        let out = swabplan(&["clearance", scene.to_str().unwrap(), "--angles", angles, "--deg"]);
        assert_eq!(out.status.code(), Some(2), "{angles}");
    }
    let out = swabplan(&["clearance", "no/such/scene.yaml", "--angles", "0,0,0,0"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn an_invalid_scene_is_located() {
    let dir = std::env::temp_dir().join(format!("swabplan-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("bad.yaml");
    let good = std::fs::read_to_string(PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes/clinic.yaml")).unwrap();
    let robot = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes/robots/cruciform.yaml");
    let text = good
        .replace("robot: robots/cruciform.yaml", &format!("robot: {}", robot.display()))
        .replace("margin: 2", "margin: -2");
    std::fs::write(&file, &text).unwrap();
    let line = text.lines().position(|l| l.starts_with("margin: -2")).unwrap() + 1;
    let out = swabplan(&["check", file.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains(&format!("bad.yaml:{line}:9: margin:")), "{err}");
}

#[test]
fn schema_is_a_json_schema_of_the_scene_format() {
    let out = swabplan(&["schema"]);
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["schema_version"], tasks::SCHEMA_VERSION);
    for key in ["robot", "base", "stage", "head", "swab", "holder", "tube", "margin", "task"] {
        assert!(v["properties"].get(key).is_some(), "{key}");
    }
    // The platform block is in the schema with its adjustment names.
    assert!(v["properties"].get("platform").is_some());
    let text = serde_json::to_string(&v).unwrap();
    for key in ["yaw_deg", "tilt_deg", "rides", "applied", "\"height\""] {
        assert!(text.contains(key), "{key}");
    }
}

/// `check` on the ball scene with `entry` as the third task entry (`task[2]`): exit 2 and the
/// error on stderr.
fn check_task(name: &str, entry: &str) -> (String, String) {
    let base = std::fs::read_to_string(ball_scene("[50, 0, 100]")).unwrap();
    let text = format!("{base}task:\n  - kind: grasp\n  - kind: insert\n{entry}");
    let file = ball_scene("[50, 0, 100]").with_file_name(format!("task-{name}.yaml"));
    std::fs::write(&file, &text).unwrap();
    let out = swabplan(&["check", file.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(out.status.code(), Some(2), "{name}: {err}");
    (text, err)
}

/// The 1-based line and column of the first `needle` on the line that contains `line_has`.
fn position(text: &str, line_has: &str, needle: &str) -> (usize, usize) {
    let (i, line) = text.lines().enumerate().find(|(_, l)| l.contains(line_has)).expect("the line");
    (i + 1, line.find(needle).expect("the needle") + 1)
}

#[test]
fn check_refuses_a_bad_task_at_its_field() {
    // An unknown parameter: at its key.
    let (text, err) = check_task("stroke", "  - kind: sample\n    stroke: 3\n");
    let (l, c) = position(&text, "stroke: 3", "stroke");
    assert!(err.contains(&format!("task-stroke.yaml:{l}:{c}: task[2].stroke: ")), "{err}");
    assert!(err.contains("unknown parameter") && err.contains("`strokes`"), "{err}");
    // An unknown kind: at the kind's value.
    let (text, err) = check_task("brake", "  - kind: brake\n");
    let (l, c) = position(&text, "kind: brake", "brake");
    assert!(err.contains(&format!("task-brake.yaml:{l}:{c}: task[2].kind: unknown kind `brake`")), "{err}");
    // An unknown region: at the list item.
    let (text, err) = check_task("region", "  - kind: sample\n    regions: [posterior_wal]\n");
    let (l, c) = position(&text, "regions: [posterior_wal]", "posterior_wal");
    assert!(err.contains(&format!("task-region.yaml:{l}:{c}: task[2].regions[0]: unknown region")), "{err}");
    // An angle out of range: at the value.
    let (text, err) = check_task("angle", "  - kind: break\n    angle_deg: 300\n");
    let (l, c) = position(&text, "angle_deg: 300", "300");
    assert!(
        err.contains(&format!("task-angle.yaml:{l}:{c}: task[2].angle_deg: expected an angle in (0, 90)")),
        "{err}"
    );
}

#[test]
fn the_schema_lists_the_step_kinds() {
    let out = swabplan(&["schema"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    let v: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    let step = &v["$defs"]["TaskStep"]["properties"]["kind"];
    let kinds: Vec<&str> = step["enum"].as_array().expect("an enum").iter().filter_map(|k| k.as_str()).collect();
    assert_eq!(kinds, ["grasp", "insert", "sample", "retract", "tube", "break", "release", "park", "move", "dwell"]);
}
