//! The task model: the clinic's task parses with its defaults, and bad entries give errors that
//! name the entry (0-based, `task[2]`) and the field.

use planner::scene::load_scene;
use planner::scene::task::{
    parse_task, BreakParams, InsertParams, MoveTarget, Region, SampleParams, Step, StepKind, TaskError, TaskStep,
};

fn steps(yaml: &str) -> Vec<TaskStep> {
    serde_yaml::from_str(yaml).expect("test YAML is a list of steps")
}

fn error(yaml: &str) -> TaskError {
    parse_task(&steps(yaml)).expect_err("the task should be refused")
}

#[test]
fn clinic_task_parses_with_defaults() {
    let scene = load_scene(concat!(env!("CARGO_MANIFEST_DIR"), "/../scenes/clinic.yaml")).expect("clinic loads");
    let task = &scene.task;
    let kinds: Vec<_> = task.iter().map(|s| s.kind().name()).collect();
    assert_eq!(kinds, ["grasp", "insert", "sample", "retract", "tube", "break", "release", "park"]);
    assert_eq!(task[1], Step::Insert(InsertParams { standoff: 30.0 }));
    assert_eq!(
        task[2],
        Step::Sample(SampleParams {
            regions: vec![Region::PosteriorWall, Region::TonsilLeft, Region::TonsilRight],
            strokes: 3,
            stroke_length: 10.0,
            press_depth: 1.0,
            press_force_n: None,
            abort_force_n: 1.4,
            min_stroke_length: 6.0
        })
    );
    match &task[5] {
        Step::Break(b) => {
            assert!((b.angle - 30f64.to_radians()).abs() < 1e-12);
            assert_eq!(b.direction, None);
        }
        other => panic!("expected a break, got {other:?}"),
    }
}

