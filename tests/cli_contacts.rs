//! contacts.csv (`run`) and `validate --contacts`: the clinic run's contact ticks, one block per
//! stroke with its press and expected force, checked against values worked outside the code
//! under test (the task's press depth, the documented default stiffness, the collision model's
//! penetration of the flat posterior wall), and the validator refusing edited files.

mod support;

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use support::swabplan;

/// The clinic's press (scenes/clinic.yaml: `sample` with the default press_depth, 1 mm).
const PRESS_MM: f64 = 1.0;
/// The documented default stiffness (scenes/README.md, `head.tissue`), N/mm.
const STIFFNESS: f64 = 0.68;
/// The documented default abort force (scenes/README.md, `task`), N.
const ABORT: f64 = 1.4;

struct Run {
    dir: PathBuf,
    summary: serde_json::Value,
}

/// The clinic run, once for this test binary.
fn run() -> &'static Run {
    static RUN: OnceLock<Run> = OnceLock::new();
    RUN.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("swabplan-cli-contacts-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let out = swabplan(&["run", "scenes/clinic.yaml", "--out", dir.to_str().expect("utf-8")]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let text = String::from_utf8_lossy(&out.stdout);
        let summary = serde_json::from_str(text.lines().next().expect("a line")).expect("JSON");
        Run { dir, summary }
    })
}

struct Row {
    t: f64,
    stroke: usize,
    region: String,
    press: f64,
    force: f64,
    abort: f64,
}

fn rows(text: &str) -> Vec<Row> {
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t,stroke,region,press_mm,force_n,abort_force_n"));
    lines
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            assert_eq!(c.len(), 6, "{l}");
            let f = |i: usize| c[i].parse::<f64>().expect("number");
            Row {
                t: f(0),
                stroke: c[1].parse().expect("stroke"),
                region: c[2].into(),
                press: f(3),
                force: f(4),
                abort: f(5),
            }
        })
        .collect()
}

fn contacts_text() -> String {
    std::fs::read_to_string(run().dir.join("contacts.csv")).expect("contacts.csv")
}

