//! The whole clinic procedure, planned once for this test binary: it passes the independent
//! validator, touches only what each step may, breaks the swab at the break point with the
//! tip part in the tube, and exports to MCAP.

use std::sync::OnceLock;

use planner::collision::{AllowedContacts, SceneCollision};
use planner::scene::{Scene, StepKind};
use tasks::mcap_export::{write_mcap, McapOptions};
use tasks::sequencer::{step_reports, EventKind, Phase, Procedure, SequenceOptions};
use tasks::steps::break_off::tip_part_inside;
use tasks::steps::Holding;
use tasks::validate::{validate_with, ValidateOptions};
use tasks::Planner;

const CLINIC: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../scenes/clinic.yaml");

struct Planned {
    scene: Scene,
    collision: SceneCollision,
    procedure: Procedure,
}

fn planned() -> &'static Planned {
    static P: OnceLock<Planned> = OnceLock::new();
    P.get_or_init(|| {
        let planner = Planner::load(CLINIC).unwrap_or_else(|e| panic!("{e}"));
        let procedure = planner.plan(&SequenceOptions::default()).unwrap_or_else(|f| panic!("{}", f.error));
        Planned { scene: planner.scene().clone(), collision: planner.collision().clone(), procedure }
    })
}

#[test]
fn clinic_procedure_passes_the_independent_validator() {
    let p = planned();
    let kinds: Vec<&str> = p.procedure.steps.iter().map(|m| m.plan.step.kind().name()).collect();
    assert_eq!(kinds, ["grasp", "insert", "sample", "retract", "tube", "break", "release", "park"]);
    let phases = &p.procedure.phases;
    let allowed = |phase: Phase| -> AllowedContacts {
        phases.get(&phase).map_or_else(|| p.collision.touch_nothing.clone(), |(_, a)| a.clone())
    };
    // What the tool holds per step name: the whole swab, the handle part after the break.
    let attached = |phase: Phase| phases.get(&phase).map_or(Holding::Nothing, |(h, _)| *h);
    let options =
        ValidateOptions { attached_by_step: Some(&attached), allowed_by_step: Some(&allowed), ..Default::default() };
    let report = validate_with(&p.scene, &p.collision, &p.procedure.schedule, &options).expect("validates");
    assert!(report.valid, "{:#?}", &report.violations[..report.violations.len().min(5)]);
    assert!(p.procedure.schedule.rows.iter().all(|r| r.step.is_some()));
}

#[test]
fn the_tip_touches_only_targets_in_sample_and_the_shaft_no_oral_structure() {
    let p = planned();
    let reports = step_reports(&p.scene, &p.collision, &p.procedure.steps, &[], None);
    let targets = ["posterior_wall", "tonsil_left", "tonsil_right"];
    let forbidden =
        ["lip_upper", "lip_lower", "teeth_upper", "teeth_lower", "tongue", "hard_palate", "soft_palate", "uvula"];
    let mut touched = std::collections::BTreeSet::new();
    for r in &reports {
        assert_eq!(r.result, "ok");
        for c in &r.contacts {
            if c.part == "swab_tip" && targets.contains(&c.region.as_str()) {
                assert_eq!(r.step, "sample", "the tip touches {} in `{}`", c.region, r.step);
                touched.insert(c.region.clone());
            }
            if c.part == "swab_shaft" {
                assert!(!forbidden.contains(&c.region.as_str()), "the shaft touches {} in `{}`", c.region, r.step);
            }
            assert!(
                forbidden.iter().chain(&["cheek_left", "cheek_right", "face"]).all(|f| *f != c.region),
                "{c:?} in `{}`",
                r.step
            );
        }
        if r.step == "sample" {
            assert!(r.contacts.iter().all(|c| c.part == "swab_tip" && targets.contains(&c.region.as_str())), "{r:?}");
        }
        if let (Some(v), Some(l)) = (r.peak_cable_speed, r.cable_speed_limit) {
            assert!(v <= l * (1.0 + 1e-6), "{}: cable speed {v} over {l}", r.step);
        }
    }
    assert_eq!(touched.len(), 3, "{touched:?}");
}

#[test]
fn the_break_bends_at_the_break_point_with_the_tip_part_in_the_tube() {
    let p = planned();
    let br = p.procedure.steps.iter().find(|m| m.plan.step.kind().name() == "break").expect("break");
    let (b, e) = br.plan.left_in_tube.expect("tip part");
    let (t, s) = (&p.scene.tube, &p.scene.swab);
    tip_part_inside(t, &b, &e, s.shaft_radius, s.tip_radius, s.tip_length).expect("inside the tube");
    let bend = br.plan.segments.iter().find(|g| g.label == "bend at the break point").expect("bend");
    let ctx = tasks::steps::Context::new(&p.scene, &p.collision, Default::default()).expect("context");
    let bp = ctx.break_point();
    for st in &bend.states {
        assert!((ctx.guide.pose_at(&bp, st).0 - b).norm() < 0.06, "the bend turns about the break point");
    }
    let (_, a0) = ctx.guide.pose_at(&bp, &bend.states[0]);
    let (_, a1) = ctx.guide.pose_at(&bp, bend.states.last().expect("states"));
    assert!((a0.angle(&a1).to_degrees() - 30.0).abs() < 0.3, "the default 30° break");
    let kinds: Vec<EventKind> = p.procedure.events.iter().map(|e| e.kind).collect();
    assert_eq!(kinds, [EventKind::SuctionOn, EventKind::Break, EventKind::SuctionOff]);
    let (t0, t1) = p.procedure.step_interval(br.plan.index).expect("interval");
    assert!(p.procedure.events[1].t > t0 && p.procedure.events[1].t <= t1);
}