#[test]
fn every_kind_and_its_defaults() {
    let task = parse_task(&steps(
        "- { kind: sample }\n- { kind: break }\n- { kind: dwell, seconds: 1.5 }\n\
         - { kind: move, to: { angles_deg: [10, 0, -10, 0], stage: 20 } }\n\
         - { kind: move, to: { position: [300, 0, 1100], axis: [0, 0, -1] } }\n\
         - { kind: sample, regions: [tonsil_right], strokes: 5, stroke_length: 8, press_depth: 0.5 }\n\
         - { kind: break, angle_deg: 25, direction: [0, 2, 0] }\n- { kind: insert, standoff: 40 }",
    ))
    .expect("parses");
    assert_eq!(task[0], Step::Sample(SampleParams::default()));
    assert_eq!(task[1], Step::Break(BreakParams::default()));
    assert_eq!(task[2], Step::Dwell { seconds: 1.5 });
    match &task[3] {
        Step::Move(MoveTarget::Angles { angles, stage }) => {
            assert!((angles[0] - 10f64.to_radians()).abs() < 1e-12 && *stage == Some(20.0));
        }
        other => panic!("{other:?}"),
    }
    match &task[4] {
        Step::Move(MoveTarget::ToolPose { position, axis: Some((a, tol)) }) => {
            assert_eq!(position.z, 1100.0);
            assert!((a.z + 1.0).abs() < 1e-12 && (tol - 5f64.to_radians()).abs() < 1e-12);
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(
        task[5],
        Step::Sample(SampleParams {
            regions: vec![Region::TonsilRight],
            strokes: 5,
            stroke_length: 8.0,
            press_depth: 0.5,
            press_force_n: None,
            abort_force_n: 1.4,
            min_stroke_length: 6.0
        })
    );
    match &task[6] {
        Step::Break(b) => assert_eq!(b.direction, Some(nalgebra::Vector3::new(0.0, 1.0, 0.0))),
        other => panic!("{other:?}"),
    }
    assert_eq!(task[7], Step::Insert(InsertParams { standoff: 40.0 }));
}

#[test]
fn a_press_may_be_a_target_force_and_the_abort_force_is_a_parameter() {
    let task = parse_task(&steps("- { kind: sample, press_force_n: 0.5, abort_force_n: 1.2 }")).expect("parses");
    let Step::Sample(p) = &task[0] else { panic!("{:?}", task[0]) };
    assert_eq!((p.press_force_n, p.abort_force_n), (Some(0.5), 1.2));
    // The depth at a region is the force over its stiffness: 0.5 N / 0.25 N/mm = 2 mm.
    assert_eq!(p.press_depth_in(0.25), 2.0);
    // Without a force, the depth whatever the stiffness.
    assert_eq!(SampleParams::default().press_depth_in(0.25), 1.0);
}

#[test]
fn min_stroke_length_defaults_to_6_mm_or_the_stroke_when_shorter() {
    let task = parse_task(&steps(
        "- { kind: sample, stroke_length: 5 }\n- { kind: sample, min_stroke_length: 8.5 }\n\
         - { kind: sample, stroke_length: 12 }",
    ))
    .expect("parses");
    let min = |s: &Step| match s {
        Step::Sample(p) => (p.stroke_length, p.min_stroke_length),
        other => panic!("{other:?}"),
    };
    assert_eq!(min(&task[0]), (5.0, 5.0));
    assert_eq!(min(&task[1]), (10.0, 8.5));
    assert_eq!(min(&task[2]), (12.0, 6.0));
}

#[test]
fn bad_entries_name_the_step_and_the_field() {
    let cases: &[(&str, &[&str])] = &[
        ("- { kind: grasp }\n- { kind: wave }", &["task[1].kind: ", "unknown kind `wave`", "grasp"]),
        ("- { kind: grasp, speed: 3 }", &["task[0].speed: ", "`grasp`", "unknown parameter", "no parameters"]),
        ("- { kind: park }\n- { kind: sample, stroke: 3 }", &["task[1].stroke: ", "unknown parameter", "`strokes`"]),
        ("- { kind: sample, strokes: 0 }", &["task[0].strokes: ", "whole number"]),
        ("- { kind: sample, strokes: 2.5 }", &["task[0].strokes: ", "whole number"]),
        ("- { kind: sample, regions: [posterior_wall, nose] }", &["task[0].regions[1]: ", "unknown region `nose`"]),
        ("- { kind: sample, regions: [tonsil_left, tonsil_left] }", &["task[0].regions[1]: ", "twice"]),
        ("- { kind: sample, regions: [] }", &["task[0].regions: ", "at least one"]),
        ("- { kind: sample, press_depth: -1 }", &["task[0].press_depth: ", "≥ 0"]),
        ("- { kind: sample, abort_force_n: 0 }", &["task[0].abort_force_n: ", "> 0 and at most 1.4 N", "got 0"]),
        ("- { kind: sample, abort_force_n: 1.5 }", &["task[0].abort_force_n: ", "at most 1.4 N", "got 1.5"]),
        ("- { kind: sample, abort_force_n: -0.2 }", &["task[0].abort_force_n: ", "got -0.2"]),
        (
            "- { kind: sample, press_depth: 1, press_force_n: 0.5 }",
            &["task[0].press_force_n: ", "either `press_depth` (mm) or `press_force_n` (N), not both"],
        ),
        ("- { kind: sample, press_force_n: 0 }", &["task[0].press_force_n: ", "> 0 and below the abort force"]),
        (
            "- { kind: sample, press_force_n: 1.0, abort_force_n: 0.9 }",
            &["task[0].press_force_n: ", "below the abort force (0.9 N), got 1"],
        ),
        ("- { kind: sample, stroke_length: abc }", &["task[0].stroke_length: ", "finite number"]),
        ("- { kind: sample, min_stroke_length: 0 }", &["task[0].min_stroke_length: ", "> 0"]),
        ("- { kind: sample, min_stroke_length: .nan }", &["task[0].min_stroke_length: ", "finite number"]),
        (
            "- { kind: sample, min_stroke_length: 12 }",
            &["task[0].min_stroke_length: ", "at most the stroke_length (10 mm), got 12"],
        ),
        (
            "- { kind: sample, stroke_length: 7, min_stroke_length: 7.5 }",
            &["task[0].min_stroke_length: ", "at most the stroke_length (7 mm)"],
        ),
        ("- { kind: break, angle_deg: 120 }", &["task[0].angle_deg: ", "(0, 90)"]),
        ("- { kind: break, direction: [0, 0, 0] }", &["task[0].direction: ", "non-zero"]),
        ("- { kind: break, direction: [1, 0] }", &["task[0].direction: ", "3 numbers"]),
        ("- { kind: dwell }", &["task[0].seconds: ", "missing parameter"]),
        ("- { kind: dwell, seconds: -2 }", &["task[0].seconds: ", "≥ 0"]),
        ("- { kind: move }", &["task[0].to: ", "missing parameter"]),
        ("- { kind: move, to: { angles_deg: [0, 0, 0, 0], position: [0, 0, 0] } }", &["task[0].to: ", "not both"]),
        ("- { kind: move, to: { position: [0, 0, 0], speed: 1 } }", &["task[0].to.speed: ", "unknown field"]),
        ("- { kind: move, to: {} }", &["task[0].to: ", "angles_deg"]),
        ("- { kind: insert, standoff: 0 }", &["task[0].standoff: ", "> 0"]),
    ];
    for (yaml, wants) in cases {
        let msg = error(yaml).to_string();
        for w in *wants {
            assert!(msg.contains(w), "for {yaml:?} the error {msg:?} should contain {w:?}");
        }
    }
}

#[test]
fn errors_carry_the_index() {
    match error("- { kind: grasp }\n- { kind: insert }\n- { kind: sample, strokes: -1 }") {
        TaskError::BadParam { index, kind, field, .. } => {
            assert_eq!((index, kind, field.as_str()), (2, StepKind::Sample, "strokes"));
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_bad_min_stroke_length_is_located_in_the_scene_file() {
    let path = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../scenes/clinic.yaml"));
    let text = std::fs::read_to_string(path).expect("clinic");
    let from = "strokes: 3 }";
    let at = text.find(from).expect("the clinic's sample entry");
    let edited = text.replacen(from, "strokes: 3, min_stroke_length: 11 }", 1);
    let line = text[..at].lines().count();
    let column = edited.lines().nth(line - 1).and_then(|l| l.find("11 }")).expect("the value") + 1;
    let e = planner::scene::parse_scene(&edited, path).map(|_| ()).expect_err("longer than the stroke").to_string();
    let want = format!("clinic.yaml:{line}:{column}: task[2].min_stroke_length: expected at most the stroke_length");
    assert!(e.contains(&want), "{e}\nwanted {want}");
}
