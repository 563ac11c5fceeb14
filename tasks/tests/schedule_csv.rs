//! Schedules: built from a trajectory, written as CSV and JSON, read back strictly, motor steps.

use std::path::{Path, PathBuf};

use kinematics::{cable_map, load_robot, Robot};
use planner::timing::Trajectory;
use tasks::schedule::{MotorSteps, ReadOptions, Schedule, ScheduleError, ScheduleRow, WriteOptions, DEFAULT_PERIOD};
use tasks::sequencer::Phase;

fn robot() -> Robot {
    load_robot(&PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenes/robots/cruciform.yaml")).unwrap()
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("swabplan-schedule-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn row(robot: &Robot, t: f64, step: Option<&str>, angles: [f64; 4], stage: Option<f64>) -> ScheduleRow {
    ScheduleRow {
        t,
        step: step.map(|s| s.parse::<Phase>().expect("a phase")),
        angles: angles.to_vec(),
        cables: cable_map::cable_lengths(robot, &angles).unwrap(),
        stage,
    }
}

fn names(robot: &Robot) -> Vec<String> {
    robot.cables().iter().map(|c| c.name.clone()).collect()
}

/// Reads `text` as a schedule file and returns the `FILE:LINE:COLUMN` error.
fn read_error(text: &str, options: ReadOptions) -> (usize, usize, String) {
    let path = Path::new("hand.csv");
    match tasks::schedule::parse_csv(text, path, &robot(), options) {
        Err(ScheduleError::Parse { path: p, line, column, what }) => {
            assert_eq!(p, path);
            (line, column, what)
        }
        other => panic!("expected a parse error, got {other:?}"),
    }
}

const HEADER: &str = "t,alpha1,alpha2,alpha3,alpha4,c1,c2,c3,c4,c5,c6,c7,c8";

#[test]
fn from_trajectory_resamples_and_ends_at_the_end_tick() {
    let robot = robot();
    // 0.025 s is not a whole number of ticks: the schedule holds the end until the next tick,
    // 0.03 s, so that every interval is one control period.
    let trajectory = Trajectory::new(vec![0.0, 0.025], vec![vec![0.0; 4], vec![0.1, -0.2, 0.0, 0.3]]).unwrap();
    let s = Schedule::from_trajectory(&robot, &trajectory, false, DEFAULT_PERIOD).unwrap();
    let times: Vec<String> = s.rows.iter().map(|r| r.t.to_string()).collect();
    assert_eq!(times, ["0", "0.01", "0.02", "0.03"]);
    assert_eq!(s.cable_names, names(&robot));
    assert!(!s.has_stage && !s.has_step);
    for r in &s.rows {
        assert_eq!(r.cables, cable_map::cable_lengths(&robot, &r.angles).unwrap());
        assert_eq!(r.stage, None);
    }
    assert_eq!(s.rows[3].angles, vec![0.1, -0.2, 0.0, 0.3]);
    // The stage coordinate goes to its own column.
    let t = Trajectory::new(vec![0.0, 1.0], vec![vec![0.0; 5], vec![0.0, 0.0, 0.0, 0.0, 12.5]]).unwrap();
    let s = Schedule::from_trajectory(&robot, &t, true, 0.5).unwrap();
    assert_eq!(s.rows.iter().map(|r| r.stage).collect::<Vec<_>>(), vec![Some(0.0), Some(6.25), Some(12.5)]);
    // Wrong dimension and a bad period are typed errors.
    assert!(matches!(
        Schedule::from_trajectory(&robot, &t, false, 0.5),
        Err(ScheduleError::Dimension { index: 0, expected: 4, got: 5 })
    ));
    assert!(matches!(Schedule::from_trajectory(&robot, &t, true, 0.0), Err(ScheduleError::Resample(_))));
}

#[test]
fn csv_round_trip_is_bit_exact() {
    let robot = robot();
    // Awkward numbers: not short in decimal, tiny, negative zero, large.
    let rows = vec![
        row(&robot, 0.0, Some("grasp"), [0.0, -0.0, 1e-300, 0.1 + 0.2], Some(-0.0)),
        // Times are ticks of the control period (the reader snaps to them).
        row(&robot, 0.33, Some("grasp"), [1.0 / 7.0, -0.3, 0.2, -1.2], Some(123.456_789_012_345_67)),
        row(&robot, 0.7, Some("insert"), [1.4835298641951802, -1.48, 5e-324, 2.0f64.sqrt() / 10.0], Some(1e-9)),
    ];
    let s = Schedule { cable_names: names(&robot), has_stage: true, has_step: true, rows };
    let dir = temp_dir("roundtrip");
    let path = dir.join("s.csv");
    s.write_csv(&path).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.starts_with("t,step,alpha1,alpha2,alpha3,alpha4,c1,c2,c3,c4,c5,c6,c7,c8,stage\n0,grasp,0,-0,"));
    let back = Schedule::read_csv(&path, &robot, ReadOptions { stage: Some(true), period: None }).unwrap();
    assert_eq!(back.motor_steps, None);
    assert_eq!(back.lines, vec![2, 3, 4]);
    let bits = |s: &Schedule| -> Vec<u64> {
        s.rows
            .iter()
            .flat_map(|r| {
                std::iter::once(r.t).chain(r.angles.iter().copied()).chain(r.cables.iter().copied()).chain(r.stage)
            })
            .map(f64::to_bits)
            .collect()
    };
    assert_eq!(bits(&back.schedule), bits(&s));
    assert_eq!(back.schedule, s);
    // Deterministic: writing again gives the same bytes; no temporary file is left behind.
    s.write_csv(&path).unwrap();
    assert_eq!(std::fs::read_to_string(&path).unwrap(), text);
    let left: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(left, vec![std::ffi::OsString::from("s.csv")]);
}

#[test]
fn write_refuses_what_would_not_read_back_and_leaves_no_file() {
    let robot = robot();
    let dir = temp_dir("refuse");
    let path = dir.join("bad.csv");
    let mut s = Schedule {
        cable_names: names(&robot),
        has_stage: false,
        has_step: true,
        rows: vec![row(&robot, 0.0, None, [0.0; 4], None)],
    };
    // A row without its phase where the schedule says it has a `step` column.
    assert!(matches!(s.write_csv(&path), Err(ScheduleError::BadRow { row: 0, .. })));
    s.rows[0].step = Some(Phase::GraspLift);
    s.rows[0].angles[1] = f64::NAN;
    assert!(matches!(s.write_csv(&path), Err(ScheduleError::NonFinite { row: 0, .. })));
    s.rows[0].angles[1] = 0.0;
    s.rows.push(row(&robot, 0.0, Some("grasp_lift"), [0.0; 4], None));
    assert!(matches!(s.write_csv(&path), Err(ScheduleError::BadRow { row: 1, .. })));
    assert!(!path.exists());
    assert!(std::fs::read_dir(&dir).unwrap().next().is_none(), "no temporary file left");
    // A directory that does not exist: an I/O error naming the file.
    let missing = dir.join("nope/s.csv");
    s.rows.pop();
    let e = s.write_csv(&missing).unwrap_err();
    assert!(matches!(e, ScheduleError::Io { .. }) && e.to_string().contains("nope/s.csv"), "{e}");
}

#[test]
fn a_hand_written_schedule_reads() {
    let text = format!("{HEADER}\r\n0,0,0,0,0,60,60,124,124,184,184,248,248\r\n0.5,0.1,0,0,0,1,2,3,4,5,6,7,8");
    let f = tasks::schedule::parse_csv(&text, Path::new("hand.csv"), &robot(), ReadOptions::default()).unwrap();
    assert_eq!(f.schedule.rows.len(), 2);
    assert_eq!(f.schedule.rows[1].cables[7], 8.0);
    assert!(!f.schedule.has_stage && !f.schedule.has_step);
}

#[test]
fn bad_csv_names_line_column_and_what_was_expected() {
    let any = ReadOptions::default();
    let ok_row = "0,0,0,0,0,1,1,1,1,1,1,1,1";
    // Too few angles: the robot has four sections.
    let (l, c, w) = read_error("t,alpha1,alpha2,alpha3,c1,c2,c3,c4,c5,c6,c7,c8\n", any);
    assert_eq!((l, c), (1, 24));
    assert!(w.contains("expected column `alpha4`") && w.contains("4 sections"), "{w}");
    // Cables out of order.
    let (l, c, w) = read_error("t,alpha1,alpha2,alpha3,alpha4,c2,c1,c3,c4,c5,c6,c7,c8\n", any);
    assert_eq!((l, c), (1, 31));
    assert!(w.contains("expected column `c1`") && w.contains("found `c2`"), "{w}");
    // An extra column.
    let (l, c, w) = read_error(&format!("{HEADER},extra\n"), any);
    assert_eq!((l, c), (1, HEADER.len() + 2));
    assert!(w.contains("unexpected column `extra`"), "{w}");
    // The scene has a stage; the file has none.
    let (l, _, w) = read_error(&format!("{HEADER}\n{ok_row}\n"), ReadOptions { stage: Some(true), period: None });
    assert_eq!(l, 1);
    assert!(w.contains("`stage`"), "{w}");
    // A non-number: line 3, the column of alpha2.
    let (l, c, w) = read_error(&format!("{HEADER}\n{ok_row}\n0.1,0,abc,0,0,1,1,1,1,1,1,1,1\n"), any);
    assert_eq!((l, c), (3, 7));
    assert!(w.contains("alpha2") && w.contains("`abc`"), "{w}");
    // Non-finite and padded numbers.
    let (l, c, _) = read_error(&format!("{HEADER}\n{ok_row}\n0.1,0,0,0,0,inf,1,1,1,1,1,1,1\n"), any);
    assert_eq!((l, c), (3, 13));
    let (l, c, w) = read_error(&format!("{HEADER}\n{ok_row}\n0.1, 0,0,0,0,1,1,1,1,1,1,1,1\n"), any);
    assert_eq!((l, c), (3, 5));
    assert!(w.contains("no spaces"), "{w}");
    // Time going back.
    let (l, c, w) =
        read_error(&format!("{HEADER}\n{ok_row}\n0.5,0,0,0,0,1,1,1,1,1,1,1,1\n0.4,0,0,0,0,1,1,1,1,1,1,1,1\n"), any);
    assert_eq!((l, c), (4, 1));
    assert!(w.contains("strictly increase"), "{w}");
    // Not starting at 0.
    let (l, _, w) = read_error(&format!("{HEADER}\n0.1,0,0,0,0,1,1,1,1,1,1,1,1\n"), any);
    assert_eq!(l, 2);
    assert!(w.contains("expected 0"), "{w}");
    // Short and long rows, an empty line, no rows, an empty file.
    let (l, c, _) = read_error(&format!("{HEADER}\n0,0,0\n"), any);
    assert_eq!((l, c), (2, 6));
    let (l, c, _) = read_error(&format!("{HEADER}\n{ok_row},9\n"), any);
    assert_eq!((l, c), (2, ok_row.len() + 2));
    let (l, _, w) = read_error(&format!("{HEADER}\n{ok_row}\n\n"), any);
    assert_eq!(l, 3);
    assert!(w.contains("empty line"), "{w}");
    assert_eq!(read_error(&format!("{HEADER}\n"), any).0, 2);
    assert_eq!(read_error("", any).0, 1);
    // The error displays as FILE:LINE:COLUMN: what.
    let e = tasks::schedule::parse_csv("x\n", Path::new("hand.csv"), &robot(), any).unwrap_err();
    assert!(e.to_string().starts_with("hand.csv:1:1: expected column `t`"), "{e}");
}

#[test]
fn motor_steps_by_hand() {
    let robot = robot();
    // α1 = 0.3 rad, the rest straight. Cable c1 (θ = 0, r = 15, on section 1, φ = 0):
    // δ = 15, chord length 2 (S/α − δ) sin(α/2) + d = 2 (50/0.3 − 15) sin(0.15) + 10; straight
    // 60 mm. Spool 6 mm, 3200 steps per revolution.
    let alpha: f64 = 0.3;
    let l1 = 2.0 * (50.0 / alpha - 15.0) * (alpha / 2.0).sin() + 10.0;
    let expected_c1 = ((l1 - 60.0) / (2.0 * std::f64::consts::PI * 6.0) * 3200.0).round() as i64;
    // l1 − 60 = 303.33 · 0.14944 − 50 ≈ −4.67 mm → −4.67 / 37.70 · 3200 ≈ −396 steps: shorter
    // is negative (reeled in).
    assert_eq!(expected_c1, -396);
    // Cable c3 (θ = 90°, section 2) passes section 1 on its neutral plane: δ = 0, chord
    // 2 (S/α) sin(α/2), slightly shorter than S.
    let l3 = 2.0 * (50.0 / alpha) * (alpha / 2.0).sin() + 10.0 + 64.0;
    let expected_c3 = ((l3 - 124.0) / (2.0 * std::f64::consts::PI * 6.0) * 3200.0).round() as i64;

    let s = Schedule {
        cable_names: names(&robot),
        has_stage: false,
        has_step: false,
        rows: vec![row(&robot, 0.0, None, [0.0; 4], None), row(&robot, 1.0, None, [alpha, 0.0, 0.0, 0.0], None)],
    };
    let motor = MotorSteps::from_robot(&robot).unwrap();
    let options = WriteOptions { motor_steps: Some(motor.clone()), ..WriteOptions::default() };
    let text = s.to_csv(&options).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert!(lines[0].ends_with(",c8,c1_steps,c2_steps,c3_steps,c4_steps,c5_steps,c6_steps,c7_steps,c8_steps"));
    assert!(lines[1].ends_with(",0,0,0,0,0,0,0,0"), "{}", lines[1]);
    let cells: Vec<&str> = lines[2].split(',').collect();
    assert_eq!(cells[13], expected_c1.to_string());
    assert_eq!(cells[15], expected_c3.to_string());
    assert_eq!(motor.steps(0, l1), expected_c1);
    // c2 (θ = 180°) lengthens: positive steps, paid out.
    assert!(cells[14].parse::<i64>().unwrap() > 0);

    // Read back: the step columns come out as integers.
    let dir = temp_dir("steps");
    let path = dir.join("steps.csv");
    s.write_csv_with(&path, &options).unwrap();
    let back = Schedule::read_csv(&path, &robot, ReadOptions { stage: Some(false), period: None }).unwrap();
    let steps = back.motor_steps.unwrap();
    assert_eq!(steps[1][0], expected_c1);
    assert_eq!(back.schedule, s);
}

#[test]
fn json_form_matches_the_csv_columns() {
    let robot = robot();
    let s = Schedule {
        cable_names: names(&robot),
        has_stage: true,
        has_step: true,
        rows: vec![
            row(&robot, 0.0, Some("park"), [0.0; 4], Some(5.0)),
            row(&robot, 0.01, Some("park"), [0.01, 0.0, 0.0, 0.0], Some(5.0)),
        ],
    };
    let v = s.to_json(&WriteOptions::default()).unwrap();
    assert_eq!(v["schema_version"], tasks::SCHEMA_VERSION);
    let columns: Vec<&str> = v["columns"].as_array().unwrap().iter().map(|c| c.as_str().unwrap()).collect();
    assert_eq!(columns, s.columns(false).iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(columns[..3], ["t", "step", "alpha1"]);
    assert_eq!(*columns.last().unwrap(), "stage");
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 2);
    assert_eq!(rows[1].as_array().unwrap().len(), columns.len());
    assert_eq!(rows[1][1], "park");
    assert_eq!(rows[1][2].as_f64().unwrap().to_bits(), 0.01f64.to_bits());
    assert_eq!(rows[1][6].as_f64().unwrap().to_bits(), s.rows[1].cables[0].to_bits());
    let dir = temp_dir("json");
    let path = dir.join("s.json");
    s.write_json(&path, &WriteOptions::default()).unwrap();
    let back: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(back, v);
}

/// Three rows at 0, 0.01 s and 0.02 s, the middle one's time written as `middle`.
fn three_rows(middle: &str) -> String {
    let rest = "0,0,0,0,1,1,1,1,1,1,1,1";
    format!("{HEADER}\n0,{rest}\n{middle},{rest}\n0.02,{rest}\n")
}

#[test]
fn a_time_within_half_a_tick_is_read_as_the_tick_and_farther_is_refused_at_its_cell() {
    let robot = robot();
    let path = Path::new("hand.csv");
    let any = ReadOptions::default();
    // 0.4 of a 0.01 s tick early and late: read as tick 1, its exact time 0.01 s.
    for middle in ["0.006", "0.014"] {
        let file = tasks::schedule::parse_csv(&three_rows(middle), path, &robot, any).unwrap();
        let times: Vec<String> = file.schedule.rows.iter().map(|r| r.t.to_string()).collect();
        assert_eq!(times, ["0", "0.01", "0.02"], "{middle}");
    }
    // 0.6 of a tick early: tick 0, the previous row's; refused at line 3, column 1 (its `t`).
    let (l, c, w) = read_error(&three_rows("0.004"), any);
    assert_eq!((l, c), (3, 1), "{w}");
    assert!(w.contains("strictly increase"), "{w}");
    // 0.6 of a tick late: tick 2, the next row's; that row (line 4) is not after it.
    let (l, c, w) = read_error(&three_rows("0.016"), any);
    assert_eq!((l, c), (4, 1), "{w}");
    let e = tasks::schedule::parse_csv(&three_rows("0.016"), path, &robot, any).unwrap_err();
    assert!(e.to_string().starts_with("hand.csv:4:1: "), "{e}");
    // A coarser period given to the reader: 0.14 s is tick 1 of 0.1 s.
    let coarse = ReadOptions { period: planner::timing::ControlPeriod::from_nanos(100_000_000), ..any };
    let text = format!("{HEADER}\n0,0,0,0,0,1,1,1,1,1,1,1,1\n0.14,0,0,0,0,1,1,1,1,1,1,1,1\n");
    let file = tasks::schedule::parse_csv(&text, path, &robot, coarse).unwrap();
    assert_eq!(file.schedule.rows[1].t.to_string(), "0.1");
}