#[test]
fn mcap_reads_back_with_every_channel_in_time_order() {
    let p = planned();
    let dir = std::env::temp_dir().join(format!("swabplan-seq-mcap-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let path = dir.join("procedure.mcap");
    let summary =
        write_mcap(&path, &p.scene, &p.procedure.schedule, &p.procedure.events, &McapOptions::default()).expect("mcap");
    let bytes = std::fs::read(&path).expect("read");
    let _ = std::fs::remove_dir_all(&dir);
    let mut counts = std::collections::BTreeMap::<String, u64>::new();
    let mut last = 0;
    for m in mcap::MessageStream::new(&bytes).expect("stream") {
        let m = m.expect("message");
        assert!(m.log_time >= last, "messages in time order");
        last = m.log_time;
        *counts.entry(m.channel.topic.clone()).or_default() += 1;
    }
    let rows = p.procedure.schedule.rows.len() as u64;
    for topic in ["/tool", "/robot/angles", "/robot/cables"] {
        assert_eq!(counts.get(topic), Some(&rows), "{topic}: {counts:?}");
    }
    assert_eq!(counts.get("/events"), Some(&3));
    // The 3D topics at the display rate (tasks/tests/mcap_clinic.rs checks the rate).
    assert!(counts.get("/scene").is_some_and(|n| *n >= 1 && *n < rows));
    assert_eq!(counts.get("/tf"), counts.get("/scene"));
    // The summary counts every channel, those without messages too (no rules given here:
    // no `/clearance`, no `/swab/tip_speed`).
    let written: std::collections::BTreeMap<String, u64> =
        summary.messages.iter().filter(|(_, n)| **n > 0).map(|(t, n)| (t.clone(), *n)).collect();
    assert_eq!(counts, written);
    assert_eq!((summary.messages.get("/clearance"), summary.messages.get("/swab/tip_speed")), (Some(&0), Some(&0)));
    // One `/swab/contact` per contact tick, each the contacts.csv row of its tick, and each valid
    // against the schema stored in the file.
    let contacts = tasks::contacts::contacts_of(&p.scene, &p.procedure.schedule).expect("contacts");
    assert!(!contacts.is_empty());
    let mut compiler = boon::Compiler::new();
    compiler.set_default_draft(boon::Draft::V2020_12);
    let mut schemas = boon::Schemas::new();
    let mut index = None;
    let mut seen = Vec::new();
    for m in mcap::MessageStream::new(&bytes).expect("stream") {
        let m = m.expect("message");
        if m.channel.topic != "/swab/contact" {
            continue;
        }
        let schema = m.channel.schema.as_ref().expect("schema");
        assert_eq!(schema.name, "swabplan.Contact");
        let index = *index.get_or_insert_with(|| {
            let doc: serde_json::Value = serde_json::from_slice(&schema.data).expect("schema is JSON");
            compiler.add_resource("urn:swabplan:swabplan.Contact", doc).expect("resource");
            compiler.compile("urn:swabplan:swabplan.Contact", &mut schemas).expect("compiles")
        });
        let json: serde_json::Value = serde_json::from_slice(&m.data).expect("JSON message");
        schemas.validate(&json, index).unwrap_or_else(|e| panic!("contact at {} ns: {e:#}", m.log_time));
        seen.push((m.log_time, json));
    }
    assert_eq!(seen.len(), contacts.len());
    for ((ns, json), c) in seen.iter().zip(&contacts) {
        assert_eq!(*ns, (c.t * 100.0).round() as u64 * 10_000_000);
        assert_eq!(json["region"], c.region.name());
        assert_eq!((json["press_mm"].as_f64(), json["force_n"].as_f64()), (Some(c.press_mm), Some(c.force_n)));
        assert_eq!(json["abort_force_n"].as_f64(), Some(1.4));
    }
    // A message without its press does not validate: the check can fail.
    let mut broken = seen[0].1.clone();
    broken.as_object_mut().expect("object").remove("press_mm");
    assert!(schemas.validate(&broken, index.expect("compiled")).is_err());
}

#[test]
fn the_events_are_at_the_ends_of_the_motions_that_cause_them() {
    let p = planned();
    let pr = &p.procedure;
    // Each timed motion with its span, in order.
    let pieces: Vec<_> = pr.steps.iter().flat_map(|m| &m.pieces).collect();
    assert_eq!(pieces.len(), pr.spans.len());
    let end_of = |label: &str| {
        let i = pieces.iter().position(|x| x.label == label).unwrap_or_else(|| panic!("no `{label}`"));
        pr.spans[i].t1
    };
    let release = pr.steps.iter().find(|m| m.plan.step.kind().name() == "release").expect("release");
    let (_, released) = pr.step_interval(release.plan.index).expect("interval");
    let got: Vec<(EventKind, f64)> = pr.events.iter().map(|e| (e.kind, e.t)).collect();
    assert_eq!(
        got,
        [
            (EventKind::SuctionOn, end_of("descend onto the handle")),
            (EventKind::Break, end_of("bend at the break point")),
            (EventKind::SuctionOff, released),
        ]
    );
    // The grip happens between the descent (nothing held) and the lift (the swab held).
    let descent = pieces.iter().position(|x| x.label == "descend onto the handle").expect("descent");
    assert_eq!(
        (pr.spans[descent].phase, pr.spans[descent + 1].phase),
        (Phase::Step(StepKind::Grasp), Phase::GraspLift)
    );
}
