//! The MCAP export read back with the mcap crate: channels, schemas, counts, time order,
//! summary, schema validity of every message, units, the swab's phases and determinism.

mod support;

use std::collections::BTreeMap;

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

const EXPECTED: [(&str, &str); 7] = [
    ("/tf", "foxglove.FrameTransforms"),
    ("/scene", "foxglove.SceneUpdate"),
    ("/tool", "foxglove.PoseInFrame"),
    ("/robot/angles", "swabplan.Angles"),
    ("/robot/cables", "swabplan.Cables"),
    ("/events", "swabplan.Event"),
    ("/phase", "swabplan.Phase"),
];

/// Registered whatever the schedule, without messages here: this one touches nothing, and
/// without the plan's rules clearance and speed are not measured.
const EMPTY: [(&str, &str); 3] = [
    ("/swab/contact", "swabplan.Contact"),
    ("/clearance", "swabplan.Clearance"),
    ("/swab/tip_speed", "swabplan.TipSpeed"),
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
    let mut expected: Vec<_> = EXPECTED
        .iter()
        .chain(&EMPTY)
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
        // At the change to grasp (row 0) and insert (row 2), and with the static scene at
        // 0, 1 and 2 s (rows 0, 2, 4): rows 0, 2 and 4.
        ("/phase", 3),
    ]
    .into_iter()
    .map(|(t, n)| (t.to_string(), n))
    .collect();
    let mut got = BTreeMap::new();
    for m in &messages {
        *got.entry(m.topic.clone()).or_insert(0u64) += 1;
    }
    assert_eq!(got, expected);
    // The summary counts every channel, the empty ones too.
    let mut every = expected.clone();
    for (topic, _) in EMPTY {
        every.insert(topic.to_string(), 0);
    }
    assert_eq!(summary.messages, every);
    assert_eq!(summary.message_count, 5 * rows + 3 + 3);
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
    assert_eq!(stats.message_count, 5 * TIMES.len() as u64 + 3 + 3);
    assert_eq!(stats.channel_count, 10);
    assert_eq!(stats.schema_count, 10);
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

/// Every message validates: foxglove ones against Foxglove's reference schemas (not the
/// crate's copies), swabplan ones against the schema stored in the file.
#[test]
fn every_message_validates_against_its_schema() {
    let (bytes, _) = export("validate", &McapOptions::default());
    let messages = read_messages(&bytes);
    let mut schemas = MessageSchemas::new();
    schemas.validate_all(&messages);
    // The validator does reject: a SceneEntity without its required `cylinders` array.
    let first = on(&messages, "/scene")[0];
    let mut broken = first.json.clone();
    broken["entities"][0].as_object_mut().unwrap().remove("cylinders");
    assert!(schemas.check(first, &broken).is_err());
    // Every primitive kind the export draws appears somewhere, so the validation covered it.
    let scene = on(&messages, "/scene");
    for kind in ["cubes", "cylinders", "lines", "triangles"] {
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
            // Rounded to the nearest µm, so at most half a µm off, and a whole number of µm.
            assert!((got[k] - expected[k]).abs() <= 0.5e-6 + 1e-12, "row {i}: {got:?} vs {expected:?} m");
            let um = got[k] * 1e6;
            assert!((um - um.round()).abs() < 1e-6, "row {i}: {} m is not whole µm", got[k]);
        }
        assert_eq!(t.json["frame_id"], "world");
        // world → base is the platform in metres (about 1.3 m up), base → tip 0.248 m straight.
        let w = &f.json["transforms"][0];
        assert_eq!((w["parent_frame_id"].as_str(), w["child_frame_id"].as_str()), (Some("world"), Some("base")));
        assert!((w["translation"]["z"].as_f64().unwrap() - world_from_base.translation.z / 1000.0).abs() <= 0.5e-6);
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
        // Both positions rounded to 1 µm, the orientation to 1e-6.
        assert!((held[c].as_f64().unwrap() - expected).abs() < 1.2e-6, "{c}");
    }
    // In the holder: at the holder's swab frame.
    let waiting = entity(&scene_msgs[0].json, "swab").unwrap()["cylinders"][0]["pose"]["position"].clone();
    let expected = scene.holder.world_from_swab * nalgebra::Point3::new(0.0, 0.0, (sw.length - sw.tip_length) / 2.0);
    assert!((waiting["z"].as_f64().unwrap() - expected.z / 1000.0).abs() <= 0.5e-6);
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

