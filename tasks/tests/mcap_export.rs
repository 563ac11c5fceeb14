//! The MCAP export read back with the mcap crate: channels, schemas, counts, time order,
//! summary, schema validity of every message, units, the swab's phases and determinism.

mod support;

use std::collections::BTreeMap;
use std::path::PathBuf;

use kinematics::forward;
use serde_json::Value;
use support::*;
use tasks::mcap_export::{write_mcap, McapOptions};

/// Writes the standard fixture; returns the file's bytes and the summary.
fn export(tag: &str, options: &McapOptions) -> (Vec<u8>, tasks::mcap_export::McapSummary) {
    let scene = clinic();
    let dir = temp_dir(tag);
    let path = dir.join("run.mcap");
    let summary = write_mcap(&path, &scene, &schedule(&scene), &events(), options).expect("export");
    let bytes = std::fs::read(&path).expect("the file exists");
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(summary.bytes, bytes.len() as u64);
    (bytes, summary)
}

const EXPECTED: [(&str, &str); 6] = [
    ("/tf", "foxglove.FrameTransforms"),
    ("/scene", "foxglove.SceneUpdate"),
    ("/tool", "foxglove.PoseInFrame"),
    ("/robot/angles", "swabplan.Angles"),
    ("/robot/cables", "swabplan.Cables"),
    ("/events", "swabplan.Event"),
];

#[test]
fn channels_have_their_schemas_and_json_encodings() {
    let (bytes, _) = export("channels", &McapOptions::default());
    let summary = mcap::Summary::read(&bytes).expect("readable summary").expect("a summary section");
    let mut channels: Vec<(String, String, String, String)> = summary
        .channels
        .values()
        .map(|c| {
            let s = c.schema.as_ref().expect("schema");
            (c.topic.clone(), s.name.clone(), s.encoding.clone(), c.message_encoding.clone())
        })
        .collect();
    channels.sort();
    // `/swab/contact` is registered whatever the schedule (this one touches nothing: no message).
    let mut expected: Vec<_> = EXPECTED
        .iter()
        .chain(&[("/swab/contact", "swabplan.Contact")])
        .map(|(t, s)| (t.to_string(), s.to_string(), "jsonschema".to_string(), "json".to_string()))
        .collect();
    expected.sort();
    assert_eq!(channels, expected);
}

#[test]
fn message_counts_per_channel() {
    let (bytes, summary) = export("counts", &McapOptions::default());
    let messages = read_messages(&bytes);
    let rows = TIMES.len() as u64;
    let expected: BTreeMap<String, u64> = [
        ("/tf", rows),
        ("/scene", rows),
        ("/tool", rows),
        ("/robot/angles", rows),
        ("/robot/cables", rows),
        ("/events", 3),
    ]
    .into_iter()
    .map(|(t, n)| (t.to_string(), n))
    .collect();
    let mut got = BTreeMap::new();
    for m in &messages {
        *got.entry(m.topic.clone()).or_insert(0u64) += 1;
    }
    assert_eq!(got, expected);
    // The summary counts every channel, `/swab/contact` too (this schedule touches nothing).
    let mut every = expected.clone();
    every.insert("/swab/contact".to_string(), 0);
    assert_eq!(summary.messages, every);
    assert_eq!(summary.message_count, 5 * rows + 3);
    // Sequence numbers count per channel from 0.
    for (topic, _) in EXPECTED {
        let seq: Vec<u32> = on(&messages, topic).iter().map(|m| m.sequence).collect();
        assert_eq!(seq, (0..seq.len() as u32).collect::<Vec<_>>(), "{topic}");
    }
}

#[test]
fn log_times_start_at_zero_and_never_decrease() {
    let (bytes, summary) = export("order", &McapOptions::default());
    let messages = read_messages(&bytes);
    assert_eq!(messages[0].log_time, 0);
    for w in messages.windows(2) {
        assert!(w[0].log_time <= w[1].log_time, "{} then {}", w[0].log_time, w[1].log_time);
    }
    for m in &messages {
        assert_eq!(m.publish_time, m.log_time);
        // The message's own timestamp is the log time as {sec, nsec}.
        let ts = m.json.get("timestamp").or_else(|| m.json.pointer("/transforms/0/timestamp"));
        let ts = ts.or_else(|| m.json.pointer("/entities/0/timestamp")).expect("a timestamp");
        let ns = ts["sec"].as_u64().expect("sec") * 1_000_000_000 + ts["nsec"].as_u64().expect("nsec");
        assert_eq!(ns, m.log_time, "{}", m.topic);
    }
    let rows: Vec<u64> = on(&messages, "/tf").iter().map(|m| m.log_time).collect();
    assert_eq!(rows, TIMES.iter().map(|t| (t * 1e9).round() as u64).collect::<Vec<_>>());
    let events: Vec<(u64, String)> =
        on(&messages, "/events").iter().map(|m| (m.log_time, m.json["name"].as_str().unwrap().to_string())).collect();
    assert_eq!(
        events,
        vec![
            (500_000_000, "suction_on".to_string()),
            (1_500_000_000, "break".to_string()),
            (2_000_000_000, "suction_off".to_string())
        ]
    );
    assert_eq!((summary.start_time_ns, summary.end_time_ns), (0, 2_500_000_000));
}

