//! The clinic procedure's recording, written as `swabplan run` writes it (the plan's rules,
//! the metadata), from the procedure planned once per binary (`support::planned_clinic`): its
//! size, every message valid against the schemas, the 3D topics at the display rate and the
//! data topics at every row, the broken swab's piece where the planner leaves it (in the
//! tube's bore), the metadata record, the phases, the clearance and the swab end's speed, and
//! the shipped Foxglove layout naming only topics the recording has.

mod support;

use std::collections::{BTreeMap, BTreeSet};
use std::sync::OnceLock;

use nalgebra::{Point3, Quaternion, UnitQuaternion, Vector3};
use serde_json::Value;
use support::*;
use tasks::mcap_export::{sha256_hex, write_recording, McapOptions, Recording, RecordingInfo};
use tasks::validate::{validate_with_plan, ValidateOptions};

fn info() -> RecordingInfo {
    let path = repo_root().join("scenes/clinic.yaml");
    RecordingInfo {
        scene: "scenes/clinic.yaml".into(),
        scene_sha256: sha256_hex(&std::fs::read(path).expect("the clinic scene")),
        head: None,
        seed: 0,
        version: "9.9.9-test".into(),
        task: "grasp,insert,sample,retract,tube,break,release,park".into(),
    }
}

/// Writes the clinic's recording as `run` does (with the plan's rules); returns its bytes.
fn clinic_recording(tag: &str, options: &McapOptions) -> Vec<u8> {
    let (planner, procedure) = planned_clinic();
    let dir = temp_dir(tag);
    let path = dir.join("procedure.mcap");
    let recording = Recording {
        scene: planner.scene(),
        schedule: &procedure.schedule,
        events: &procedure.events,
        rules: Some((planner.collision(), &procedure.phases)),
    };
    write_recording(&path, &recording, options).expect("export");
    let bytes = std::fs::read(&path).expect("the file exists");
    let _ = std::fs::remove_dir_all(&dir);
    bytes
}

/// The default recording with the metadata, written once per binary, and its messages.
fn recording() -> &'static (Vec<u8>, Vec<Read>) {
    static R: OnceLock<(Vec<u8>, Vec<Read>)> = OnceLock::new();
    R.get_or_init(|| {
        let bytes = clinic_recording("default", &McapOptions { info: Some(info()), ..McapOptions::default() });
        let messages = read_messages(&bytes);
        (bytes, messages)
    })
}

fn entity<'a>(update: &'a Value, id: &str) -> Option<&'a Value> {
    update["entities"].as_array().unwrap().iter().find(|e| e["id"] == id)
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// The bound: the clinic's 51 s procedure in at most 4 MB (it was 19,764,891 bytes
/// before the body was drawn as lines, the 3D topics sent at 30 Hz and geometry rounded to
/// 1 µm), and every message still valid.
#[test]
fn the_clinic_recording_is_at_most_4_mb_and_every_message_validates() {
    let (bytes, messages) = recording();
    let mut per_topic = BTreeMap::<String, (u64, u64)>::new();
    for m in messages {
        let e = per_topic.entry(m.topic.clone()).or_default();
        e.0 += 1;
        e.1 += serde_json::to_vec(&m.json).expect("json").len() as u64;
    }
    eprintln!("clinic recording: {} bytes; per topic (messages, JSON bytes): {per_topic:?}", bytes.len());
    assert!(bytes.len() <= 4_000_000, "{} bytes", bytes.len());
    let mut schemas = MessageSchemas::new();
    schemas.validate_all(messages);
    // Every topic has messages here, so every schema was used; and our own schemas reject.
    assert_eq!(per_topic.len(), 10, "{per_topic:?}");
    for (topic, field) in [("/clearance", "margin_mm"), ("/swab/tip_speed", "in_mouth_zone"), ("/phase", "since_s")] {
        let m = on(messages, topic)[0];
        let mut broken = m.json.clone();
        broken.as_object_mut().unwrap().remove(field);
        assert!(schemas.check(m, &broken).is_err(), "{topic} without {field} validates");
    }
}