/// The robot is drawn as thick lines along its backbone: the body strip starts at the base and
/// passes through every section's end (the forward kinematics, not the collision envelope that
/// drew it), as thick as the body (its radius plus at most the envelope's 0.25 mm chord
/// excess); the tool strip ends at the tool. Nothing else: no spheres or cylinders per row.
#[test]
fn the_robot_is_thick_lines_through_the_section_ends() {
    let scene = clinic();
    let robot = &scene.robot;
    let (bytes, _) = export("robot-lines", &McapOptions::default());
    let messages = read_messages(&bytes);
    let body_radius = robot.sections()[0].body_radius;
    assert!(robot.sections().iter().all(|s| s.body_radius == body_radius));
    let point = |v: &Value| {
        nalgebra::Point3::new(v["x"].as_f64().unwrap(), v["y"].as_f64().unwrap(), v["z"].as_f64().unwrap()) * 1000.0
    };
    for (i, m) in on(&messages, "/scene").iter().enumerate() {
        let e = entity(&m.json, "robot").expect("the robot");
        for kind in ["spheres", "cylinders", "cubes", "triangles"] {
            assert!(e[kind].as_array().unwrap().is_empty(), "row {i}: {kind}");
        }
        let lines = e["lines"].as_array().unwrap();
        // Body, tool, and the connectors over the body.
        assert_eq!(lines.len(), 3, "row {i}");
        let body: Vec<_> = lines[0]["points"].as_array().unwrap().iter().map(point).collect();
        assert_eq!(lines[0]["type"], 0, "a line strip");
        assert_eq!(lines[0]["scale_invariant"], false, "thickness in metres");
        let thickness = lines[0]["thickness"].as_f64().unwrap() * 1000.0;
        assert!(thickness >= 2.0 * body_radius && thickness <= 2.0 * (body_radius + 0.25) + 1e-3, "{thickness} mm");
        let world_from_base = scene.world_from_base_at(0.0);
        let near = |p: nalgebra::Point3<f64>| body.iter().any(|q| (q - p).norm() < 1e-3);
        assert!((body[0] - nalgebra::Point3::from(world_from_base.translation.vector)).norm() < 1e-3);
        for (k, f) in forward::section_frames(robot, &angles(i)).expect("frames").iter().enumerate() {
            let end = world_from_base * f.base_from_end * nalgebra::Point3::origin();
            assert!(near(end), "row {i}: section {} ends at {end}, not on the strip", k + 1);
        }
        let tool = lines[1]["points"].as_array().unwrap();
        let world_from_tool = world_from_base * forward::base_from_tool(robot, &angles(i)).expect("a tool");
        let tool_end = point(tool.last().unwrap());
        assert!((tool_end - nalgebra::Point3::from(world_from_tool.translation.vector)).norm() < 1e-3);
        assert_eq!(lines[2]["type"], 2, "the connectors as separate segments");
        assert_eq!(lines[2]["points"].as_array().unwrap().len(), 2 * robot.sections().len());
    }
}

/// Without a display rate, the 3D topics are written at every row; with one, a dense schedule
/// is thinned to one frame per slot while the data topics keep every row.
#[test]
fn the_display_rate_thins_only_the_3d_topics() {
    let scene = clinic();
    let mut dense = schedule(&scene);
    // 26 rows 10 ms apart (0 to 0.25 s): 8 slots of 1/30 s.
    let base = dense.rows[0].clone();
    dense.rows = (0..26).map(|k| tasks::schedule::ScheduleRow { t: k as f64 * 0.01, ..base.clone() }).collect();
    let dir = temp_dir("display");
    let path = dir.join("run.mcap");
    let count = |options: &McapOptions| {
        write_mcap(&path, &scene, &dense, &[], options).expect("export");
        let messages = read_messages(&std::fs::read(&path).expect("file"));
        let times = |t: &str| on(&messages, t).iter().map(|m| m.log_time / 10_000_000).collect::<Vec<_>>();
        (times("/scene"), times("/tf"), on(&messages, "/robot/angles").len())
    };
    let every = count(&McapOptions { display_rate: None, ..McapOptions::default() });
    assert_eq!(every.0, (0..26).collect::<Vec<_>>());
    assert_eq!(every.2, 26);
    let thinned = count(&McapOptions::default());
    // Slots start at 0, 33.3, 66.7, 100, 133.3, 166.7, 200, 233.3 ms: the first row in each
    // (0, 40, 70, 100, 140, 170, 200, 240 ms), and the last row (250 ms).
    assert_eq!(thinned.0, vec![0, 4, 7, 10, 14, 17, 20, 24, 25]);
    assert_eq!(thinned.1, thinned.0);
    assert_eq!(thinned.2, 26);
    let _ = std::fs::remove_dir_all(&dir);
}
