//! MCAP export of a planned procedure for Foxglove: the scene, the robot moving through a
//! schedule, the swab it carries, its joint and cable values and the procedure's events
//! ([`crate::sequencer::Event`]).
//!
//! Where to look:
//! - `writer`: [`write_mcap`] (and [`write_mcap_into`] an open file), channels and schemas,
//!   message order, the atomic write;
//! - `schemas`: topics, schema names and the JSON schema texts compiled in;
//! - `messages`: the serde types of the messages (Foxglove's and swabplan's own);
//! - `transforms`: the `/tf` frame tree of one row;
//! - `scene_entities`: scene solids, robot body and swab as Foxglove scene primitives;
//! - `swab_timeline`: where the swab is at each row (holder, tool, broken, released);
//! - `error`: what can go wrong.
//!
//! Units in the file: metres and quaternions for geometry (the planner's millimetres are
//! converted in `messages`); joint-space channels keep the schedule's units, named in their
//! field names (`angles_rad`, `lengths_mm`, `stage_mm`). Times are the schedule's `t` from a
//! fixed epoch ([`McapOptions::epoch_ns`], default 0), never the wall clock, so the same input
//! gives the same bytes.

mod error;
mod messages;
mod scene_entities;
mod schemas;
mod swab_timeline;
mod transforms;
mod writer;

pub use error::McapError;
pub use swab_timeline::{SwabPhase, SwabTimeline};
pub use writer::{write_mcap, write_mcap_into};

/// The procedure's events, which the export writes to `/events` (owned by the sequencer).
pub use crate::sequencer::{Event, EventKind};

use std::collections::BTreeMap;

/// Options of the export.
#[derive(Debug, Clone, PartialEq)]
pub struct McapOptions {
    /// Log time of `t = 0` (ns). Fixed, so the output is reproducible.
    pub epoch_ns: u64,
    /// The static scene (head, holder, tube, furniture, obstacles) is sent with the first row
    /// and again with the first row at least this many seconds after the previous sending, so
    /// that a panel opened or seeked later gets it; `None`: first row only.
    pub static_period: Option<f64>,
    /// After `suction_off`, delete the released swab instead of leaving it at the release point.
    pub hide_released_swab: bool,
    /// zstd-compress the chunks (single-threaded, so the bytes do not depend on the machine).
    pub compress: bool,
}

impl Default for McapOptions {
    fn default() -> Self {
        Self { epoch_ns: 0, static_period: Some(1.0), hide_released_swab: false, compress: true }
    }
}

/// What was written.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct McapSummary {
    /// Messages per topic.
    pub messages: BTreeMap<String, u64>,
    pub message_count: u64,
    /// First and last log time (ns).
    pub start_time_ns: u64,
    pub end_time_ns: u64,
    /// Size of the file (bytes).
    pub bytes: u64,
}
