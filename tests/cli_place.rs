//! `swabplan place`: the heads the clinic's layout cannot serve get a placement, the placed
//! scene (`--out`) plans with `run` exactly what `place` (and `run --place`) found and passes
//! `validate --procedure`; bad platform blocks are located errors (exit 2) and a head nobody
//! can reach is `no_placement` (exit 3), nothing written either way.

mod support;

use support::{json, swabplan, temp_dir};

use std::path::{Path, PathBuf};

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

/// `place SCENE --out`, then `run` on the placed file and `run SCENE --place`: the same
/// schedule bytes; the placed schedule passes `validate --procedure`. Returns place's JSON.
fn placed_plans_as_found(scene: &str, tag: &str) -> serde_json::Value {
    let dir = temp_dir(&format!("cli-place-{tag}"));
    let placed = dir.join("placed.yaml");
    let out = swabplan(&["place", scene, "--json", "--out", s(&placed)]);
    assert!(out.status.success(), "{scene}: {}", String::from_utf8_lossy(&out.stderr));
    let v = json(&out);
    assert_eq!(v["schema_version"], tasks::SCHEMA_VERSION);
    assert_eq!(v["success"], true);
    assert!(v["weighted_travel_mm"].as_f64().is_some() && v["in_mouth_clearance_mm"].as_f64().is_some(), "{v}");
    let text = std::fs::read_to_string(&placed).expect("placed scene written");
    assert!(text.starts_with("# Placed by `swabplan place` from "), "{text}");
    assert!(text.contains("applied:"));

    let (a, b) = (dir.join("a"), dir.join("b"));
    let run = swabplan(&["run", s(&placed), "--out", s(&a)]);
    assert!(run.status.success(), "run on the placed scene: {}", String::from_utf8_lossy(&run.stderr));
    let run_place = swabplan(&["run", scene, "--place", "--out", s(&b)]);
    assert!(run_place.status.success(), "run --place: {}", String::from_utf8_lossy(&run_place.stderr));
    assert_eq!(json(&run_place)["placement"]["placement"], v["placement"]);
    let csv_a = std::fs::read(a.join("schedule.csv")).expect("a");
    assert!(
        csv_a == std::fs::read(b.join("schedule.csv")).expect("b"),
        "{scene}: the placed file plans as place found"
    );

    let check = swabplan(&["validate", s(&placed), s(&a.join("schedule.csv")), "--procedure"]);
    assert!(check.status.success(), "validate --procedure: {}", String::from_utf8_lossy(&check.stdout));

    // `--place` on a placed scene keeps the recorded placement: the first candidate plans.
    let again = swabplan(&["place", s(&placed), "--json"]);
    assert!(again.status.success());
    let w = json(&again);
    assert_eq!(w["placement"], v["placement"]);
    assert_eq!(w["candidates"].as_array().map(Vec::len), Some(1));
    // (A nominal placement is recorded as zeros: the candidate is then the nominal one.)
    let zero = ["x", "y", "height", "yaw_deg", "tilt_deg"].iter().all(|k| v["placement"][k] == 0.0);
    assert_eq!(w["candidates"][0]["origin"], if zero { "nominal" } else { "recorded" });
    let _ = std::fs::remove_dir_all(&dir);
    v
}

#[test]
fn the_fixed_layouts_unreachable_pitch_down_is_placed() {
    // Unplaced it fails at insert (its expect block); placed it plans, tilted chin-down.
    let v = placed_plans_as_found("scenes/regression/pitch_down_15_fixed_layout.yaml", "pitch");
    assert!(v["placement"]["tilt_deg"].as_f64().expect("tilt") < 0.0, "{v}");
    let first = &v["candidates"][0];
    assert_eq!(first["origin"], "nominal");
    assert_eq!((first["result"].as_str(), first["step"].as_str()), (Some("failed"), Some("insert")));
}

#[test]
fn a_head_turned_25_and_pitched_down_15_is_placed() {
    let v = placed_plans_as_found("scenes/variants/turned_25_pitched_down_15.yaml", "turned");
    // The layout cannot reach the turned corridor; the winner turns the platform and bends
    // the robot (the straight aims within the ranges leave the pre-insertion pose out of
    // reach: the closest found 0.6 mm away).
    let first = &v["candidates"][0];
    assert_eq!((first["origin"].as_str(), first["step"].as_str()), (Some("nominal"), Some("insert")));
    let last = v["candidates"].as_array().and_then(|c| c.last()).expect("candidates");
    assert!(last["origin"].as_str().is_some_and(|o| o.starts_with("aim bent")), "{v}");
}

#[test]
fn a_head_moved_40_sideways_and_30_down_is_placed() {
    placed_plans_as_found("scenes/variants/moved_40_sideways_30_down.yaml", "moved");
}

/// The clinic scene with `from` replaced by `to` (once), written next to the clinic file so
/// its relative paths resolve.
fn edited_clinic(from: &str, to: &str, tag: &str) -> PathBuf {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("scenes/clinic.yaml")).expect("clinic");
    assert_eq!(text.matches(from).count(), 1, "`{from}`");
    let path = root.join(format!("scenes/.cli-place-{tag}-{}.yaml", std::process::id()));
    std::fs::write(&path, text.replace(from, to)).expect("write");
    path
}

