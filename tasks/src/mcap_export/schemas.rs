//! The channels of the export and the JSON schemas written into the file's schema records.
//!
//! The `foxglove.*` schema texts in `schemas/` are verbatim copies of Foxglove's published JSON
//! schemas (foxglove-sdk `schemas/jsonschema/`, MIT; `schemas/LICENSE-foxglove` beside them),
//! compiled in so that the export does not read anything outside the crate at run time. The
//! `swabplan.*` ones are this project's own.

/// Schema encoding of every schema record.
pub const SCHEMA_ENCODING: &str = "jsonschema";
/// Message encoding of every channel.
pub const MESSAGE_ENCODING: &str = "json";

/// One channel: its topic and the schema its messages follow.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ChannelSpec {
    pub topic: &'static str,
    pub schema_name: &'static str,
    pub schema: &'static str,
}

pub const TF: ChannelSpec = ChannelSpec {
    topic: "/tf",
    schema_name: "foxglove.FrameTransforms",
    schema: include_str!("schemas/FrameTransforms.json"),
};
pub const SCENE: ChannelSpec = ChannelSpec {
    topic: "/scene",
    schema_name: "foxglove.SceneUpdate",
    schema: include_str!("schemas/SceneUpdate.json"),
};
pub const TOOL: ChannelSpec = ChannelSpec {
    topic: "/tool",
    schema_name: "foxglove.PoseInFrame",
    schema: include_str!("schemas/PoseInFrame.json"),
};
pub const ANGLES: ChannelSpec = ChannelSpec {
    topic: "/robot/angles",
    schema_name: "swabplan.Angles",
    schema: include_str!("schemas/swabplan.Angles.json"),
};
pub const CABLES: ChannelSpec = ChannelSpec {
    topic: "/robot/cables",
    schema_name: "swabplan.Cables",
    schema: include_str!("schemas/swabplan.Cables.json"),
};
pub const EVENTS: ChannelSpec = ChannelSpec {
    topic: "/events",
    schema_name: "swabplan.Event",
    schema: include_str!("schemas/swabplan.Event.json"),
};

pub const CONTACT: ChannelSpec = ChannelSpec {
    topic: "/swab/contact",
    schema_name: "swabplan.Contact",
    schema: include_str!("schemas/swabplan.Contact.json"),
};

pub const PHASE: ChannelSpec =
    ChannelSpec { topic: "/phase", schema_name: "swabplan.Phase", schema: include_str!("schemas/swabplan.Phase.json") };

pub const CLEARANCE: ChannelSpec = ChannelSpec {
    topic: "/clearance",
    schema_name: "swabplan.Clearance",
    schema: include_str!("schemas/swabplan.Clearance.json"),
};

pub const TIP_SPEED: ChannelSpec = ChannelSpec {
    topic: "/swab/tip_speed",
    schema_name: "swabplan.TipSpeed",
    schema: include_str!("schemas/swabplan.TipSpeed.json"),
};

/// Every channel, in the order they are registered (so channel and schema ids are fixed).
pub const CHANNELS: [ChannelSpec; 10] = [TF, SCENE, TOOL, ANGLES, CABLES, EVENTS, CONTACT, PHASE, CLEARANCE, TIP_SPEED];
