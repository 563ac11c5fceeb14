//! Invalid scenes give located errors (`FILE:LINE:COLUMN: field.path: message`); mesh
//! obstacles are read from OBJ and STL files.

mod support;

use std::path::{Path, PathBuf};

use planner::geometry::Shape;
use planner::scene::parse_scene;
use support::{clinic_path, scenes_dir};

fn clinic_text() -> String {
    std::fs::read_to_string(clinic_path()).expect("clinic.yaml")
}

/// The clinic scene with the first line starting with `from` (after indentation) replaced.
fn edited(from: &str, to: &str) -> (String, usize) {
    let text = clinic_text();
    let mut line_no = 0;
    let lines: Vec<String> = text
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if line_no == 0 && l.trim_start().starts_with(from) {
                line_no = i + 1;
                let indent = &l[..l.len() - l.trim_start().len()];
                format!("{indent}{to}")
            } else {
                l.to_string()
            }
        })
        .collect();
    assert!(line_no > 0, "no line starts with {from}");
    (lines.join("\n") + "\n", line_no)
}

/// Parses as if the text were scenes/clinic.yaml (so relative paths resolve).
fn parse(text: &str) -> Result<planner::scene::Scene, files::FileError> {
    parse_scene(text, &clinic_path())
}

fn expect_error(text: &str, line: usize, path_part: &str, message_part: &str) -> files::FileError {
    let e = parse(text).expect_err("the scene must be refused");
    let shown = e.to_string();
    let (l, _c) = e.location.unwrap_or_else(|| panic!("no location in `{shown}`"));
    assert_eq!(l, line, "wrong line in `{shown}`");
    assert!(e.path.contains(path_part), "path `{}` lacks `{path_part}` in `{shown}`", e.path);
    assert!(shown.contains(message_part), "`{shown}` lacks `{message_part}`");
    assert!(shown.starts_with(&format!("{}:{l}:", clinic_path().display())), "{shown}");
    e
}

