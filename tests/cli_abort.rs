//! `swabplan abort`: the retreat from inside `sample` (back to the corridor, out along it, to
//! park, every motion certified), from inside `tube` (up the tube's axis), and a time outside
//! the schedule (exit 2); from motion: the stop along the schedule's path first, the retreat's
//! schedule continuing the procedure's (checked by the validator's `--continues`, which refuses a
//! velocity jump). The clinic procedure is planned once through the sequencer.

mod support;

use support::{first_step_cell, swabplan};

use std::path::PathBuf;

use std::sync::OnceLock;

use planner::collision::{MotionOptions, SceneCollision};
use planner::scene::Scene;
use tasks::abort::{Retreat, StopBy, RETREAT_PARK};
use tasks::schedule::{ReadOptions, Schedule};
use tasks::sequencer::{Phase, Procedure, SequenceOptions};
use tasks::steps::{Context, Holding};
use tasks::validate::{validate_with, Continues, ValidateOptions, ValidationReport};
use tasks::Planner;

struct Planned {
    planner: Planner,
    procedure: Procedure,
    schedule: PathBuf,
    /// (start, end) of `sample` and of `tube`.
    sample: (f64, f64),
    tube: (f64, f64),
    duration: f64,
}

fn planned() -> &'static Planned {
    static P: OnceLock<Planned> = OnceLock::new();
    P.get_or_init(|| {
        let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes/clinic.yaml");
        let planner = Planner::load(&path).expect("scene");
        let p = planner.plan(&SequenceOptions::default()).expect("planned");
        let interval = |kind: &str| {
            let m = p.steps.iter().find(|m| m.plan.step.kind().name() == kind).expect("step");
            p.step_interval(m.plan.index).expect("interval")
        };
        let dir = std::env::temp_dir().join(format!("swabplan-cli-abort-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        let schedule = dir.join("schedule.csv");
        p.schedule.write_csv(&schedule).expect("written");
        let (sample, tube, duration) = (interval("sample"), interval("tube"), p.schedule.duration());
        Planned { planner, procedure: p, schedule, sample, tube, duration }
    })
}

impl Planned {
    fn scene(&self) -> &Scene {
        self.planner.scene()
    }

    fn collision(&self) -> &SceneCollision {
        self.planner.collision()
    }
}

fn retreat(at: f64) -> Retreat {
    let p = planned();
    let file = Schedule::read_csv(&p.schedule, &p.scene().robot, ReadOptions::default()).expect("read");
    p.procedure.check_phases(&file, &p.schedule).expect("the schedule is the procedure's");
    p.planner.abort(&p.procedure, &file.schedule, at, &SequenceOptions::default()).expect("a retreat")
}

/// Every consecutive pair of every leg's timed samples passes the certified check.
fn certified(r: &Retreat) {
    let p = planned();
    let ctx = Context::new(p.scene(), p.collision(), Default::default()).expect("context");
    let dof = p.scene().robot.dof();
    for piece in &r.pieces {
        let held = ctx.attached(piece.holding);
        let states: Vec<_> = piece
            .trajectory
            .configs
            .iter()
            .map(|q| p.collision().model.state(&q[..dof], q[dof]).expect("state"))
            .collect();
        for (k, w) in states.windows(2).enumerate() {
            let c = p.collision().model.check_motion(&w[0], &w[1], held, &piece.allowed, &MotionOptions::default());
            assert!(c.free, "{}: motion {k} not certified: {:?}", piece.label, c.failure);
        }
    }
    // Ends at park.
    let last = r.trajectory.configs.last().expect("configs");
    let park = p.collision().start_state(p.scene()).expect("park");
    assert!(last[..dof].iter().zip(park.angles()).all(|(a, b)| (a - b).abs() < 1e-6), "{last:?}");
    assert!((last[dof] - park.stage()).abs() < 1e-6);
    assert_eq!(r.pieces.last().map(|x| x.phase), Some(RETREAT_PARK));
}

#[test]
fn from_inside_sample_the_swab_backs_out_along_the_corridor_to_park() {
    let p = planned();
    let at = 0.5 * (p.sample.0 + p.sample.1);
    let r = retreat(at);
    assert_eq!(r.from_step.to_string(), "sample");
    assert_eq!(r.holding, Holding::Swab);
    certified(&r);
    let ctx = Context::new(p.scene(), p.collision(), Default::default()).expect("context");
    let lm = &p.scene().head.landmarks;
    let out = r.pieces.iter().find(|x| x.label == "out along the corridor").expect("the corridor leg");
    let dof = p.scene().robot.dof();
    let mut along = Vec::new();
    for q in &out.trajectory.configs {
        let s = p.collision().model.state(&q[..dof], q[dof]).expect("state");
        let tip = ctx.here(&ctx.swab_tip(), &s);
        let rel = tip.point - lm.mouth_centre;
        let a = rel.dot(&lm.corridor_direction);
        assert!((rel - lm.corridor_direction.into_inner() * a).norm() < 0.2, "tip off the corridor's axis");
        assert!(tip.axis.angle(&lm.corridor_direction) < 0.02);
        along.push(a);
    }
    assert!(along.windows(2).all(|w| w[1] <= w[0] + 1e-6), "the tip only moves out");
    assert!(along.first().is_some_and(|a| *a > 0.0) && along.last().is_some_and(|a| *a < 0.0), "{along:?}");

    // The command line agrees and writes a schedule that ends at park.
    let dir = p.schedule.parent().expect("dir");
    let csv = dir.join("retreat-sample.csv");
    let o = swabplan(&[
        "abort",
        "scenes/clinic.yaml",
        p.schedule.to_str().expect("utf-8"),
        "--at",
        &at.to_string(),
        "--out",
        csv.to_str().expect("utf-8"),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    assert_eq!(v["schema_version"], tasks::SCHEMA_VERSION);
    assert_eq!(v["success"], true);
    assert_eq!(v["from_step"], "sample");
    assert!(v["duration_s"].as_f64().is_some_and(|d| d > 0.0));
    assert!(v["min_clearance"].as_f64().is_some());
    let file = Schedule::read_csv(&csv, &p.scene().robot, ReadOptions::default()).expect("the retreat's schedule");
    assert_eq!(file.schedule.rows.last().and_then(|r| r.step), Some(RETREAT_PARK));
}

#[test]
fn from_inside_tube_the_swab_leaves_the_tube_upward() {
    let p = planned();
    let at = p.tube.1 - 0.3;
    let r = retreat(at);
    assert_eq!(r.from_step.to_string(), "tube");
    certified(&r);
    let ctx = Context::new(p.scene(), p.collision(), Default::default()).expect("context");
    let up = p.scene().tube.axis.into_inner();
    let leg = r.pieces.iter().find(|x| x.label == "up the tube's axis").expect("the tube leg");
    let dof = p.scene().robot.dof();
    let heights: Vec<f64> = leg
        .trajectory
        .configs
        .iter()
        .map(|q| {
            let s = p.collision().model.state(&q[..dof], q[dof]).expect("state");
            let tip = ctx.here(&ctx.swab_tip(), &s).point - p.scene().tube.rim_centre;
            let h = tip.dot(&up);
            assert!((tip - up * h).norm() < 0.2, "the tip leaves the tube's axis");
            h
        })
        .collect();
    assert!(heights.windows(2).all(|w| w[1] >= w[0] - 1e-6), "the tip only moves up");
    assert!(heights.first().is_some_and(|h| *h < 0.0), "starts inside: {heights:?}");
    assert!(heights.last().is_some_and(|h| *h > p.scene().margin), "ends above the rim: {heights:?}");
}

#[test]
fn a_time_outside_the_schedule_is_invalid_input() {
    let p = planned();
    let at = (p.duration + 10.0).to_string();
    let o = swabplan(&["abort", "scenes/clinic.yaml", p.schedule.to_str().expect("utf-8"), "--at", &at]);
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("outside the schedule"));
}

#[test]
fn a_negative_time_is_outside_the_schedule_not_a_flag() {
    let p = planned();
    // `--at -1`, not only `--at=-1`: clap takes the negative number as the value.
    for args in [["--at", "-1"].as_slice(), ["--at=-1"].as_slice()] {
        let mut all = vec!["abort", "scenes/clinic.yaml", p.schedule.to_str().expect("utf-8")];
        all.extend_from_slice(args);
        let o = swabplan(&all);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(!err.contains("unexpected argument"), "{args:?}: {err}");
        assert!(err.contains("time -1 s is outside the schedule"), "{args:?}: {err}");
    }
}

#[test]
fn the_dry_run_reports_the_retreat_of_every_step_inside_the_mouth() {
    let o = swabplan(&["dry-run", "scenes/clinic.yaml", "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    // The worst stop from motion over the schedule: every 0.1 s of it (0, 0.1, ... up to the
    // duration), none failing.
    let stop = &v["stop"];
    let duration = v["duration_s"].as_f64().expect("duration");
    assert_eq!(stop["samples"], (duration * 10.0 + 1e-9).floor() as u64 + 1, "{stop}");
    assert_eq!(stop["failures"], 0, "{stop}");
    assert!(stop["worst_time_s"].as_f64().is_some_and(|t| t > 0.0) && stop["worst_distance_mm"].is_f64(), "{stop}");
    for s in v["steps"].as_array().expect("steps") {
        let retreat = &s["retreat"];
        if ["insert", "sample", "retract"].contains(&s["step"].as_str().expect("step")) {
            assert_eq!(retreat["samples"], 5, "{s}");
            assert_eq!(retreat["failures"], 0, "{s}");
            assert!(retreat["worst_s"].as_f64().is_some_and(|d| d > 0.0), "{s}");
        } else {
            assert!(retreat.is_null(), "{s}");
        }
    }
}

/// Start and end time of the schedule's rows named `step`.
fn rows_named(step: &str) -> (f64, f64) {
    let p = planned();
    let file = Schedule::read_csv(&p.schedule, &p.scene().robot, ReadOptions::default()).expect("read");
    let times: Vec<f64> = file
        .schedule
        .rows
        .iter()
        .filter(|r| r.step.map(|p| p.to_string()).as_deref() == Some(step))
        .map(|r| r.t)
        .collect();
    (*times.first().expect("rows"), *times.last().expect("rows"))
}

#[test]
fn from_the_holder_the_tool_backs_off_along_the_holes_axis() {
    // Pins the gap of session 1: during the lift (the swab's tip still in the holder's hole)
    // no retreat was found, because the free motion cannot start inside the hole.
    for (step, holding) in [("grasp", Holding::Nothing), ("grasp_lift", Holding::Swab)] {
        let (t0, t1) = rows_named(step);
        for at in [t0 + 0.25 * (t1 - t0), t0 + 0.5 * (t1 - t0), t1 - 0.02] {
            let r = retreat(at);
            assert_eq!(r.from_step.to_string(), step);
            assert_eq!(r.holding, holding);
            certified(&r);
        }
    }
}

#[test]
fn from_every_second_of_the_clinic_procedure_a_certified_retreat_reaches_park() {
    let p = planned();
    let mut at = 0.5;
    while at < p.duration {
        certified(&retreat(at));
        at += 1.0;
    }
}

fn abort_file(file: &std::path::Path, at: f64) -> std::process::Output {
    swabplan(&["abort", "scenes/clinic.yaml", file.to_str().expect("utf-8"), "--at", &at.to_string()])
}

#[test]
fn what_is_held_comes_from_the_plan_so_a_phase_that_is_not_planned_is_invalid_input() {
    let p = planned();
    let text = std::fs::read_to_string(&p.schedule).expect("schedule");
    let (line, column) = first_step_cell(&text, "sample");
    let at = 0.5 * (p.sample.0 + p.sample.1);
    let dir = p.schedule.parent().expect("dir");
    let refused = |o: &std::process::Output, name: &str| {
        let err = String::from_utf8_lossy(&o.stderr).to_string();
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains(&format!("{name}:{line}:{column}: ")), "{err}");
        err
    };
    // `samply` for `sample` in the mouth rows: no "free motion to park with no swab".
    let typo = dir.join("abort-samply.csv");
    std::fs::write(&typo, text.replace(",sample,", ",samply,")).expect("write");
    let err = refused(&abort_file(&typo, at), "abort-samply.csv");
    assert!(err.contains("unknown phase `samply`"), "{err}");
    // A known phase on the wrong row: the first sample row written `tube`.
    let lines: Vec<String> = text
        .split_inclusive('\n')
        .enumerate()
        .map(|(i, l)| if i + 1 == line { l.replacen(",sample,", ",tube,", 1) } else { l.to_string() })
        .collect();
    let wrong = dir.join("abort-tube-on-sample.csv");
    std::fs::write(&wrong, lines.concat()).expect("write");
    let err = refused(&abort_file(&wrong, at), "abort-tube-on-sample.csv");
    assert!(err.contains("expected `sample`") && err.contains("found `tube`"), "{err}");
}

#[test]
fn a_schedule_with_crlf_line_ends_aborts_as_the_original() {
    let p = planned();
    let text = std::fs::read_to_string(&p.schedule).expect("schedule");
    let crlf = p.schedule.parent().expect("dir").join("abort-crlf.csv");
    std::fs::write(&crlf, text.replace('\n', "\r\n")).expect("write");
    let at = 0.5 * (p.sample.0 + p.sample.1);
    let (a, b) = (abort_file(&crlf, at), abort_file(&p.schedule, at));
    assert!(a.status.success(), "{}", String::from_utf8_lossy(&a.stderr));
    assert_eq!(a.stdout, b.stdout);
}

/// The validator's verdict on a retreat's schedule as the continuation of the clinic schedule at
/// its time (the rules of `validate --continues`).
fn as_continuation(r: &Retreat) -> ValidationReport {
    let p = planned();
    let join = Continues::from_schedule(&p.procedure.schedule, r.at, p.procedure.period).expect("the join");
    let rules = p.procedure.continuation_rules(r.at, &p.collision().touch_nothing).expect("rules");
    let holding = |ph: Phase| rules.get(&ph).map_or(Holding::Nothing, |(h, _)| *h);
    let allowed = |ph: Phase| rules.get(&ph).map_or_else(|| p.collision().touch_nothing.clone(), |(_, a)| a.clone());
    let options = ValidateOptions {
        attached_by_step: Some(&holding),
        allowed_by_step: Some(&allowed),
        continues: Some(&join),
        ..ValidateOptions::default()
    };
    validate_with(p.scene(), p.collision(), &r.schedule, &options).expect("validated")
}

/// One abort from `at`: certified to park, and continuous with the schedule by the validator.
fn continues_the_schedule(at: f64) -> Retreat {
    let p = planned();
    let r = retreat(at);
    certified(&r);
    let report = as_continuation(&r);
    assert!(report.valid, "abort at {at} s: {:?}", report.violations);
    // Its first row is the schedule's row at `at`, exactly.
    let k = p.procedure.period.nearest(at).expect("tick") as usize;
    let (first, row) = (&r.schedule.rows[0], &p.procedure.schedule.rows[k]);
    assert_eq!((&first.angles, first.stage), (&row.angles, row.stage), "abort at {at} s");
    r
}

#[test]
fn aborts_from_every_2_5_s_stop_along_the_path_and_continue_the_schedule() {
    let p = planned();
    let (mut moving, mut braked) = (0, 0);
    let mut at = 1.25;
    while at < p.duration {
        let r = continues_the_schedule(at);
        if r.stop.speed_mm_s > 0.0 {
            moving += 1;
            assert_ne!(r.stop.by, StopBy::AtRest, "at {at} s");
            assert!(r.stop.time_s > 0.0 && r.pieces[0].label == "stop along the path", "at {at} s");
            // The stop rows are named by the phase they stop in.
            assert_eq!(r.schedule.rows[1].step, Some(r.from_step), "at {at} s");
        }
        braked += usize::from(r.stop.by == StopBy::Braking);
        at += 2.5;
    }
    // The sample exercises motion: most of the schedule is moving, most stops brake.
    assert!(moving >= 12 && braked >= 10, "{moving} moving, {braked} braked");
}

/// The full sweep of the issue: an abort from every 0.1 s of the clinic schedule, each certified
/// to park and continuous with the schedule. About 530 aborts: run by hand
/// (`cargo test --test cli_abort -- --ignored --nocapture`), the result is in BENCHMARKS.md.
#[test]
#[ignore]
fn aborts_from_every_tenth_of_a_second_all_succeed_and_continue_the_schedule() {
    let p = planned();
    let (mut n, mut by) = (0, std::collections::BTreeMap::new());
    let (mut worst_time, mut worst_mm) = ((0.0, 0.0), (0.0, 0.0));
    let mut ms = Vec::new();
    let end = p.procedure.period.nearest(p.duration).expect("tick");
    for k in (0..=end).step_by(10) {
        let at = p.procedure.period.seconds(k);
        let t0 = std::time::Instant::now();
        let r = continues_the_schedule(at);
        ms.push(t0.elapsed().as_secs_f64() * 1e3);
        n += 1;
        *by.entry(format!("{:?}", r.stop.by)).or_insert(0) += 1;
        if r.stop.time_s > worst_time.0 {
            worst_time = (r.stop.time_s, at);
        }
        if r.stop.distance_mm > worst_mm.0 {
            worst_mm = (r.stop.distance_mm, at);
        }
    }
    ms.sort_by(f64::total_cmp);
    println!(
        "{n} aborts, all certified and continuous; stops by {by:?}; longest stop {} s from {} s; farthest {} mm \
         from {} s; abort + validation ms: median {:.0}, max {:.0}",
        worst_time.0,
        worst_time.1,
        worst_mm.0,
        worst_mm.1,
        ms[ms.len() / 2],
        ms[ms.len() - 1]
    );
}

#[test]
fn at_rest_the_abort_starts_from_rest_as_before() {
    let p = planned();
    // The procedure's end and the end of the grasp's descent are at rest.
    let (_, grasp_end) = rows_named("grasp");
    for at in [p.duration, grasp_end] {
        let r = continues_the_schedule(at);
        assert_eq!(r.stop.by, StopBy::AtRest, "at {at} s");
        assert_eq!(r.stop.time_s, 0.0);
    }
}

/// The CSV text with the cell of column `name` on row `row` (0-based, line row + 2) changed by `f`.
fn edit_cell(text: &str, row: usize, name: &str, f: impl Fn(f64) -> f64) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let column = lines[0].split(',').position(|c| c == name).expect("column");
    let mut cells: Vec<String> = lines[row + 1].split(',').map(str::to_string).collect();
    let v: f64 = cells[column].parse().expect("number");
    cells[column] = f(v).to_string();
    lines[row + 1] = cells.join(",");
    lines.join("\n") + "\n"
}

#[test]
fn validate_continues_passes_the_abort_and_refuses_it_edited_to_jump() {
    let p = planned();
    let dir = p.schedule.parent().expect("dir");
    let sched = p.schedule.to_str().expect("utf-8");
    // Inside `insert`, the stage moving at 19 mm/s.
    let at = "12.5";
    let csv = dir.join("abort-continues.csv");
    let out = csv.to_str().expect("utf-8");
    let o = swabplan(&["abort", "scenes/clinic.yaml", sched, "--at", at, "--out", out]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    assert_eq!(v["stop"]["by"], "braking", "{v}");
    assert!(v["stop"]["speed_mm_s"].as_f64().is_some_and(|s| s > 10.0), "{v}");
    assert!(v["stop"]["time_s"].as_f64().is_some_and(|s| s > 0.0) && v["stop"]["distance_mm"].is_f64(), "{v}");
    let validate =
        |file: &str| swabplan(&["validate", "scenes/clinic.yaml", file, "--continues", sched, "--at", at, "--json"]);
    let o = validate(out);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    assert!(o.status.success(), "{v}");
    assert_eq!(v["summary"]["continues_at"], 12.5);
    assert!(v["summary"]["velocity_jump"]["ratio"].as_f64().is_some_and(|r| r <= 1.0), "{v}");
    let kinds = |o: &std::process::Output| -> Vec<String> {
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
        v["violations"]
            .as_array()
            .expect("violations")
            .iter()
            .map(|x| x["kind"].as_str().unwrap_or("").to_string())
            .collect()
    };
    let text = std::fs::read_to_string(&csv).expect("abort CSV");
    // Velocity: the stage of the second row 0.5 mm further, a jump of 50 mm/s in one tick.
    let jumped = dir.join("abort-velocity-jump.csv");
    std::fs::write(&jumped, edit_cell(&text, 1, "stage", |x| x + 0.5)).expect("write");
    let o = validate(jumped.to_str().expect("utf-8"));
    assert_eq!(o.status.code(), Some(3), "{}", String::from_utf8_lossy(&o.stdout));
    assert!(kinds(&o).iter().any(|k| k == "not_continuous"), "{:?}", kinds(&o));
    // Position: the first row's stage 0.1 mm off the schedule's at T.
    let moved = dir.join("abort-position-jump.csv");
    std::fs::write(&moved, edit_cell(&text, 0, "stage", |x| x + 0.1)).expect("write");
    let o = validate(moved.to_str().expect("utf-8"));
    assert_eq!(o.status.code(), Some(3), "{}", String::from_utf8_lossy(&o.stdout));
    assert!(kinds(&o).iter().any(|k| k == "jump"), "{:?}", kinds(&o));
    // Without `--continues` the same abort does not start at rest.
    let o = swabplan(&["validate", "scenes/clinic.yaml", out, "--json"]);
    assert_eq!(o.status.code(), Some(3));
    assert!(kinds(&o).iter().any(|k| k == "not_at_rest"), "{:?}", kinds(&o));
}

#[test]
fn bad_abort_input_is_exit_2_and_writes_nothing() {
    let p = planned();
    let dir = p.schedule.parent().expect("dir");
    let sched = p.schedule.to_str().expect("utf-8");
    let out = dir.join("abort-never-written.csv");
    let o_str = out.to_str().expect("utf-8");
    let end = (p.duration + 1.0).to_string();
    let missing = dir.join("no-such-schedule.csv");
    // Another scene's procedure: the clinic schedule given with a turned head.
    let cases: [(&[&str], &str); 3] = [
        (&["abort", "scenes/clinic.yaml", sched, "--at", &end, "--out", o_str], "outside the schedule"),
        (
            &["abort", "scenes/clinic.yaml", missing.to_str().expect("utf-8"), "--at", "1", "--out", o_str],
            "no-such-schedule.csv",
        ),
        (&["abort", "scenes/variants/yaw_left_20.yaml", sched, "--at", "20", "--out", o_str], "with this seed"),
    ];
    for (args, needle) in cases {
        let o = swabplan(args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
    }
    // `validate --continues` alike: a time outside, a missing continued schedule.
    let abort = dir.join("abort-for-bad-continues.csv");
    let o = swabplan(&["abort", "scenes/clinic.yaml", sched, "--at", "5", "--out", abort.to_str().expect("utf-8")]);
    assert!(o.status.success());
    let a = abort.to_str().expect("utf-8");
    for (cont, at, needle) in
        [(sched, end.as_str(), "outside"), (missing.to_str().expect("utf-8"), "5", "no-such-schedule.csv")]
    {
        let o = swabplan(&["validate", "scenes/clinic.yaml", a, "--continues", cont, "--at", at]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains(needle), "{err}");
    }
}
