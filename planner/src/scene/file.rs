//! The scene file's top level (serde types). Field-by-field documentation: scenes/README.md.

use std::fmt;

use schemars::JsonSchema;
use serde::de::{MapAccess, Visitor};
use serde::{Deserialize, Deserializer};

use files::values::{Accel, AngleDeg, Finite, Margin, Speed, Vec3};
use files::PoseFile;
use kinematics::robot_file::RobotFile;

use super::furniture::{DiscardBinFile, TableFile};
use super::head::HeadFile;
use super::holder::HolderFile;
use super::paths::FilePath;
use super::platform::PlatformFile;
use super::shapes::ObstacleFile;
use super::swab::SwabFile;
use super::task::TaskStep;
use super::tube::TubeFile;

/// Default clearance margin (mm); scenes/README.md says how it was chosen.
pub const DEFAULT_MARGIN: f64 = 2.0;

/// A whole scene file.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    /// A robot file (relative to the scene file) or an inline robot description.
    pub robot: RobotRef,
    /// `world_from_base`: the mobile platform's parked pose; base z along the straight robot.
    pub base: PoseFile,
    /// The insertion stage, if the platform has one.
    #[serde(default)]
    pub stage: Option<StageFile>,
    /// Start (park) angle of each section (degrees); default all 0.
    #[serde(default)]
    pub start_deg: Option<Vec<AngleDeg>>,
    /// Start position of the stage (mm); default 0.
    #[serde(default)]
    pub start_stage: Option<Finite>,
    /// Clearance every contact-free motion must keep (mm, 0 to 50); default 2.
    #[serde(default = "default_margin")]
    pub margin: Margin,
    #[serde(default)]
    pub obstacles: Vec<ObstacleFile>,
    pub head: HeadFile,
    #[serde(default)]
    pub swab: SwabFile,
    pub holder: HolderFile,
    pub tube: TubeFile,
    #[serde(default)]
    pub table: Option<TableFile>,
    #[serde(default)]
    pub discard_bin: Option<DiscardBinFile>,
    /// The mobile platform's adjustments (ranges, what rides, the applied placement); without
    /// it nothing is adjusted and the tray rides the whole platform.
    #[serde(default)]
    pub platform: Option<PlatformFile>,
    /// The task's steps in order, as written (typed and checked by the loader).
    #[serde(default)]
    pub task: Vec<TaskStep>,
    /// What a regression run of the scene must give (scenes/regression/README.md), kept as YAML
    /// and read by `tasks::regression`; the planner ignores it.
    #[serde(default)]
    #[schemars(with = "Option<serde_json::Value>")]
    pub expect: Option<serde_yaml::Value>,
}

fn default_margin() -> Margin {
    Margin(DEFAULT_MARGIN)
}

/// The insertion stage: moves the robot base along one fixed direction.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct StageFile {
    /// Direction of motion in the base frame (normalised when read); default [0, 0, 1].
    #[serde(default)]
    pub direction: Option<Vec3>,
    /// `[min, max]` positions (mm), min < max.
    pub travel: [Finite; 2],
    /// mm/s, 1 to 1000.
    pub max_speed: Speed,
    /// mm/s², 1 to 10 000.
    pub max_accel: Accel,
}

/// `robot:` either names a robot file or holds one inline.
#[derive(Debug, Clone)]
pub enum RobotRef {
    File(FilePath),
    Inline(Box<RobotFile>),
}

impl<'de> Deserialize<'de> for RobotRef {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        // A hand-written visitor instead of `#[serde(untagged)]`, which would lose the inner
        // error's field path and position.
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = RobotRef;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a robot file path or an inline robot description")
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<RobotRef, E> {
                FilePath::existing(v).map(RobotRef::File).map_err(E::custom)
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<RobotRef, A::Error> {
                RobotFile::deserialize(serde::de::value::MapAccessDeserializer::new(map))
                    .map(|r| RobotRef::Inline(Box::new(r)))
            }
        }
        d.deserialize_any(V)
    }
}

impl JsonSchema for RobotRef {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "RobotRef".into()
    }
    fn json_schema(generator: &mut schemars::SchemaGenerator) -> schemars::Schema {
        let inline = generator.subschema_for::<RobotFile>();
        schemars::json_schema!({
            "description": "a robot file path (relative to the scene file) or an inline robot description",
            "oneOf": [ { "type": "string", "minLength": 1 }, inline ]
        })
    }
}