#[test]
fn bad_platform_blocks_are_located_errors_and_write_nothing() {
    let cases = [
        ("  x: [-150, 150]\n", "  x: [150, -150]\n", "platform.x", "min ≤ max", "minmax"),
        (
            "  yaw_deg: [-35, 35]\n",
            "  yaw_deg: [-35, .nan]\n",
            "platform.yaw_deg",
            "expected a number from -10000 to 10000, got NaN",
            "nan",
        ),
        (
            "    platform_column: [x, y, yaw]\n",
            "    platform_colum: [x, y, yaw]\n",
            "platform.rides.platform_colum",
            "no solid",
            "rides",
        ),
        ("  height: [-100, 100]\n", "  height: [10, 100]\n", "platform.height", "containing 0", "zero"),
        (
            "    platform_column: [x, y, yaw]\n",
            "    platform_column: [x, y, yawn]\n",
            "platform.rides",
            "unknown variant",
            "typo",
        ),
    ];
    for (from, to, field, message, tag) in cases {
        let scene = edited_clinic(from, to, tag);
        let dir = temp_dir(&format!("cli-place-{tag}"));
        let placed = dir.join("placed.yaml");
        let out = swabplan(&["place", s(&scene), "--out", s(&placed)]);
        let _ = std::fs::remove_file(&scene);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{tag}: {err}");
        // FILE:LINE:COLUMN: field: message
        let at = err.find(".yaml:").expect("a located error") + ".yaml:".len();
        let mut parts = err[at..].splitn(3, ':');
        assert!(parts.next().expect("line").parse::<usize>().is_ok(), "{err}");
        assert!(parts.next().expect("column").parse::<usize>().is_ok(), "{err}");
        assert!(err.contains(field) && err.contains(message), "{tag}: {err}");
        assert!(!placed.exists(), "nothing written");
        assert_eq!(std::fs::read_dir(&dir).expect("dir").count(), 0, "no temporary file left");
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn a_head_nobody_can_reach_is_no_placement_and_writes_nothing() {
    // A metre farther away than the clinic's head: beyond every candidate's reach (the ranges
    // allow 150 mm of floor travel).
    let scene = edited_clinic("    position: [700, 0, 1200]\n", "    position: [1700, 0, 1200]\n", "far");
    let text = std::fs::read_to_string(&scene).expect("scene");
    // The torso stays under the head's old place; move it with the head so the refusal is not
    // what stops every candidate.
    std::fs::write(
        &scene,
        text.replace("    pose: { position: [840, 0, 880] }\n", "    pose: { position: [1840, 0, 880] }\n"),
    )
    .expect("write");
    let dir = temp_dir("cli-place-far");
    let placed = dir.join("placed.yaml");
    let out = swabplan(&["place", s(&scene), "--json", "--out", s(&placed)]);
    let _ = std::fs::remove_file(&scene);
    assert_eq!(out.status.code(), Some(3), "{}", String::from_utf8_lossy(&out.stderr));
    let v = json(&out);
    assert_eq!(v["success"], false);
    assert_eq!(v["kind"], "no_placement");
    assert_eq!(v["best"]["result"], "failed");
    assert!(v["best"]["step"].as_str().is_some() && v["best"]["reason"].as_str().is_some(), "{v}");
    assert!(!placed.exists(), "nothing written");
    assert_eq!(std::fs::read_dir(&dir).expect("dir").count(), 0);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_measured_head_is_placed_and_the_placed_file_carries_it() {
    // The head of variants/turned_25_pitched_down_15.yaml, as a perception pipeline would write
    // it: the clinic cannot serve it unplaced (that scene's test above), the placed file must
    // plan it with `run` alone.
    let dir = temp_dir("cli-place-measured");
    let head = dir.join("patient.yaml");
    std::fs::write(
        &head,
        "pose: { position: [700, 0, 1200], rpy_deg: [0, 0, 180] }\npitch_deg: -5\nyaw_deg: 25\nmouth: { height: 45 }\n",
    )
    .expect("head file");
    let placed = dir.join("placed.yaml");
    let out = swabplan(&["place", "scenes/clinic.yaml", "--head", s(&head), "--json", "--out", s(&placed)]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v = json(&out);
    assert_eq!(v["head"]["file"], s(&head), "{v}");
    assert!(v["head"]["assumed"].as_array().is_some_and(|a| !a.is_empty()), "{v}");
    assert_ne!(v["candidates"][0]["result"], "planned", "the nominal layout does not serve this head: {v}");
    let text = std::fs::read_to_string(&placed).expect("placed scene written");
    assert!(text.contains("yaw_deg: 25"), "the measured head is the placed scene's head block: {text}");

    let (a, b) = (dir.join("a"), dir.join("b"));
    let run = swabplan(&["run", s(&placed), "--out", s(&a)]);
    assert!(run.status.success(), "run on the placed scene: {}", String::from_utf8_lossy(&run.stderr));
    let run_place = swabplan(&["run", "scenes/clinic.yaml", "--head", s(&head), "--place", "--out", s(&b)]);
    assert!(run_place.status.success(), "run --head --place: {}", String::from_utf8_lossy(&run_place.stderr));
    assert!(
        std::fs::read(a.join("schedule.csv")).expect("a") == std::fs::read(b.join("schedule.csv")).expect("b"),
        "the placed file plans as place found for the measured head"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