#[test]
fn a_fixed_epoch_shifts_every_time() {
    let options = McapOptions { epoch_ns: 1_700_000_000_000_000_000, ..McapOptions::default() };
    let (bytes, _) = export("epoch", &options);
    let messages = read_messages(&bytes);
    assert_eq!(messages[0].log_time, options.epoch_ns);
    let tool = on(&messages, "/tool");
    assert_eq!(tool[1].json["timestamp"], serde_json::json!({"sec": 1_700_000_000u64, "nsec": 500_000_000u64}));
}

#[test]
fn summary_has_statistics_and_indexes() {
    let (bytes, _) = export("summary", &McapOptions::default());
    let summary = mcap::Summary::read(&bytes).expect("readable").expect("a summary section");
    let stats = summary.stats.clone().expect("statistics");
    assert_eq!(stats.message_count, 5 * TIMES.len() as u64 + 3);
    assert_eq!(stats.channel_count, 7);
    assert_eq!(stats.schema_count, 7);
    assert_eq!(stats.message_start_time, 0);
    assert_eq!(stats.message_end_time, 2_500_000_000);
    assert!(stats.chunk_count >= 1);
    assert_eq!(summary.chunk_indexes.len(), stats.chunk_count as usize);
    // Chunks carry message indexes: every message can be found through them.
    let mut indexed = 0;
    for chunk in &summary.chunk_indexes {
        for entries in summary.read_message_indexes(&bytes, chunk).expect("message indexes").values() {
            indexed += entries.len();
        }
    }
    assert_eq!(indexed as u64, stats.message_count);
}

fn reference_dir() -> PathBuf {
    let dir = repo_root().join("../shared/reference/foxglove-jsonschema");
    // Fail, not skip: without the reference schemas the export is not checked at all.
    assert!(
        dir.join("SceneUpdate.json").is_file(),
        "Foxglove's reference JSON schemas are missing at {}",
        dir.display()
    );
    dir
}

/// Every message validates: foxglove ones against Foxglove's reference schemas (not the
/// crate's copies), swabplan ones against the schema stored in the file.
#[test]
fn every_message_validates_against_its_schema() {
    let reference = reference_dir();
    let (bytes, _) = export("validate", &McapOptions::default());
    let messages = read_messages(&bytes);
    let mut compiler = boon::Compiler::new();
    compiler.set_default_draft(boon::Draft::V2020_12);
    let mut schemas = boon::Schemas::new();
    let mut compiled = BTreeMap::new();
    for (topic, name) in EXPECTED {
        let m = on(&messages, topic)[0];
        let index = match name.strip_prefix("foxglove.") {
            Some(short) => {
                let file = reference.join(format!("{short}.json"));
                let text = std::fs::read(&file).expect("reference schema");
                // The crate's copy is verbatim, so Foxglove reads what its readers expect.
                assert_eq!(m.schema, text, "{name}: the schema in the file differs from {}", file.display());
                compiler.compile(file.to_str().expect("utf-8 path"), &mut schemas).expect("compiles")
            }
            None => {
                let url = format!("urn:swabplan:{name}");
                let doc: Value = serde_json::from_slice(&m.schema).expect("schema is JSON");
                compiler.add_resource(&url, doc).expect("resource");
                compiler.compile(&url, &mut schemas).expect("compiles")
            }
        };
        compiled.insert(topic.to_string(), index);
    }
    for m in &messages {
        let index = compiled[&m.topic];
        if let Err(e) = schemas.validate(&m.json, index) {
            panic!("{} message at {} ns does not validate: {e:#}", m.topic, m.log_time);
        }
    }
    // The validator does reject: a SceneEntity without its required `cylinders` array.
    let mut broken = on(&messages, "/scene")[0].json.clone();
    broken["entities"][0].as_object_mut().unwrap().remove("cylinders");
    assert!(schemas.validate(&broken, compiled["/scene"]).is_err());
    // Every primitive kind the export draws appears somewhere, so the validation covered it.
    let scene = on(&messages, "/scene");
    for kind in ["cubes", "spheres", "cylinders", "triangles"] {
        assert!(
            scene.iter().any(|m| m.json["entities"]
                .as_array()
                .unwrap()
                .iter()
                .any(|e| !e[kind].as_array().unwrap().is_empty())),
            "no {kind} drawn"
        );
    }
}

