//! The trajectory validator on schedules made by hand, with cable lengths from the paper's chord
//! formula (not the cable map), against a free scene and one with a thin plate.

use std::cell::Cell;
use std::path::PathBuf;

use planner::collision::{AllowedContact, AllowedContacts, PartId, SceneCollision};
use planner::scene::StepKind;
use planner::scene::{load_scene, Scene};
use tasks::schedule::{Schedule, ScheduleRow};
use tasks::sequencer::Phase;
use tasks::validate::{validate, validate_with, ValidateOptions, ViolationKind};

/// The phase of the hand-made schedule's rows in the hook test.
const THROUGH: Phase = Phase::Step(StepKind::Move);

/// A scene with the robot standing straight up at the origin, the head, holder and tube far
/// away, and `obstacles` (YAML list items, may be empty).
fn scene(name: &str, obstacles: &str) -> Scene {
    scene_with(name, "", obstacles)
}

/// [`scene`] with more top-level YAML (`extra`, whole lines).
fn scene_with(name: &str, extra: &str, obstacles: &str) -> Scene {
    let dir = std::env::temp_dir().join(format!("swabplan-validate-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let robot = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenes/robots/cruciform.yaml");
    let mut text = format!(
        "robot: {}\nbase: {{ position: [0, 0, 0] }}\nhead: {{ pose: {{ position: [3000, 0, 0] }} }}\n\
         holder: {{ pose: {{ position: [-3000, 0, 0] }}, size: [40, 40, 70], hole_radius: 4, hole_depth: 35 }}\n\
         tube: {{ pose: {{ position: [0, 3000, 0] }}, inner_radius: 7, outer_radius: 8, height: 100, medium_height: 20, rack: {{ size: [60, 60, 50] }} }}\n",
        robot.display()
    );
    text.push_str(extra);
    if !obstacles.is_empty() {
        text.push_str(&format!("obstacles:\n{obstacles}"));
    }
    // One file per call: tests run in parallel and several build the same scene.
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let file = dir.join(format!("{name}-{n}.yaml"));
    std::fs::write(&file, text).unwrap();
    load_scene(&file).unwrap()
}

/// A horizontal 1 mm plate across the top of the straight robot (z = 240), 20 mm wide in x:
/// clear of the robot bent to |α1| = 0.6 rad (tip near x = ±126, z = 210), in the way of the
/// straight robot between.
const PLATE: &str = "  - { name: plate, pose: { position: [0, 0, 240] }, shape: { box: { size: [20, 200, 1] } } }\n";

/// The paper's chord model, one span per sheet: a cable at offset δ over a sheet of arc length
/// S bent by α spans 2 (S/α − δ) sin(α/2), plus the connector d.
fn chord(s: f64, d: f64, delta: f64, alpha: f64) -> f64 {
    if alpha == 0.0 {
        s + d
    } else {
        2.0 * (s / alpha - delta) * (alpha / 2.0).sin() + d
    }
}

/// Every cable length of the cruciform robot at `angles`, by the chord formula: sections
/// (S, d, φ) = (50, 10, 0°), (50, 14, 90°), (50, 10, 0°), (50, 14, 90°); cables (θ, r = 15,
/// last section) c1 0° 1, c2 180° 1, c3 90° 2, c4 270° 2, c5 45° 3, c6 225° 3, c7 135° 4,
/// c8 315° 4; δ = r cos(θ − φ).
fn lengths(angles: &[f64; 4]) -> Vec<f64> {
    let sections = [(50.0, 10.0, 0.0f64), (50.0, 14.0, 90.0), (50.0, 10.0, 0.0), (50.0, 14.0, 90.0)];
    let cables = [(0.0f64, 1), (180.0, 1), (90.0, 2), (270.0, 2), (45.0, 3), (225.0, 3), (135.0, 4), (315.0, 4)];
    cables
        .iter()
        .map(|&(theta, last)| {
            (0..last)
                .map(|j| {
                    let (s, d, phi) = sections[j];
                    chord(s, d, 15.0 * (theta - phi).to_radians().cos(), angles[j])
                })
                .sum()
        })
        .collect()
}

fn row(t: f64, angles: [f64; 4]) -> ScheduleRow {
    ScheduleRow { t, step: None, angles: angles.to_vec(), cables: lengths(&angles), stage: None }
}

fn schedule(rows: Vec<ScheduleRow>) -> Schedule {
    let cable_names = (1..=8).map(|i| format!("c{i}")).collect();
    Schedule { cable_names, has_stage: false, has_step: false, rows }
}

/// α1 from `from` to `to` over `duration` s with a smoothstep (at rest at both ends), rows every
/// 10 ms.
fn smooth_move(from: f64, to: f64, duration: f64) -> Schedule {
    let n = (duration / 0.01).round() as usize;
    let rows = (0..=n)
        .map(|k| {
            let t = if k == n { duration } else { k as f64 * 0.01 };
            let u = t / duration;
            row(t, [from + (to - from) * u * u * (3.0 - 2.0 * u), 0.0, 0.0, 0.0])
        })
        .collect();
    schedule(rows)
}

#[test]
fn a_slow_hand_made_move_validates() {
    let scene = scene("free", "");
    let s = smooth_move(0.0, 0.2, 5.0);
    let report = validate(&scene, &s, &ValidateOptions::default()).unwrap();
    assert!(report.valid, "{:?}", report.violations);
    let sum = &report.summary;
    assert_eq!(sum.rows, 501);
    assert_eq!(sum.duration, 5.0);
    assert_eq!(sum.motions_checked, 500);
    assert!(sum.max_cable_length_error < 1e-9, "{}", sum.max_cable_length_error);
    // Peak speed: ≈ 15.4 mm/rad (δ plus the chord's own shortening at 0.1 rad) · 0.2 rad · 1.5
    // / 5 s ≈ 0.92 mm/s, on c1 or c2, at mid-move; limit 30 mm/s.
    let peak = sum.peak_cable_speed.as_ref().unwrap();
    assert!(["c1", "c2"].contains(&peak.what.as_str()) && (peak.value - 0.92).abs() < 0.01, "{peak:?}");
    assert!((peak.t - 2.5).abs() < 0.1, "{peak:?}");
    assert_eq!(peak.limit, 30.0);
    let min = sum.min_clearance.as_ref().unwrap();
    assert!(min.mm > sum.margin, "{min:?}");
    // The swab held changes nothing here but is accepted.
    let held = validate(&scene, &s, &ValidateOptions { attached: true, ..ValidateOptions::default() }).unwrap();
    assert!(held.valid, "{:?}", held.violations);
}

#[test]
fn a_too_fast_move_is_reported_with_the_cable_and_the_time() {
    let scene = scene("free", "");
    // 0.2 rad in 0.1 s: c1 and c2 move up to ≈ 15 · 0.2 · 1.5 / 0.1 = 45 mm/s, over 30 mm/s.
    let s = smooth_move(0.0, 0.2, 0.1);
    let report = validate(&scene, &s, &ValidateOptions::default()).unwrap();
    assert!(!report.valid);
    let fast: Vec<_> =
        report.violations.iter().filter(|v| v.kind == ViolationKind::CableSpeed && v.what == "c1").collect();
    assert!(!fast.is_empty());
    // The fastest interval is in the middle of the move.
    for v in &fast {
        assert!(v.t > 0.01 && v.t < 0.08, "{v:?}");
        assert!((v.t_end.unwrap() - v.t - 0.01).abs() < 1e-12, "{v:?}");
        assert!(v.value.unwrap() > 30.0 && v.limit == Some(30.0));
    }
    assert!(report.violations.iter().any(|v| v.kind == ViolationKind::CableSpeed && v.what == "c2"));
    // Every violating interval is listed, not just the first.
    assert!(fast.len() > 3, "{}", fast.len());
    // The acceleration, too: 15 · 0.2 · 6 / 0.01 = 1800 mm/s² at the ends, limit 150.
    assert!(report.violations.iter().any(|v| v.kind == ViolationKind::CableAccel && v.what == "c1"));
    assert!(report.summary.peak_cable_speed.as_ref().unwrap().ratio > 1.0);
}

#[test]
fn starting_or_stopping_on_the_move_is_not_at_rest() {
    let scene = scene("free", "");
    // Constant speed 0.2 rad/s: c1 at 3 mm/s from the first row, so the start from rest needs
    // 3 / 0.01 = 300 mm/s², over 150.
    let rows = (0..=100).map(|k| row(k as f64 * 0.01, [0.002 * k as f64, 0.0, 0.0, 0.0])).collect();
    let report = validate(&scene, &schedule(rows), &ValidateOptions::default()).unwrap();
    let at_rest: Vec<_> = report.violations.iter().filter(|v| v.kind == ViolationKind::NotAtRest).collect();
    assert!(at_rest.iter().any(|v| v.t == 0.0 && v.what == "c1"), "{at_rest:?}");
    assert!(at_rest.iter().any(|v| v.t == 1.0 && v.what == "c1"), "{at_rest:?}");
    let v = at_rest.iter().find(|v| v.t == 0.0 && v.what == "c1").unwrap();
    assert!((v.value.unwrap() - 300.0).abs() < 1.0 && v.limit == Some(150.0), "{v:?}");
    // No interior acceleration: the speed is constant.
    assert!(!report.violations.iter().any(|v| v.kind == ViolationKind::CableAccel));
}

#[test]
fn a_wrong_cable_length_is_reported() {
    let scene = scene("free", "");
    let mut s = smooth_move(0.0, 0.2, 5.0);
    // 1e-4 mm: far over the 1e-6 mm tolerance, far under what the rate limits would notice.
    s.rows[250].cables[2] += 1e-4;
    let report = validate(&scene, &s, &ValidateOptions::default()).unwrap();
    assert_eq!(report.violations.len(), 1, "{:?}", report.violations);
    let v = &report.violations[0];
    assert_eq!((v.kind, v.what.as_str(), v.t), (ViolationKind::CableLength, "c3", 2.5));
    assert!((v.value.unwrap() - 1e-4).abs() < 1e-9 && v.limit == Some(1e-6));
}

#[test]
fn wrong_lengths_on_nearby_rows_are_one_violation_per_run_and_a_missing_row_a_gap() {
    let scene = scene("free", "");
    let mut s = smooth_move(0.0, 0.2, 5.0);
    // c3 wrong on rows 100..=102 (the worst on 101) and 104 (one passing row between, a
    // flicker: the same run, 4 failing rows), and on row 115 alone (10 passing rows after 104,
    // still the run) and on row 127 (11 after 115: a run of its own).
    for (k, e) in [(100, 1e-4), (101, 3e-4), (102, 2e-4), (104, 1e-4), (115, 1e-4), (127, 1e-4)] {
        s.rows[k].cables[2] += e;
    }
    let report = validate(&scene, &s, &ValidateOptions::default()).unwrap();
    let runs: Vec<_> = report.violations.iter().map(|v| (v.kind, v.what.as_str(), v.t, v.t_end, v.rows)).collect();
    assert_eq!(
        runs,
        [
            (ViolationKind::CableLength, "c3", s.rows[100].t, Some(s.rows[115].t), Some(5)),
            (ViolationKind::CableLength, "c3", s.rows[127].t, None, None)
        ]
    );
    assert!((report.violations[0].value.unwrap() - 3e-4).abs() < 1e-9);
    // Row 200 (2.0 s) taken out: the interval 1.99 .. 2.01 s is two periods.
    let mut s = smooth_move(0.0, 0.2, 5.0);
    s.rows.remove(200);
    let report = validate(&scene, &s, &ValidateOptions::default()).unwrap();
    assert!(report.valid, "without a period the intervals are free: {:?}", report.violations);
    let options = ValidateOptions { period: Some(0.01), ..ValidateOptions::default() };
    let report = validate(&scene, &s, &options).unwrap();
    // (The rows' times are k · 0.01 in floating point: 201 · 0.01 is 2.0100000000000002.)
    let gaps: Vec<_> = report.violations.iter().map(|v| (v.kind, v.t, v.t_end)).collect();
    assert_eq!(gaps, [(ViolationKind::Gap, 199.0 * 0.01, Some(201.0 * 0.01))], "{:?}", report.violations);
    assert!((report.violations[0].value.unwrap() - 0.02).abs() < 1e-12);
}

#[test]
fn angles_beyond_the_limit_are_reported_per_section() {
    let scene = scene("free", "");
    let rows = vec![row(0.0, [0.0; 4]), row(100.0, [0.0, 1.6, 0.0, -1.7])];
    let report = validate(&scene, &schedule(rows), &ValidateOptions::default()).unwrap();
    let angles: Vec<_> = report
        .violations
        .iter()
        .filter(|v| v.kind == ViolationKind::AngleLimit)
        .map(|v| (v.t, v.what.as_str()))
        .collect();
    assert_eq!(angles, vec![(100.0, "alpha2"), (100.0, "alpha4")]);
    // The row cannot be checked for clearance, and says so.
    assert!(report.violations.iter().any(|v| v.kind == ViolationKind::ClearanceUnchecked && v.t == 100.0));
}

#[test]
fn a_plate_between_two_rows_far_apart_is_caught_by_the_certified_check() {
    let scene = scene("plate", PLATE);
    // Two rows: both ends clear of the plate, the straight robot between them is not.
    let s = schedule(vec![row(0.0, [-0.6, 0.0, 0.0, 0.0]), row(20.0, [0.6, 0.0, 0.0, 0.0])]);
    let report = validate(&scene, &s, &ValidateOptions::default()).unwrap();
    assert!(!report.valid);
    let hits: Vec<_> = report
        .violations
        .iter()
        .filter(|v| v.kind == ViolationKind::Collision || v.kind == ViolationKind::Margin)
        .collect();
    assert_eq!(hits.len(), 1, "{:?}", report.violations);
    let v = hits[0];
    assert!(v.t > 0.0 && v.t < 20.0 && v.t_end == Some(20.0), "{v:?}");
    assert_eq!(v.pair.as_ref().unwrap()[1], "plate");
    // Only the clearance is wrong.
    assert!(report.violations.iter().all(|v| matches!(v.kind, ViolationKind::Collision | ViolationKind::Margin)));
    assert!(report.summary.min_clearance.as_ref().unwrap().mm < report.summary.margin);
}

#[test]
fn per_step_hooks_choose_the_allowed_contacts_and_the_swab() {
    let scene = scene("plate", PLATE);
    let collision = SceneCollision::new(&scene).unwrap();
    let mut s = schedule(vec![row(0.0, [-0.6, 0.0, 0.0, 0.0]), row(20.0, [0.6, 0.0, 0.0, 0.0])]);
    s.has_step = true;
    for r in &mut s.rows {
        r.step = Some(THROUGH);
    }
    // Every robot part may press 50 mm into the plate during phase `move` (the rows' phase).
    let dof = scene.robot.dof();
    let model = &collision.model;
    let through: AllowedContacts = model
        .allowed_contacts(
            scene.margin,
            (0..PartId::count(dof))
                .filter_map(|i| PartId::from_index(i, dof))
                .filter(|p| !p.is_swab())
                .map(|p| AllowedContact::new(p, "plate", 50.0))
                .collect(),
        )
        .unwrap();
    let asked = Cell::new(0);
    let allowed = |step: Phase| {
        asked.set(asked.get() + 1);
        assert_eq!(step, THROUGH);
        through.clone()
    };
    let attached_asked = Cell::new(0);
    let attached = |_: Phase| {
        attached_asked.set(attached_asked.get() + 1);
        tasks::steps::Holding::Nothing
    };
    let options = ValidateOptions {
        allowed_by_step: Some(&allowed),
        attached_by_step: Some(&attached),
        ..ValidateOptions::default()
    };
    let report = validate_with(&scene, &collision, &s, &options).unwrap();
    assert!(report.valid, "{:?}", report.violations);
    assert!(asked.get() >= 1 && attached_asked.get() >= 1);
    // Without the hook the same schedule collides.
    let report = validate_with(&scene, &collision, &s, &ValidateOptions::default()).unwrap();
    assert!(!report.valid);
}

#[test]
fn stage_travel_and_speed_are_checked() {
    let scene =
        scene_with("stage", "stage: { direction: [0, 0, 1], travel: [0, 100], max_speed: 20, max_accel: 50 }\n", "");
    let collision = SceneCollision::new(&scene).unwrap();
    // The stage moves 0 → 120 mm in 1 s: 120 mm/s over 20, and past the 100 mm travel.
    let rows: Vec<ScheduleRow> =
        (0..=10).map(|k| ScheduleRow { stage: Some(12.0 * k as f64), ..row(k as f64 * 0.1, [0.0; 4]) }).collect();
    let mut s = schedule(rows);
    s.has_stage = true;
    let report = validate_with(&scene, &collision, &s, &ValidateOptions::default()).unwrap();
    let kinds = |k: ViolationKind| report.violations.iter().filter(|v| v.kind == k).count();
    // Rows 0.9 s (108 mm) and 1.0 s (120 mm) are past the travel: one violation for the run,
    // the worst value.
    assert_eq!(kinds(ViolationKind::StageTravel), 1, "{:?}", report.violations);
    assert_eq!(kinds(ViolationKind::StageSpeed), 10);
    assert!(report.violations.iter().any(|v| v.kind == ViolationKind::NotAtRest && v.what == "stage"));
    let travel = report.violations.iter().find(|v| v.kind == ViolationKind::StageTravel).unwrap();
    assert_eq!((travel.t, travel.t_end, travel.value, travel.limit), (0.9, Some(1.0), Some(120.0), Some(100.0)));
    assert_eq!(report.summary.peak_stage_speed.as_ref().unwrap().limit, 20.0);
    // A schedule without the stage column does not fit this scene.
    s.has_stage = false;
    s.rows.iter_mut().for_each(|r| r.stage = None);
    assert!(validate_with(&scene, &collision, &s, &ValidateOptions::default()).is_err());
}

/// A 2 mm ball on the straight robot's held swab, `from_tool` mm along it from the tool (the
/// swab's frame: z from the handle end at the tool, 0, to the tip end, `length`).
fn ball_on_the_swab(name: &str, from_tool: impl Fn(&planner::scene::SwabGeometry) -> f64) -> Scene {
    let free = scene(&format!("{name}-free"), "");
    let tool = kinematics::forward::base_from_tool(&free.robot, &[0.0; 4]).expect("the robot has a tool");
    let at =
        free.world_from_base * tool * free.swab.tool_from_swab * nalgebra::Point3::new(0.0, 0.0, from_tool(&free.swab));
    let ball = format!(
        "  - {{ name: ball, pose: {{ position: [{}, {}, {}] }}, shape: {{ sphere: {{ radius: 2 }} }} }}\n",
        at.x, at.y, at.z
    );
    scene(name, &ball)
}

#[test]
fn the_handle_part_after_the_break_is_checked_as_itself() {
    // Pins session 1's gap: the validator knew only the whole swab, so rows where just the
    // handle part is held (after the break) were checked with nothing in the tool.
    let still = |step: Phase| {
        let mut s = schedule(vec![row(0.0, [0.0; 4]), row(1.0, [0.0; 4])]);
        s.has_step = true;
        for r in &mut s.rows {
            r.step = Some(step);
        }
        s
    };
    let valid = |scene: &Scene, holding: tasks::steps::Holding| {
        let hook = move |_: Phase| holding;
        let options = ValidateOptions { attached_by_step: Some(&hook), ..ValidateOptions::default() };
        validate(scene, &still(Phase::Handle(StepKind::Release)), &options).unwrap().valid
    };
    use tasks::steps::Holding::{Handle, Nothing, Swab};
    // Halfway along the handle (tool to break point): the handle part and the whole swab hit it.
    let on_handle = ball_on_the_swab("ball-handle", |s| 0.5 * (s.length - s.break_point));
    assert!(valid(&on_handle, Nothing));
    assert!(!valid(&on_handle, Handle));
    assert!(!valid(&on_handle, Swab));
    // Halfway along the tip part (break point to tip): only the whole swab reaches it.
    let on_tip_part = ball_on_the_swab("ball-tip-part", |s| s.length - 0.5 * s.break_point);
    assert!(valid(&on_tip_part, Handle));
    assert!(!valid(&on_tip_part, Swab));
}
