//! `swabplan replan`: the answers of `Planner::replan` through the command line, on the clinic
//! schedule (planned once through the library): the head where it was (`continue`, no file even
//! with `--out`), the head 60 mm nearer before the insertion (`replanned`, the new plan's first
//! row the schedule's at T), a measured head file's own uncertainty in the widening (worked by
//! hand), the default uncertainty inside the mouth (status 3, every refusal), and bad input
//! (status 2: a time outside the schedule, a pose that is not six numbers, another anatomy); a
//! changed mouth opening is taken.

mod support;

use std::path::PathBuf;
use std::sync::OnceLock;

use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use support::{json, swabplan, temp_dir};
use tasks::schedule::{ReadOptions, Schedule};
use tasks::sequencer::SequenceOptions;
use tasks::Planner;

struct Planned {
    schedule: PathBuf,
    world_from_head: Isometry3<f64>,
    /// 1.05 s into `insert`, on the free motion toward the mouth, 0.5 s before it would come
    /// within the margin of a face 60 mm nearer (`tasks/tests/replan_decide.rs`), on a row.
    nearer_at: String,
}

fn planned() -> &'static Planned {
    static P: OnceLock<Planned> = OnceLock::new();
    P.get_or_init(|| {
        let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes/clinic.yaml");
        let planner = Planner::load(&path).expect("scene");
        let p = planner.plan(&SequenceOptions::default()).expect("planned");
        let dir = temp_dir("cli-replan-plan");
        let schedule = dir.join("schedule.csv");
        p.schedule.write_csv(&schedule).expect("written");
        let insert = p.step_interval(2).expect("insert");
        let nearer_at = format!("{:.2}", insert.0 + 1.05);
        Planned { schedule, world_from_head: *planner.head_pose(), nearer_at }
    })
}

/// `world_from_head` as `--head-pose`'s six numbers.
fn pose_arg(p: &Isometry3<f64>) -> String {
    let (r, pch, y) = p.rotation.euler_angles();
    let t = p.translation.vector;
    format!("{},{},{},{},{},{}", t.x, t.y, t.z, r.to_degrees(), pch.to_degrees(), y.to_degrees())
}

fn replan(at: &str, extra: &[&str]) -> std::process::Output {
    let p = planned();
    let schedule = p.schedule.to_str().expect("utf-8");
    let mut args = vec!["replan", "scenes/clinic.yaml", schedule, "--at", at];
    args.extend_from_slice(extra);
    swabplan(&args)
}