#[test]
fn positions_are_in_metres() {
    let scene = clinic();
    let (bytes, _) = export("units", &McapOptions::default());
    let messages = read_messages(&bytes);
    let tool = on(&messages, "/tool");
    let tf = on(&messages, "/tf");
    for (i, (t, f)) in tool.iter().zip(&tf).enumerate() {
        let world_from_base = scene.world_from_base_at(0.0);
        let base_from_tool = forward::base_from_tool(&scene.robot, &angles(i)).expect("the robot has a tool");
        let expected = (world_from_base * base_from_tool).translation.vector / 1000.0;
        let p = &t.json["pose"]["position"];
        let got = [p["x"].as_f64().unwrap(), p["y"].as_f64().unwrap(), p["z"].as_f64().unwrap()];
        for k in 0..3 {
            assert!((got[k] - expected[k]).abs() < 1e-12, "row {i}: {got:?} vs {expected:?} m");
        }
        assert_eq!(t.json["frame_id"], "world");
        // world → base is the platform in metres (about 1.3 m up), base → tip 0.248 m straight.
        let w = &f.json["transforms"][0];
        assert_eq!((w["parent_frame_id"].as_str(), w["child_frame_id"].as_str()), (Some("world"), Some("base")));
        assert!((w["translation"]["z"].as_f64().unwrap() - world_from_base.translation.z / 1000.0).abs() < 1e-12);
    }
    let straight_tip =
        tf[0].json["transforms"].as_array().unwrap().iter().find(|t| t["child_frame_id"] == "tip").expect("base → tip")
            ["translation"]["z"]
            .as_f64()
            .unwrap();
    assert!((straight_tip - 0.248).abs() < 1e-9, "{straight_tip}");
}

#[test]
fn tf_tree_names_every_frame() {
    let (bytes, _) = export("tf", &McapOptions::default());
    let messages = read_messages(&bytes);
    let frames: Vec<(String, String)> = on(&messages, "/tf")[0].json["transforms"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| (t["parent_frame_id"].as_str().unwrap().into(), t["child_frame_id"].as_str().unwrap().into()))
        .collect();
    let pair = |a: &str, b: &str| (a.to_string(), b.to_string());
    assert_eq!(
        frames,
        vec![
            pair("world", "base"),
            pair("base", "section1_end"),
            pair("base", "section2_end"),
            pair("base", "section3_end"),
            pair("base", "section4_end"),
            pair("base", "tip"),
            pair("tip", "tool"),
        ]
    );
}

fn entity<'a>(update: &'a Value, id: &str) -> Option<&'a Value> {
    update["entities"].as_array().unwrap().iter().find(|e| e["id"] == id)
}

#[test]
fn static_scene_is_sent_first_and_resent_at_the_period() {
    let (bytes, _) = export("static", &McapOptions::default());
    let messages = read_messages(&bytes);
    let scene = on(&messages, "/scene");
    let with_static: Vec<u64> =
        scene.iter().filter(|m| entity(&m.json, "scene/posterior_wall").is_some()).map(|m| m.log_time).collect();
    // Rows every 0.5 s, period 1 s.
    assert_eq!(with_static, vec![0, 1_000_000_000, 2_000_000_000]);
    let first = &scene[0].json;
    for id in ["scene/holder", "scene/tube", "scene/table", "scene/tonsil_left", "scene/patient_torso", "robot", "swab"]
    {
        let e = entity(first, id).unwrap_or_else(|| panic!("no entity {id}"));
        assert_eq!(e["frame_id"], "world");
        assert_eq!(e["lifetime"], serde_json::json!({"sec": 0, "nsec": 0}), "{id} stays until replaced");
    }
    // Every row redraws the robot.
    assert!(scene.iter().all(|m| entity(&m.json, "robot").is_some()));

    let once = McapOptions { static_period: None, ..McapOptions::default() };
    let (bytes, _) = export("static-once", &once);
    let messages = read_messages(&bytes);
    let n = on(&messages, "/scene").iter().filter(|m| entity(&m.json, "scene/holder").is_some()).count();
    assert_eq!(n, 1);
}

