//! Shared by the tests: a small hand-made schedule over scenes/clinic.yaml, a unique temporary
//! directory and reading an exported file back (the `mcap_*` tests); the clinic procedure
//! planned once per test binary ([`planned_clinic`]).

#![allow(dead_code)] // each test file uses a different part

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use kinematics::cable_map::cable_lengths;
use planner::scene::StepKind;
use planner::scene::{load_scene, Scene};
use tasks::mcap_export::{Event, EventKind};
use tasks::schedule::{Schedule, ScheduleRow};
use tasks::sequencer::Phase;

pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The clinic scene's planner and its procedure (default options), planned once per binary.
pub fn planned_clinic() -> &'static (tasks::Planner, tasks::sequencer::Procedure) {
    static P: std::sync::OnceLock<(tasks::Planner, tasks::sequencer::Procedure)> = std::sync::OnceLock::new();
    P.get_or_init(|| {
        let planner = tasks::Planner::load(repo_root().join("scenes/clinic.yaml")).unwrap_or_else(|e| panic!("{e}"));
        let procedure =
            planner.plan(&tasks::sequencer::SequenceOptions::default()).unwrap_or_else(|f| panic!("{}", f.error));
        (planner, procedure)
    })
}

pub fn clinic() -> Scene {
    load_scene(repo_root().join("scenes/clinic.yaml")).expect("scenes/clinic.yaml loads")
}

/// Row times (s): 0, 0.5, ..., 2.5.
pub const TIMES: [f64; 6] = [0.0, 0.5, 1.0, 1.5, 2.0, 2.5];

/// The angles of row `i` (rad): a slow bend of every section, well inside the limits.
pub fn angles(i: usize) -> Vec<f64> {
    let k = i as f64 / 5.0;
    vec![0.3 * k, -0.2 * k, 0.25 * k, 0.1 * k]
}

/// Six rows, stage 0, cable lengths from the cable map.
pub fn schedule(scene: &Scene) -> Schedule {
    let robot = &scene.robot;
    let rows = TIMES
        .iter()
        .enumerate()
        .map(|(i, &t)| {
            let a = angles(i);
            ScheduleRow {
                t,
                step: Some(if t < 1.0 { Phase::Step(StepKind::Grasp) } else { Phase::Step(StepKind::Insert) }),
                cables: cable_lengths(robot, &a).unwrap(),
                angles: a,
                stage: Some(0.0),
            }
        })
        .collect();
    Schedule {
        cable_names: robot.cables().iter().map(|c| c.name.clone()).collect(),
        has_stage: true,
        has_step: true,
        rows,
    }
}

/// suction_on at 0.5 s, break at 1.5 s, suction_off at 2.0 s (given out of order on purpose).
pub fn events() -> Vec<Event> {
    vec![
        Event { kind: EventKind::Break, t: 1.5, description: "at the tube's rim".into() },
        Event { kind: EventKind::SuctionOn, t: 0.5, description: "swab gripped".into() },
        Event { kind: EventKind::SuctionOff, t: 2.0, description: "handle released".into() },
    ]
}

/// A fresh, empty directory under the system temp dir.
pub fn temp_dir(tag: &str) -> PathBuf {
    static N: AtomicUsize = AtomicUsize::new(0);
    let d = std::env::temp_dir().join(format!(
        "swabplan-mcap-{tag}-{}-{}",
        std::process::id(),
        N.fetch_add(1, Ordering::Relaxed)
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

/// One message read back.
pub struct Read {
    pub topic: String,
    pub schema_name: String,
    pub schema_encoding: String,
    pub message_encoding: String,
    pub schema: Vec<u8>,
    pub log_time: u64,
    pub publish_time: u64,
    pub sequence: u32,
    pub json: serde_json::Value,
}

/// Every message of the file, in file order.
pub fn read_messages(bytes: &[u8]) -> Vec<Read> {
    mcap::MessageStream::new(bytes)
        .expect("an MCAP file")
        .map(|m| {
            let m = m.expect("a readable message");
            let schema = m.channel.schema.as_ref().expect("every channel has a schema");
            Read {
                topic: m.channel.topic.clone(),
                schema_name: schema.name.clone(),
                schema_encoding: schema.encoding.clone(),
                message_encoding: m.channel.message_encoding.clone(),
                schema: schema.data.to_vec(),
                log_time: m.log_time,
                publish_time: m.publish_time,
                sequence: m.sequence,
                json: serde_json::from_slice(&m.data).expect("a JSON message"),
            }
        })
        .collect()
}

/// Only the messages of `topic`.
pub fn on<'a>(messages: &'a [Read], topic: &str) -> Vec<&'a Read> {
    messages.iter().filter(|m| m.topic == topic).collect()
}

/// Foxglove's reference JSON schemas (`../shared/reference/foxglove-jsonschema`); fails, not
/// skips, without them: the export would not be checked at all.
pub fn reference_schema_dir() -> PathBuf {
    let dir = repo_root().join("../shared/reference/foxglove-jsonschema");
    assert!(
        dir.join("SceneUpdate.json").is_file(),
        "Foxglove's reference JSON schemas are missing at {}",
        dir.display()
    );
    dir
}

/// The schemas of a recording's messages, compiled once per schema name: `foxglove.*` from
/// Foxglove's reference files (not the crate's copies, which must equal them byte for byte),
/// `swabplan.*` from the schema stored in the file.
pub struct MessageSchemas {
    schemas: boon::Schemas,
    compiler: boon::Compiler,
    index: std::collections::BTreeMap<String, boon::SchemaIndex>,
}

impl MessageSchemas {
    pub fn new() -> Self {
        let mut compiler = boon::Compiler::new();
        compiler.set_default_draft(boon::Draft::V2020_12);
        Self { schemas: boon::Schemas::new(), compiler, index: Default::default() }
    }

    /// The compiled schema of `m`'s channel.
    pub fn of(&mut self, m: &Read) -> boon::SchemaIndex {
        if let Some(i) = self.index.get(&m.schema_name) {
            return *i;
        }
        let index = match m.schema_name.strip_prefix("foxglove.") {
            Some(short) => {
                let file = reference_schema_dir().join(format!("{short}.json"));
                let text = std::fs::read(&file).expect("reference schema");
                assert_eq!(m.schema, text, "{}: the schema in the file differs from {}", m.schema_name, file.display());
                self.compiler.compile(file.to_str().expect("utf-8 path"), &mut self.schemas).expect("compiles")
            }
            None => {
                let url = format!("urn:swabplan:{}", m.schema_name);
                let doc: serde_json::Value = serde_json::from_slice(&m.schema).expect("schema is JSON");
                self.compiler.add_resource(&url, doc).expect("resource");
                self.compiler.compile(&url, &mut self.schemas).expect("compiles")
            }
        };
        self.index.insert(m.schema_name.clone(), index);
        index
    }

    /// Whether `json` validates against the schema of `m`'s channel.
    pub fn check(&mut self, m: &Read, json: &serde_json::Value) -> Result<(), String> {
        let index = self.of(m);
        self.schemas.validate(json, index).map_err(|e| format!("{e:#}"))
    }

    /// Panics at the first message of `messages` that does not validate.
    pub fn validate_all(&mut self, messages: &[Read]) {
        for m in messages {
            if let Err(e) = self.check(m, &m.json) {
                panic!("{} message at {} ns does not validate: {e}", m.topic, m.log_time);
            }
        }
    }
}