#[test]
fn the_head_where_it_was_continues_and_writes_nothing() {
    let dir = temp_dir("cli-replan-continue");
    let out = dir.join("new.csv");
    let pose = pose_arg(&planned().world_from_head);
    let o = replan("8", &["--head-pose", &pose, "--out", out.to_str().expect("utf-8")]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = json(&o);
    assert_eq!(v["schema_version"], tasks::SCHEMA_VERSION);
    assert_eq!(v["decision"], "continue", "{v}");
    assert_eq!((v["t"].as_f64(), v["certified_until"].as_f64()), (Some(8.0), Some(8.5)));
    assert!(v["out"].is_null() && v["rows"] == 0 && !out.exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_head_come_nearer_before_the_insertion_is_replanned_from_the_state_at_t() {
    let dir = temp_dir("cli-replan-replanned");
    let out = dir.join("new.csv");
    let pose = pose_arg(&(planned().world_from_head * Translation3::new(60.0, 0.0, 0.0)));
    let at_text = &planned().nearer_at;
    let at: f64 = at_text.parse().expect("a time");
    let o = replan(at_text, &["--head-pose", &pose, "--out", out.to_str().expect("utf-8")]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = json(&o);
    assert_eq!(v["decision"], "replanned", "{v}");
    assert_eq!(v["refused"][0]["decision"], "continue");
    assert!(v["certified_until"].as_f64().is_some_and(|c| c >= at + 0.5 - 1e-9), "{v}");
    let robot = kinematics::load_robot(&PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes/robots/cruciform.yaml"))
        .expect("robot");
    let read = |p: &std::path::Path| {
        Schedule::read_csv(p, &robot, ReadOptions { stage: Some(true), period: None }).expect("csv").schedule
    };
    let new = read(&out);
    let old = read(&planned().schedule);
    assert_eq!(new.rows.len(), v["rows"].as_u64().expect("rows") as usize);
    let row = old.rows.iter().find(|r| (r.t - at).abs() < 1e-9).expect("a row at the time");
    assert_eq!((new.rows[0].t, &new.rows[0].angles, new.rows[0].stage), (0.0, &row.angles, row.stage));
    let _ = std::fs::remove_dir_all(&dir);
}

/// Writes a measured head file: the clinic head's pose, then `rest`.
fn write_head(path: &std::path::Path, rest: &str) {
    let pose = "pose:\n  position: [700, 0, 1200]\n  rpy_deg: [0, 0, 180]\npitch_deg: 10\n";
    std::fs::write(path, format!("{pose}{rest}")).expect("head file");
}

#[test]
fn a_measured_heads_uncertainty_is_the_reports() {
    let dir = temp_dir("cli-replan-head");
    // The clinic's head, measured with its own uncertainty: the widening is
    // 0.5 + 98 mm · 0° + 30 mm/s · (2/30 + 0.010) s = 2.80 mm (the corridor's length does not
    // count).
    let head = dir.join("head.yaml");
    write_head(
        &head,
        "mouth: { height: 45 }\n\
         uncertainty: { position_mm: 0.5, angle_deg: 0 }\n",
    );
    let o = replan("8", &["--head", head.to_str().expect("utf-8")]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = json(&o);
    assert_eq!(v["decision"], "continue");
    assert!((v["widening_mm"].as_f64().expect("widening") - (0.5 + 30.0 * (2.0 / 30.0 + 0.010))).abs() < 1e-9, "{v}");
    // A mouth closed to 30 mm at 8 s (the swab in the corridor): the report changes the
    // opening, which is taken: the plan is still proven (the closed mouth keeps its margin
    // there), and not re-anchored whatever the decision.
    write_head(
        &head,
        "mouth: { height: 30 }\n\
         uncertainty: { position_mm: 0, angle_deg: 0 }\n",
    );
    let o = replan("8", &["--head", head.to_str().expect("utf-8"), "--head-speed-mm-s", "0"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(json(&o)["decision"], "continue");
    // Closed to 10 mm: the tongue is where the swab is, nothing is proven (status 3).
    write_head(
        &head,
        "mouth: { height: 10 }\n\
         uncertainty: { position_mm: 0, angle_deg: 0 }\n",
    );
    let o = replan("16", &["--head", head.to_str().expect("utf-8"), "--head-speed-mm-s", "0"]);
    assert_eq!(o.status.code(), Some(3), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(json(&o)["kind"], "no_retreat");
    // Another oral depth: not what a report can change, refused.
    write_head(
        &head,
        "mouth: { height: 30 }\n\
         oral_depth: 84\n",
    );
    let o = replan("8", &["--head", head.to_str().expect("utf-8")]);
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("more than the mouth's opening"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_default_uncertainty_inside_the_mouth_is_status_3_with_every_refusal() {
    let turned = planned().world_from_head
        * Isometry3::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_euler_angles(0.0, 0.0, 5f64.to_radians()),
        );
    let o = replan("16", &["--head-pose", &pose_arg(&turned)]);
    assert_eq!(o.status.code(), Some(3), "{}", String::from_utf8_lossy(&o.stderr));
    let v = json(&o);
    assert_eq!(
        (v["schema_version"].clone(), v["success"].clone(), v["kind"].clone()),
        (tasks::SCHEMA_VERSION.into(), false.into(), "no_retreat".into())
    );
    let reason = v["reason"].as_str().expect("reason");
    for d in ["not continue", "not replanned", "not reanchored", "not retreat_and_retry", "not abort"] {
        assert!(reason.contains(d), "{reason}");
    }
}

#[test]
fn bad_input_is_status_2() {
    let pose = pose_arg(&planned().world_from_head);
    for (at, pose) in
        [("999", pose.as_str()), ("-3", pose.as_str()), ("8", "1,2,3"), ("8", "1,2,3,4,5,x"), ("8", "1,2,3,4,5,inf")]
    {
        let o = replan(at, &["--head-pose", pose]);
        assert_eq!(o.status.code(), Some(2), "{at} {pose}: {}", String::from_utf8_lossy(&o.stderr));
    }
    // Neither --head nor --head-pose.
    assert_eq!(replan("8", &[]).status.code(), Some(2));
}