/// The swab: in the holder before suction_on, on the tool between suction_on and suction_off,
/// broken (a piece left behind) after the break, left at the release point after suction_off.
#[test]
fn swab_follows_the_suction_and_break_events() {
    let scene = clinic();
    let (bytes, _) = export("swab", &McapOptions::default());
    let messages = read_messages(&bytes);
    let scene_msgs = on(&messages, "/scene");
    let tools = on(&messages, "/tool");
    let phase = |m: &Value| entity(m, "swab").map(|e| e["metadata"][0]["value"].as_str().unwrap().to_string());
    let phases: Vec<Option<String>> = scene_msgs.iter().map(|m| phase(&m.json)).collect();
    let s = |p: &str| Some(p.to_string());
    // Rows at 0, 0.5, 1, 1.5, 2, 2.5 s; events at 0.5, 1.5, 2.0 s take effect at their row.
    assert_eq!(phases, vec![s("in_holder"), s("held"), s("held"), s("held"), s("released"), s("released")]);
    let pieces: Vec<bool> = scene_msgs.iter().map(|m| entity(&m.json, "swab_piece").is_some()).collect();
    assert_eq!(pieces, vec![false, false, false, true, true, true]);

    let cyl_z = |m: &Value, id: &str| -> Vec<f64> {
        entity(m, id).unwrap()["cylinders"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c["size"]["z"].as_f64().unwrap())
            .collect()
    };
    let sw = &scene.swab;
    // Whole swab before the break: shaft and tip; the handle alone after.
    let whole = cyl_z(&scene_msgs[2].json, "swab");
    assert!((whole.iter().sum::<f64>() - sw.length / 1000.0).abs() < 1e-12, "{whole:?}");
    let handle = cyl_z(&scene_msgs[3].json, "swab");
    assert!((handle.iter().sum::<f64>() - (sw.length - sw.break_point) / 1000.0).abs() < 1e-12, "{handle:?}");

    // Held: the swab's shaft centre is on the tool axis, grip_offset behind the tool.
    let held = entity(&scene_msgs[1].json, "swab").unwrap()["cylinders"][0]["pose"]["position"].clone();
    let tool = &tools[1].json["pose"];
    let dz = (sw.length - sw.tip_length) / 2.0 - sw.grip_offset;
    let q = &tool["orientation"];
    let rot = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
        q["w"].as_f64().unwrap(),
        q["x"].as_f64().unwrap(),
        q["y"].as_f64().unwrap(),
        q["z"].as_f64().unwrap(),
    ));
    let axis = rot * nalgebra::Vector3::z();
    for (k, c) in ["x", "y", "z"].iter().enumerate() {
        let expected = tool["position"][c].as_f64().unwrap() + axis[k] * dz / 1000.0;
        assert!((held[c].as_f64().unwrap() - expected).abs() < 1e-9, "{c}");
    }
    // In the holder: at the holder's swab frame.
    let waiting = entity(&scene_msgs[0].json, "swab").unwrap()["cylinders"][0]["pose"]["position"].clone();
    let expected = scene.holder.world_from_swab * nalgebra::Point3::new(0.0, 0.0, (sw.length - sw.tip_length) / 2.0);
    assert!((waiting["z"].as_f64().unwrap() - expected.z / 1000.0).abs() < 1e-9);
    // Released: it stays where the tool let it go (the suction_off row, 2.0 s).
    assert_eq!(
        entity(&scene_msgs[4].json, "swab").unwrap()["cylinders"],
        entity(&scene_msgs[5].json, "swab").unwrap()["cylinders"]
    );

    let hidden = McapOptions { hide_released_swab: true, ..McapOptions::default() };
    let (bytes, _) = export("swab-hidden", &hidden);
    let messages = read_messages(&bytes);
    let last = &on(&messages, "/scene")[5].json;
    assert!(entity(last, "swab").is_none());
    assert_eq!(last["deletions"][0]["id"], "swab");
}

#[test]
fn joint_space_channels_carry_the_schedule() {
    let scene = clinic();
    let sched = schedule(&scene);
    let (bytes, _) = export("joints", &McapOptions::default());
    let messages = read_messages(&bytes);
    for (i, (a, c)) in on(&messages, "/robot/angles").iter().zip(on(&messages, "/robot/cables")).enumerate() {
        let row = &sched.rows[i];
        let rad: Vec<f64> = a.json["angles_rad"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
        assert_eq!(rad, row.angles);
        let mm: Vec<f64> = c.json["lengths_mm"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
        assert_eq!(mm, row.cables);
        assert_eq!(c.json["names"].as_array().unwrap().len(), sched.cable_names.len());
        assert_eq!(a.json["step"], row.step.unwrap().to_string());
        assert_eq!(a.json["stage_mm"], 0.0);
    }
}

#[test]
fn same_input_gives_identical_bytes() {
    for options in [McapOptions::default(), McapOptions { compress: false, ..McapOptions::default() }] {
        let (a, _) = export("det-a", &options);
        let (b, _) = export("det-b", &options);
        assert!(a == b, "two exports differ (compress = {})", options.compress);
    }
}