/// `/tf` and `/scene` at about 30 Hz, never more than a slot apart; the data topics at every
/// row (100 Hz), the motion topics at every motion.
#[test]
fn the_3d_topics_are_at_the_display_rate_and_the_data_at_every_row() {
    let (_, procedure) = planned_clinic();
    let (_, messages) = recording();
    let rows = procedure.schedule.rows.len();
    for topic in ["/tool", "/robot/angles", "/robot/cables"] {
        assert_eq!(on(messages, topic).len(), rows, "{topic}");
    }
    for topic in ["/clearance", "/swab/tip_speed"] {
        assert_eq!(on(messages, topic).len(), rows - 1, "{topic}");
    }
    let scene: Vec<u64> = on(messages, "/scene").iter().map(|m| m.log_time).collect();
    let tf: Vec<u64> = on(messages, "/tf").iter().map(|m| m.log_time).collect();
    assert_eq!(scene, tf);
    let duration = procedure.schedule.duration();
    // One per 1/30 s slot, the last row, and the rows where the swab changes hands (3 events,
    // and the start of the bend).
    let slots = (duration * 30.0).floor() as usize + 1;
    assert!(scene.len() >= slots && scene.len() <= slots + 5, "{} for {slots} slots", scene.len());
    for w in scene.windows(2) {
        // Rows are 10 ms apart: a slot of 33.3 ms starts at most 10 ms after its first row.
        assert!(w[1] - w[0] <= 40_000_000, "{} ns between frames", w[1] - w[0]);
    }
    assert_eq!(scene[0], 0);
    assert_eq!(*scene.last().unwrap(), on(messages, "/tool").last().unwrap().log_time);
}

/// An axis segment of a drawn cylinder: its ends (m) and radius (m).
fn cylinder_axis(c: &Value) -> (Point3<f64>, Point3<f64>, f64) {
    let p = &c["pose"]["position"];
    let q = &c["pose"]["orientation"];
    let rot = UnitQuaternion::from_quaternion(Quaternion::new(f(&q["w"]), f(&q["x"]), f(&q["y"]), f(&q["z"])));
    let centre = Point3::new(f(&p["x"]), f(&p["y"]), f(&p["z"]));
    let half = rot * Vector3::z() * (f(&c["size"]["z"]) / 2.0);
    (centre - half, centre + half, f(&c["size"]["x"]) / 2.0)
}

/// The broken swab as the planner models it (steps/break_off.rs): from the moment the bend
/// starts (the first `break_handle` row: only the handle part held, the tip part left where the
/// lean put it) the piece is drawn in the tube's bore, at every frame to the end, exactly where
/// the planner left it; the tool carries only the handle part. Before the fix the piece
/// appeared only at the `break` event (41.51 s, the end of the bend) at the bent pose, 39 mm
/// off the tube's axis, and the whole rigid swab swept through the tube's wall during the bend.
#[test]
fn the_broken_piece_stays_in_the_tubes_bore_from_the_bend_on() {
    let (planner, procedure) = planned_clinic();
    let (_, messages) = recording();
    let scene = planner.scene();
    let angles = on(messages, "/robot/angles");
    let first_handle =
        angles.iter().position(|m| m.json["step"] == "break_handle").expect("the bend holds the handle only");
    // The piece is left at the row the bend starts from.
    let left_at = angles[first_handle - 1].log_time;
    let tube = &scene.tube;
    let tube_from_world = tube.world_from_tube.inverse();
    let swab = &scene.swab;
    // Where the planner left it: the break step's tip part, break point to tip end (mm).
    let br = procedure.steps.iter().find(|m| m.plan.step.kind().name() == "break").expect("break");
    let (b, e) = br.plan.left_in_tube.expect("the tip part");
    let mut frames = 0;
    for m in on(messages, "/scene") {
        let piece = entity(&m.json, "swab_piece");
        if m.log_time < left_at {
            assert!(piece.is_none(), "a piece before the bend, at {} ns", m.log_time);
            continue;
        }
        frames += 1;
        let piece = piece.unwrap_or_else(|| panic!("no piece at {} ns", m.log_time));
        let cylinders = piece["cylinders"].as_array().unwrap();
        assert_eq!(cylinders.len(), 2, "shaft and tip");
        let mut axis_points = Vec::new();
        for c in cylinders {
            let (a, z, r) = cylinder_axis(c);
            for k in 0..=10 {
                let p = a + (z - a) * (k as f64 / 10.0);
                axis_points.push((p * 1000.0, r * 1000.0));
            }
        }
        for (p, r) in &axis_points {
            // In the tube's frame (z along its axis from its base): within the bore's radius,
            // not above the rim, not into the bottom; 1 µm of rounding allowed.
            let local = tube_from_world * p;
            let radial = (local.x * local.x + local.y * local.y).sqrt();
            let at = m.log_time;
            assert!(radial + r <= tube.inner_radius + 1e-3, "at {at} ns: {radial:.3} + {r} mm off the axis");
            assert!(local.z <= tube.height + 1e-3, "at {at} ns: {:.3} mm above the rim", local.z - tube.height);
            assert!(local.z - r >= tube.bottom_thickness, "at {at} ns: into the bottom");
        }
        // Exactly the planner's tip part: its ends are the break point and the tip end.
        let (first, last) = (axis_points[0].0, axis_points[axis_points.len() - 1].0);
        assert!((first - b).norm() < 2e-3 && (last - e).norm() < 2e-3, "at {} ns: {first} → {last}", m.log_time);
        // On the tool, the handle part only (73 mm of the 153 mm swab).
        if let Some(on_tool) = entity(&m.json, "swab") {
            let length: f64 = on_tool["cylinders"].as_array().unwrap().iter().map(|c| f(&c["size"]["z"])).sum();
            assert!((length * 1000.0 - (swab.length - swab.break_point)).abs() < 1e-3, "{length} m on the tool");
        }
    }
    // From 38.49 s to the end at 30 Hz.
    assert!(frames > 300, "{frames} frames with the piece");
}