#[test]
fn clinic_parses_as_text() {
    parse(&clinic_text()).unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn yaml_syntax_error_is_located() {
    let (text, line) = edited("margin:", "margin: [2, 3");
    let e = parse(&text).expect_err("syntax error");
    let (l, _) = e.location.expect("location");
    assert!(l >= line, "{e}");
}

#[test]
fn unknown_field_is_located() {
    let (text, line) = edited("margin:", "margn: 2");
    expect_error(&text, line, "", "unknown field `margn`");
    let (text, line) = edited("pitch_deg:", "pitch: 10");
    expect_error(&text, line, "head", "unknown field `pitch`");
}

#[test]
fn missing_field_is_reported() {
    let (text, _) = edited("travel:", "# travel removed");
    let e = parse(&text).expect_err("missing travel");
    assert!(e.to_string().contains("missing field `travel`"), "{e}");
    assert!(e.location.is_some(), "{e}");
    assert!(e.path.contains("stage"), "{e}");
}

#[test]
fn wrong_type_is_located() {
    let (text, line) = edited("margin:", "margin: wide");
    expect_error(&text, line, "margin", "invalid type");
    let (text, line) = edited("task:", "task: { kind: pick }");
    expect_error(&text, line, "task", "expected a sequence");
}

#[test]
fn negative_size_is_located() {
    let (text, line) = edited("size: [40, 40, 76.6]", "size: [40, -40, 76.6]");
    expect_error(&text, line, "holder.size", "expected a positive number from 0.001 to 10000, got -40");
    let (text, line) = edited("margin:", "margin: -1");
    expect_error(&text, line, "margin", "expected a margin in mm from 0 to 50");
}

#[test]
fn missing_robot_file_is_located() {
    let (text, line) = edited("robot:", "robot: robots/no_such_robot.yaml");
    expect_error(&text, line, "robot", "no_such_robot.yaml` does not exist");
}

#[test]
fn missing_mesh_file_is_located() {
    let text = clinic_text().replace(
        "obstacles:\n",
        "obstacles:\n  - name: lamp\n    shape: { mesh: { file: meshes/no_such_lamp.stl } }\n",
    );
    let line = text.lines().position(|l| l.contains("no_such_lamp")).expect("line") + 1;
    expect_error(&text, line, "obstacles[0].shape.mesh.file", "no_such_lamp.stl` does not exist");
}

#[test]
fn post_parse_checks_are_located_too() {
    // A break point that does not fit the tube: found after parsing, located by its field.
    let (text, line) = edited("height: 100", "height: 84");
    expect_error(&text, line, "tube.height", "does not fit");
    // A start configuration with the wrong number of angles.
    let (text, line) = edited("start_deg:", "start_deg: [0, 0, 0]");
    expect_error(&text, line, "start_deg", "expected 4 angles");
    // A stage start outside the travel.
    let (text, line) = edited("start_stage:", "start_stage: 500");
    expect_error(&text, line, "start_stage", "within the stage travel");
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("swabplan-scene-test-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

fn scene_with_obstacles(dir: &Path, obstacles: &str) -> PathBuf {
    let robot = scenes_dir().join("robots/cruciform.yaml");
    let text = clinic_text()
        .replace("robot: robots/cruciform.yaml", &format!("robot: {}", robot.display()))
        .replace("obstacles:\n", &format!("obstacles:\n{obstacles}"));
    let path = dir.join("scene.yaml");
    std::fs::write(&path, text).expect("write scene");
    path
}

#[test]
fn mesh_obstacles_are_read_from_obj_and_stl() {
    let dir = temp_dir("mesh");
    let meshes = scenes_dir().join("meshes");
    let obstacles = format!(
        "  - name: cube\n    pose: {{ position: [0, 600, 1000] }}\n    shape: {{ mesh: {{ file: {} }} }}\n  \
         - name: tetra\n    pose: {{ position: [0, -600, 1000] }}\n    shape: {{ convex_mesh: {{ file: {} }} }}\n  \
         - name: wedge\n    pose: {{ position: [0, 700, 1000] }}\n    shape: {{ mesh: {{ file: {} }} }}\n",
        meshes.join("cube.obj").display(),
        meshes.join("tetra.stl").display(),
        meshes.join("tetra.stl").display(),
    );
    let scene = planner::scene::load_scene(scene_with_obstacles(&dir, &obstacles)).unwrap_or_else(|e| panic!("{e}"));
    let cube = scene.solids.iter().find(|s| s.name == "cube").expect("cube");
    match &cube.shape {
        Shape::TriMesh { vertices, triangles } => {
            assert_eq!((vertices.len(), triangles.len()), (8, 12));
        }
        other => panic!("{other:?}"),
    }
    let tetra = scene.solids.iter().find(|s| s.name == "tetra").expect("tetra");
    assert!(matches!(&tetra.shape, Shape::ConvexHull { points } if points.len() == 4));
    let wedge = scene.solids.iter().find(|s| s.name == "wedge").expect("wedge");
    assert!(matches!(&wedge.shape, Shape::TriMesh { triangles, .. } if triangles.len() == 4));

    // A relative mesh path resolves against the scene's folder.
    std::fs::copy(meshes.join("cube.obj"), dir.join("local.obj")).expect("copy");
    let local = "  - name: local\n    shape: { mesh: { file: local.obj } }\n";
    planner::scene::load_scene(scene_with_obstacles(&dir, local)).unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn open_and_unreadable_meshes_are_refused() {
    let dir = temp_dir("badmesh");
    std::fs::write(dir.join("open.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").expect("write");
    std::fs::write(dir.join("junk.stl"), b"\x00\x01 definitely not an stl").expect("write");
    std::fs::write(dir.join("flat.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n").expect("write");
    for (obstacle, message) in [
        ("  - name: m\n    shape: { mesh: { file: open.obj } }\n", "not closed"),
        ("  - name: m\n    shape: { mesh: { file: junk.stl } }\n", "cannot read mesh"),
        ("  - name: m\n    shape: { convex_mesh: { file: flat.obj } }\n", "one plane"),
        ("  - name: m\n    shape: { convex_mesh: { points: [[0, 0, 0], [1, 0, 0], [0, 1, 0]] } }\n", "at least 4"),
        ("  - name: table\n    shape: { sphere: { radius: 5 } }\n", "already the name"),
    ] {
        let path = scene_with_obstacles(&dir, obstacle);
        let e = planner::scene::load_scene(&path).expect_err(message);
        assert!(e.to_string().contains(message), "`{e}` lacks `{message}`");
        assert!(e.location.is_some(), "{e}");
    }
}

#[test]
fn inline_robot_is_accepted() {
    let robot = std::fs::read_to_string(scenes_dir().join("robots/cruciform.yaml")).expect("robot");
    let inline: String =
        robot.lines().filter(|l| !l.trim_start().starts_with('#')).map(|l| format!("  {l}\n")).collect();
    let text = clinic_text().replace("robot: robots/cruciform.yaml\n", &format!("robot:\n{inline}"));
    let scene = parse(&text).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(scene.robot.dof(), 4);
    assert!(scene.robot_source.is_none());
    // An error inside the inline robot names its field under `robot`.
    let bad = text.replacen("arc_length: 50", "arc_length: -50", 1);
    let e = parse(&bad).expect_err("negative arc length");
    assert!(e.path.starts_with("robot.sections"), "{e}");
    assert!(e.location.is_some(), "{e}");
}

#[test]
fn a_check_on_a_defaulted_field_points_at_its_enclosing_field() {
    // Found by the loader's property test: `tube.bottom_thickness` is not in the file (its
    // default applies), so the error against a tiny `height` had no line and column.
    let (text, _) = edited("height: 100", "height: 0.5");
    let tube_line = clinic_text().lines().position(|l| l.starts_with("tube:")).expect("a tube") + 1;
    // The enclosing field's value: the tube's mapping, which starts on the line after `tube:`.
    let e = expect_error(&text, tube_line + 1, "tube.bottom_thickness", "height");
    assert_eq!(e.location.map(|(_, c)| c), Some(3));
}