/// `validate` of the run's schedule with `contacts` (a file in the run's folder), as JSON.
fn validate(contacts: &Path) -> (Option<i32>, serde_json::Value) {
    let schedule = run().dir.join("schedule.csv");
    let out = swabplan(&[
        "validate",
        "scenes/clinic.yaml",
        schedule.to_str().expect("utf-8"),
        "--contacts",
        contacts.to_str().expect("utf-8"),
        "--json",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    let v = text.lines().next().map_or(serde_json::Value::Null, |l| serde_json::from_str(l).expect("JSON"));
    (out.status.code(), v)
}

fn edited(name: &str, edit: impl Fn(&mut Vec<String>)) -> PathBuf {
    let mut lines: Vec<String> = contacts_text().lines().map(str::to_string).collect();
    edit(&mut lines);
    let path = run().dir.join(name);
    std::fs::write(&path, lines.join("\n") + "\n").expect("write");
    path
}

fn kinds(v: &serde_json::Value) -> Vec<(String, f64)> {
    v["violations"]
        .as_array()
        .expect("violations")
        .iter()
        .map(|x| (x["kind"].as_str().expect("kind").to_string(), x["t"].as_f64().expect("t")))
        .collect()
}

#[test]
fn the_clinic_contacts_have_one_block_per_stroke_with_its_press_and_expected_force() {
    let rows = rows(&contacts_text());
    let s = &run().summary["contacts"];
    assert_eq!(s["rows"].as_u64(), Some(rows.len() as u64));
    assert_eq!(s["strokes"], 3);
    for t in s["tissue"].as_array().expect("tissue") {
        assert_eq!((t["stiffness_n_per_mm"].as_f64(), t["assumed"].as_bool()), (Some(STIFFNESS), Some(true)));
    }
    // One block per region's stroke, in the task's order, each on consecutive ticks.
    let blocks: Vec<(usize, &str)> = rows.iter().fold(Vec::new(), |mut b, r| {
        if b.last() != Some(&(r.stroke, r.region.as_str())) {
            b.push((r.stroke, r.region.as_str()));
        }
        b
    });
    assert_eq!(blocks, [(0, "posterior_wall"), (1, "tonsil_left"), (2, "tonsil_right")]);
    for w in rows.windows(2).filter(|w| w[0].stroke == w[1].stroke) {
        assert!((w[1].t - w[0].t - 0.01).abs() < 1e-9, "ticks {} and {} in one block", w[0].t, w[1].t);
    }
    for k in 0..3 {
        let block: Vec<&Row> = rows.iter().filter(|r| r.stroke == k).collect();
        // The press ramps in from the surface and out to it, and holds the task's 1 mm while
        // wiping: 3 passes of 10 mm at the mouth-zone speed take well over 50 ticks.
        assert!(block[0].press < 0.5 * PRESS_MM && block[block.len() - 1].press < 0.5 * PRESS_MM);
        let wiping = block.iter().filter(|r| (r.press - PRESS_MM).abs() < 0.01).count();
        assert!(wiping > 50, "stroke {k}: {wiping} ticks at the press");
        let peak = block.iter().map(|r| r.press).fold(0.0, f64::max);
        assert!((peak - PRESS_MM).abs() < 0.01, "stroke {k}: peak press {peak}");
        for r in &block {
            assert!(r.press > 0.0);
            assert!((r.force - STIFFNESS * r.press).abs() < 1e-12, "force at {}", r.t);
            assert_eq!(r.abort, ABORT);
            assert!(r.force < r.abort);
        }
        // Expected force at the press: 0.68 N/mm × 1 mm, by hand.
        assert!((STIFFNESS * peak - 0.68).abs() < 0.01);
    }
}

/// The press of a posterior-wall tick, a second way: the collision model's penetration of the
/// held swab's tip into the wall (a flat face: penetration = press), from `swabplan clearance`
/// at the schedule row's angles and stage.
#[test]
fn a_posterior_wall_press_is_the_tips_penetration_of_the_wall() {
    let rows = rows(&contacts_text());
    let deepest = rows.iter().filter(|r| r.region == "posterior_wall").max_by(|a, b| a.press.total_cmp(&b.press));
    let deepest = deepest.expect("a wall tick");
    let schedule = std::fs::read_to_string(run().dir.join("schedule.csv")).expect("schedule");
    let mut lines = schedule.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let row: Vec<&str> = lines
        .map(|l| l.split(',').collect::<Vec<_>>())
        .find(|c| (c[0].parse::<f64>().expect("t") - deepest.t).abs() < 1e-9)
        .expect("the tick's row");
    let col = |name: &str| row[header.iter().position(|h| *h == name).expect(name)];
    let config = format!("{},{},{},{},{}", col("alpha1"), col("alpha2"), col("alpha3"), col("alpha4"), col("stage"));
    let out = swabplan(&["clearance", "scenes/clinic.yaml", "--angles", &config, "--attached"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(v["closest"], serde_json::json!(["swab_tip", "posterior_wall"]), "{v}");
    let clearance = v["clearance"].as_f64().expect("clearance");
    // parry works in f32: about 1e-4 mm on these coordinates.
    assert!((clearance + deepest.press).abs() < 1e-3, "clearance {clearance}, press {}", deepest.press);
}

#[test]
fn the_clinic_contacts_validate_against_the_schedule() {
    let (code, v) = validate(&run().dir.join("contacts.csv"));
    assert_eq!(code, Some(0), "{v}");
    assert_eq!(v["summary"]["contact_ticks"].as_u64(), Some(rows(&contacts_text()).len() as u64));
    assert_eq!(v["summary"]["peak_contact_force"]["limit"].as_f64(), Some(ABORT));
}

#[test]
fn a_force_edited_above_the_abort_force_is_refused() {
    let rows = rows(&contacts_text());
    let i = rows.len() / 2;
    // Line i + 2: the header is line 1.
    let path = edited("force_above_abort.csv", |lines| {
        let r = &rows[i];
        lines[i + 1] = format!("{},{},{},{},1.5,{}", r.t, r.stroke, r.region, r.press, r.abort);
    });
    let (code, v) = validate(&path);
    assert_eq!(code, Some(3), "{v}");
    let k = kinds(&v);
    assert!(k.contains(&("above_abort_force".into(), rows[i].t)), "{k:?}");
    // 1.5 N is not 0.68 × the press either.
    assert!(k.contains(&("contact_force".into(), rows[i].t)), "{k:?}");
    assert_eq!(k.len(), 2, "{k:?}");
    // A press edited with its force to match (2.2 mm, 1.496 N): the press is not the schedule's,
    // and the force is above the abort force.
    let path = edited("press_above_abort.csv", |lines| {
        let r = &rows[i];
        lines[i + 1] = format!("{},{},{},2.2,{},{}", r.t, r.stroke, r.region, STIFFNESS * 2.2, r.abort);
    });
    let (code, v) = validate(&path);
    assert_eq!(code, Some(3), "{v}");
    let mut k = kinds(&v);
    k.sort_by(|a, b| a.0.cmp(&b.0));
    assert_eq!(k, [("above_abort_force".into(), rows[i].t), ("contact_press".into(), rows[i].t)]);
}

#[test]
fn a_missing_row_an_extra_row_and_a_raised_abort_force_are_refused() {
    let rows = rows(&contacts_text());
    let i = 10;
    let path = edited("missing.csv", |lines| {
        lines.remove(i + 1);
    });
    let (code, v) = validate(&path);
    assert_eq!(code, Some(3), "{v}");
    assert_eq!(kinds(&v), [("contact_missing".to_string(), rows[i].t)]);
    // A tick before the first contact (the tip is still off the wall there).
    let before = rows[0].t - 1.0;
    let path = edited("extra.csv", |lines| {
        lines.insert(1, format!("{before},0,posterior_wall,0.5,0.34,1.4"));
    });
    let (code, v) = validate(&path);
    assert_eq!(code, Some(3), "{v}");
    assert_eq!(kinds(&v), [("contact_extra".to_string(), before)]);
    let path = edited("abort_raised.csv", |lines| {
        let r = &rows[i];
        lines[i + 1] = format!("{},{},{},{},{},2", r.t, r.stroke, r.region, r.press, r.force);
    });
    let (code, v) = validate(&path);
    assert_eq!(code, Some(3), "{v}");
    assert_eq!(kinds(&v), [("abort_force_limit".to_string(), rows[i].t)]);
    assert_eq!(v["violations"][0]["limit"].as_f64(), Some(ABORT));
}

#[test]
fn a_malformed_contacts_file_is_invalid_input_at_its_cell() {
    let path = edited("malformed.csv", |lines| {
        lines[3] = lines[3].replacen("posterior_wall", "uvula", 1);
    });
    let out = swabplan(&[
        "validate",
        "scenes/clinic.yaml",
        run().dir.join("schedule.csv").to_str().expect("utf-8"),
        "--contacts",
        path.to_str().expect("utf-8"),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    // Line 4, the region cell after `t,stroke,`.
    let t = contacts_text().lines().nth(3).expect("line 4").split(',').next().expect("t").len();
    assert!(stderr.contains(&format!("malformed.csv:4:{}: region: unknown region `uvula`", t + 4)), "{stderr}");
}

/// The clinic scene with its `sample` entry replaced and `tissue` added to its head, written
/// beside a copy of nothing else: the robot path made absolute.
fn clinic_with(tag: &str, sample: &str, tissue: Option<&str>) -> PathBuf {
    let root = env!("CARGO_MANIFEST_DIR");
    let text = std::fs::read_to_string(Path::new(root).join("scenes/clinic.yaml")).expect("clinic");
    let line = "  - { kind: sample, regions: [posterior_wall, tonsil_left, tonsil_right], strokes: 3 }";
    assert!(text.contains(line), "the clinic's sample entry");
    let mut text = text
        .replace(line, &format!("  - {sample}"))
        .replace("robot: robots/cruciform.yaml", &format!("robot: {root}/scenes/robots/cruciform.yaml"));
    if let Some(t) = tissue {
        assert!(text.contains("\nhead:\n"));
        text = text.replacen("\nhead:\n", &format!("\nhead:\n  tissue: {t}\n"), 1);
    }
    let dir = std::env::temp_dir().join(format!("swabplan-cli-contacts-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("dir");
    let path = dir.join("scene.yaml");
    std::fs::write(&path, text).expect("scene");
    path
}

/// An abort force below the full press's expected force: 0.68 N/mm × 1 mm = 0.68 N ≥ 0.6 N, so
/// the full press is refused and the ladder's reduced press plans: 0.68 × 0.5 = 0.34 N < 0.6 N.
#[test]
fn a_press_whose_expected_force_is_not_below_the_abort_force_falls_back_to_the_reduced_press() {
    let scene =
        clinic_with("abort", "{ kind: sample, regions: [posterior_wall], strokes: 1, abort_force_n: 0.6 }", None);
    let out = swabplan(&["dry-run", scene.to_str().expect("utf-8"), "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let sample = v["steps"].as_array().expect("steps").iter().find(|s| s["step"] == "sample").expect("sample");
    let k = &sample["strokes"][0];
    assert_eq!((k["press_depth_mm"].as_f64(), k["press_reduced"].as_bool()), (Some(0.5), Some(true)), "{k}");
    assert_eq!((k["expected_force_n"].as_f64(), k["abort_force_n"].as_f64()), (Some(0.34), Some(0.6)));
    // Nothing fits below 0.2 N: 0.68 × 0.5 = 0.34 N is the least the ladder presses with.
    let scene =
        clinic_with("abort-low", "{ kind: sample, regions: [posterior_wall], strokes: 1, abort_force_n: 0.2 }", None);
    let out = swabplan(&["dry-run", scene.to_str().expect("utf-8"), "--json"]);
    assert_eq!(out.status.code(), Some(3));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let sample = v["steps"].as_array().expect("steps").iter().find(|s| s["step"] == "sample").expect("sample");
    let reason = sample["reason"].as_str().unwrap_or_default();
    assert!(reason.contains("is not below the abort force of 0.2 N"), "{sample}");
    for tag in ["abort", "abort-low"] {
        let _ = std::fs::remove_dir_all(
            std::env::temp_dir().join(format!("swabplan-cli-contacts-{tag}-{}", std::process::id())),
        );
    }
}

/// A press given as a force: 0.4 N over the wall's 0.5 N/mm is 0.8 mm, over the tonsil's default
/// 0.68 N/mm 0.588... mm; the run's contacts press that deep and expect 0.4 N while wiping.
#[test]
fn a_target_force_presses_each_region_by_its_own_stiffness() {
    let scene = clinic_with(
        "force",
        "{ kind: sample, regions: [posterior_wall, tonsil_left], strokes: 1, press_force_n: 0.4 }",
        Some("{ posterior_wall: { stiffness_n_per_mm: 0.5 } }"),
    );
    let dir = scene.parent().expect("dir").join("out");
    let out = swabplan(&["run", scene.to_str().expect("utf-8"), "--out", dir.to_str().expect("utf-8")]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    let v: serde_json::Value = serde_json::from_str(text.lines().next().expect("a line")).expect("JSON");
    assert_eq!(
        v["contacts"]["tissue"],
        serde_json::json!([
            {"region": "posterior_wall", "stiffness_n_per_mm": 0.5, "assumed": false},
            {"region": "tonsil_left", "stiffness_n_per_mm": 0.68, "assumed": true},
        ])
    );
    let rows = rows(&std::fs::read_to_string(dir.join("contacts.csv")).expect("contacts"));
    for (region, k, depth) in [("posterior_wall", 0.5, 0.8), ("tonsil_left", 0.68, 0.4 / 0.68)] {
        let block: Vec<&Row> = rows.iter().filter(|r| r.region == region).collect();
        let peak = block.iter().map(|r| r.press).fold(0.0, f64::max);
        assert!((peak - depth).abs() < 0.01, "{region}: peak press {peak}, expected {depth}");
        assert!(block.iter().all(|r| (r.force - k * r.press).abs() < 1e-12));
        assert!(block.iter().filter(|r| (r.force - 0.4).abs() < 0.01).count() > 20, "{region} wipes at 0.4 N");
    }
    let (schedule, contacts) = (dir.join("schedule.csv"), dir.join("contacts.csv"));
    let out = swabplan(&[
        "validate",
        scene.to_str().expect("utf-8"),
        schedule.to_str().expect("utf-8"),
        "--contacts",
        contacts.to_str().expect("utf-8"),
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stdout));
    let _ = std::fs::remove_dir_all(scene.parent().expect("dir"));
}
