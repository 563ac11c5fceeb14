//! Range limits of scene files and command-line numbers (issue 14): a number far outside what
//! the robot, its stage or a room can be is refused when the scene loads, as
//! `FILE:LINE:COLUMN: field.path: expected ...` with status 2, instead of ending as `internal`,
//! blaming a derived field, or printing a 300-digit number.

mod support;

use support::{swabplan, temp_dir};

const CLINIC: &str = include_str!("../scenes/clinic.yaml");

/// The clinic scene with `from` (which must occur once) replaced by `to`, written to a temporary
/// file (the robot file named by its absolute path); returns the file and the 1-based line and
/// column where `to`'s `value` starts, found in the written text itself.
fn scene_with(tag: &str, from: &str, to: &str, value: &str) -> (String, usize, usize) {
    assert_eq!(CLINIC.matches(from).count(), 1, "`{from}` occurs once in clinic.yaml");
    let robot = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/robots/cruciform.yaml");
    let text = CLINIC.replace(from, to).replace("robot: robots/cruciform.yaml", &format!("robot: {robot}"));
    let at = text.find(to).expect("replaced") + to.find(value).expect("value in the replacement");
    let line = text[..at].matches('\n').count() + 1;
    let column = at - text[..at].rfind('\n').map_or(0, |i| i + 1) + 1;
    let dir = temp_dir(&format!("ranges-{tag}"));
    let file = dir.join("scene.yaml");
    std::fs::write(&file, text).expect("write the scene");
    (file.to_string_lossy().into_owned(), line, column)
}

/// `swabplan check` on the changed scene: status 2 and one line naming the file, the value's
/// line and column, the field and the expected range.
fn refused(tag: &str, from: &str, to: &str, value: &str, field: &str, expected: &str) {
    let (file, line, column) = scene_with(tag, from, to, value);
    let out = swabplan(&["check", &file]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{tag}: {err}");
    let want = format!("swabplan: {file}:{line}:{column}: {field}: expected {expected}");
    assert!(err.starts_with(&want), "{tag}: wanted `{want}`, got `{err}`");
    assert_eq!(err.trim_end().lines().count(), 1, "{tag}: one line: {err}");
    assert!(err.len() < 300, "{tag}: no 300-digit number: {err}");
    assert!(out.stdout.is_empty(), "{tag}: nothing on stdout");
}

#[test]
fn a_stage_speed_of_1e_minus_300_is_refused_at_its_value() {
    // Today: planned until the time scaling fails as `internal`.
    refused(
        "stage-speed",
        "max_speed: 40 ",
        "max_speed: 1e-300 ",
        "1e-300",
        "stage.max_speed",
        "a speed in mm/s from 1 to 1000, got 1e-300",
    );
}

#[test]
fn a_margin_of_1e308_is_blamed_on_the_margin_not_the_mouth() {
    refused(
        "margin",
        "\nmargin: 2\n",
        "\nmargin: 1e308\n",
        "1e308",
        "margin",
        "a margin in mm from 0 to 50, got 1e308",
    );
    // Just past the end of the range: still refused, so the bound is 50 and not "huge".
    refused("margin-51", "\nmargin: 2\n", "\nmargin: 50.5\n", "50.5", "margin", "a margin in mm from 0 to 50");
}

#[test]
fn other_fields_have_their_ranges() {
    refused(
        "stage-accel",
        "max_accel: 200 ",
        "max_accel: 1e9 ",
        "1e9",
        "stage.max_accel",
        "an acceleration in mm/s^2 from 1 to 10000, got 1e9",
    );
    refused(
        "tube-height",
        "  height: 100\n",
        "  height: 1e12\n",
        "1e12",
        "tube.height",
        "a positive number from 0.001 to 10000, got 1e12",
    );
    refused(
        "hole-radius",
        "hole_radius: 4\n",
        "hole_radius: 0.0000001\n",
        "0.0000001",
        "holder.hole_radius",
        "a positive number from 0.001 to 10000, got 1e-7",
    );
    refused(
        "head-pitch",
        "pitch_deg: 10\n",
        "pitch_deg: 7200\n",
        "7200",
        "head.pitch_deg",
        "an angle in degrees from -360 to 360, got 7200",
    );
    refused(
        "base-position",
        "position: [198.2, 0, 1320.2]",
        "position: [198.2, 0, 2e6]",
        "2e6",
        "base.position[2]",
        "a number from -10000 to 10000, got 2000000",
    );
}

#[test]
fn a_task_parameter_far_out_of_range_is_refused_at_the_step() {
    let (file, _, _) =
        scene_with("break-angle", "{ kind: break, angle_deg: 30 }", "{ kind: break, angle_deg: 1e300 }", "1e300");
    let out = swabplan(&["check", &file]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("task[5]") && err.contains("angle_deg"), "{err}");
    assert!(err.contains("expected a finite number from -10000 to 10000, got 1e300"), "{err}");
}

#[test]
fn the_schema_states_the_ranges() {
    let out = swabplan(&["schema"]);
    assert!(out.status.success());
    let schema: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let defs = &schema["$defs"];
    assert_eq!(defs["Margin"]["minimum"], 0.0);
    assert_eq!(defs["Margin"]["maximum"], 50.0);
    assert_eq!(defs["Speed"]["minimum"], 1.0);
    assert_eq!(defs["Speed"]["maximum"], 1000.0);
    assert_eq!(defs["Positive"]["maximum"], 10000.0);
    assert_eq!(schema["properties"]["margin"]["$ref"], "#/$defs/Margin");
    assert_eq!(defs["StageFile"]["properties"]["max_speed"]["$ref"], "#/$defs/Speed");
}

#[test]
fn an_ik_target_of_1e300_is_invalid_input_in_one_short_line() {
    let out = swabplan(&["ik", "--robot", "scenes/robots/cruciform.yaml", "--target", "1e300,0,200"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert_eq!(err.trim_end(), "swabplan: target: expected a number from -10000 to 10000, got `1e300`");
}

#[test]
fn an_ik_target_far_beyond_the_reach_is_invalid_but_a_near_miss_has_no_solution() {
    // The cruciform robot: 4 sections of 50 mm with connectors of 10, 14, 10 and 14 mm, 248 mm
    // straight (scenes/robots/cruciform.yaml); twice that is 496 mm.
    let far = swabplan(&["ik", "--robot", "scenes/robots/cruciform.yaml", "--target", "1000,0,200"]);
    let err = String::from_utf8_lossy(&far.stderr);
    assert_eq!(far.status.code(), Some(2), "{err}");
    assert!(err.contains("expected a point within 496 mm of the base (twice the robot's reach of 248 mm)"), "{err}");
    // Just beyond the straight robot's tip: a search that fails (status 3), as before.
    let near = swabplan(&["ik", "--robot", "scenes/robots/cruciform.yaml", "--target", "0,0,260"]);
    assert_eq!(near.status.code(), Some(3), "{}", String::from_utf8_lossy(&near.stderr));
}

#[test]
fn other_command_line_numbers_are_bounded_too() {
    let out = swabplan(&["fk", "--robot", "scenes/robots/cruciform.yaml", "--angles", "0,0,0,1e20"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("angles: expected a number from -10000 to 10000, got `1e20`"), "{err}");
}