/// The metadata record `swabplan`, read back with the mcap crate.
#[test]
fn the_metadata_record_says_where_the_recording_comes_from() {
    let (bytes, _) = recording();
    let summary = mcap::Summary::read(bytes).expect("readable").expect("a summary section");
    assert_eq!(summary.metadata_indexes.len(), 1);
    let index = &summary.metadata_indexes[0];
    assert_eq!(index.name, "swabplan");
    let record = mcap::read::metadata(bytes, index).expect("the metadata record");
    let expected: BTreeMap<String, String> = [
        ("scene", "scenes/clinic.yaml".to_string()),
        ("scene_sha256", info().scene_sha256),
        ("seed", "0".to_string()),
        ("version", "9.9.9-test".to_string()),
        ("task", "grasp,insert,sample,retract,tube,break,release,park".to_string()),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect();
    assert_eq!(record.metadata, expected);
    assert_eq!(info().scene_sha256.len(), 64);
    // The hash is SHA-256: FIPS 180-2's test vector.
    assert_eq!(sha256_hex(b"abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    // Without the info, no record.
    let plain = clinic_recording("no-info", &McapOptions::default());
    let summary = mcap::Summary::read(&plain).expect("readable").expect("a summary section");
    assert!(summary.metadata_indexes.is_empty());
}

/// `/phase`: one message at the first row of every phase (as the rows' `step` fields say), and
/// one with each static scene, naming the phase the rows are in and since when.
#[test]
fn the_phase_topic_marks_every_phase_change_and_each_static_scene() {
    let (_, messages) = recording();
    let angles = on(messages, "/robot/angles");
    let mut changes = Vec::new();
    for (i, m) in angles.iter().enumerate() {
        if i == 0 || m.json["step"] != angles[i - 1].json["step"] {
            changes.push((m.log_time, m.json["step"].as_str().unwrap().to_string()));
        }
    }
    let statics: BTreeSet<u64> =
        on(messages, "/scene").iter().filter(|m| entity(&m.json, "scene/tube").is_some()).map(|m| m.log_time).collect();
    assert!(statics.len() >= 51, "the static scene every second: {}", statics.len());
    let phases = on(messages, "/phase");
    let at_changes: Vec<(u64, String)> = phases
        .iter()
        .filter(|m| (f(&m.json["since_s"]) * 1e9).round() as u64 == m.log_time)
        .map(|m| (m.log_time, m.json["phase"].as_str().unwrap().to_string()))
        .collect();
    assert_eq!(at_changes, changes);
    let kinds: Vec<&str> = changes.iter().map(|(_, p)| p.as_str()).collect();
    assert!(kinds.starts_with(&["grasp", "grasp_lift", "insert"]), "{kinds:?}");
    assert!(kinds.contains(&"break_handle") && kinds.ends_with(&["release_handle", "park"]), "{kinds:?}");
    let mut times: BTreeSet<u64> = changes.iter().map(|(t, _)| *t).collect();
    times.extend(&statics);
    assert_eq!(phases.iter().map(|m| m.log_time).collect::<BTreeSet<_>>(), times);
    assert_eq!(phases.len(), times.len(), "one message per time");
    // Each names the phase of its row and the step it belongs to.
    for p in &phases {
        let row = angles.iter().find(|a| a.log_time == p.log_time).expect("a row");
        assert_eq!(p.json["phase"], row.json["step"]);
        let phase = p.json["phase"].as_str().unwrap();
        let step = p.json["step"].as_str().unwrap();
        assert!(phase == step || phase == "grasp_lift" && step == "grasp" || phase == format!("{step}_handle"));
    }
}

/// `/clearance` is the validator's measure: its smallest value is `validate`'s smallest
/// clearance, every motion keeps its margin except where contact is allowed, and the margin is
/// the scene's. `/swab/tip_speed` is the far end's speed, recomputed here from the `/tool`
/// poses in the file and the swab's geometry (the whole swab is held while sampling).
#[test]
fn clearance_and_tip_speed_over_time() {
    let (planner, procedure) = planned_clinic();
    let (_, messages) = recording();
    let clearance = on(messages, "/clearance");
    let report = validate_with_plan(
        planner.scene(),
        planner.collision(),
        procedure,
        &procedure.schedule,
        &ValidateOptions::default(),
    )
    .expect("validates");
    let smallest = clearance.iter().map(|m| f(&m.json["clearance_mm"])).fold(f64::INFINITY, f64::min);
    assert_eq!(Some(smallest), report.summary.min_clearance.map(|m| m.mm));
    let margin = planner.scene().margin;
    for m in &clearance {
        assert_eq!(f(&m.json["margin_mm"]), margin);
        assert!(f(&m.json["clearance_mm"]) >= margin, "{}: {}", m.log_time, m.json);
    }
    let speeds = on(messages, "/swab/tip_speed");
    let tool = on(messages, "/tool");
    let swab = &planner.scene().swab;
    let end = |m: &Read| {
        let p = &m.json["pose"]["position"];
        let q = &m.json["pose"]["orientation"];
        let rot = UnitQuaternion::from_quaternion(Quaternion::new(f(&q["w"]), f(&q["x"]), f(&q["y"]), f(&q["z"])));
        let world_from_tool = nalgebra::Isometry3::from_parts(
            nalgebra::Translation3::new(f(&p["x"]) * 1000.0, f(&p["y"]) * 1000.0, f(&p["z"]) * 1000.0),
            rot,
        );
        world_from_tool * swab.tool_from_swab * Point3::new(0.0, 0.0, swab.length)
    };
    let mut in_zone = 0;
    let mut checked = 0;
    for (k, s) in speeds.iter().enumerate() {
        assert_eq!(s.log_time, tool[k + 1].log_time, "the motion ending at row {}", k + 1);
        let cap = f(&s.json["cap_mm_s"]);
        assert_eq!(cap, 20.0);
        if s.json["in_mouth_zone"] == true {
            in_zone += 1;
            assert!(f(&s.json["speed_mm_s"]) <= cap * (1.0 + 1e-6), "{}", s.json);
        }
        if s.json["step"] == "sample" {
            let dt = (tool[k + 1].log_time - tool[k].log_time) as f64 * 1e-9;
            let v = (end(tool[k + 1]) - end(tool[k])).norm() / dt;
            // Positions to 1 µm, orientations to 1e-6 (0.15 µm at the swab's 153 mm): 0.4 mm/s.
            assert!((v - f(&s.json["speed_mm_s"])).abs() < 0.4, "{v} vs {}", s.json);
            checked += 1;
        }
    }
    assert!(in_zone > 100 && checked > 100, "{in_zone} in the zone, {checked} sampled");
    assert_eq!(report.summary.peak_mouth_speed.map(|p| p.value), {
        let peak = speeds.iter().filter(|s| s.json["in_mouth_zone"] == true).map(|s| f(&s.json["speed_mm_s"]));
        peak.reduce(f64::max)
    });
}

/// Topics a layout's paths name: a string starting with `/` up to the first `.`, `[` or `{`.
fn named_topics(v: &Value, out: &mut BTreeSet<String>) {
    match v {
        Value::String(s) if s.starts_with('/') => {
            let end = s.find(['.', '[', '{']).unwrap_or(s.len());
            out.insert(s[..end].to_string());
        }
        Value::Array(a) => a.iter().for_each(|x| named_topics(x, out)),
        Value::Object(o) => {
            for (k, x) in o {
                if k.starts_with('/') {
                    out.insert(k.clone());
                }
                named_topics(x, out);
            }
        }
        _ => {}
    }
}

/// The shipped layout (scenes/foxglove-layout.json) is JSON with the panels the README names,
/// and every topic it names is one the recording has.
#[test]
fn the_foxglove_layout_names_only_topics_the_recording_has() {
    let (bytes, _) = recording();
    let text = std::fs::read_to_string(repo_root().join("scenes/foxglove-layout.json")).expect("the layout");
    let layout: Value = serde_json::from_str(&text).expect("the layout is JSON");
    let panels = layout["configById"].as_object().expect("configById");
    for kind in ["3D!", "Plot!", "RawMessages!"] {
        assert!(panels.keys().any(|k| k.starts_with(kind)), "no {kind} panel");
    }
    let mut named = BTreeSet::new();
    named_topics(&layout, &mut named);
    let summary = mcap::Summary::read(bytes).expect("readable").expect("a summary");
    let have: BTreeSet<String> = summary.channels.values().map(|c| c.topic.clone()).collect();
    for topic in ["/scene", "/robot/cables", "/robot/angles", "/events", "/clearance"] {
        assert!(named.contains(topic), "the layout does not show {topic}: {named:?}");
    }
    let unknown: Vec<&String> = named.difference(&have).collect();
    assert!(unknown.is_empty(), "the layout names topics the recording lacks: {unknown:?}");
}
