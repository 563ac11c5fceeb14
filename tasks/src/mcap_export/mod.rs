//! MCAP export of a planned procedure for Foxglove: the scene, the robot moving through a
//! schedule, the swab it carries, its joint and cable values, the procedure's events
//! ([`crate::sequencer::Event`]) and phases, and, given the plan's rules per phase, the
//! smallest clearance and the swab end's speed over time; where it comes from in a metadata
//! record ([`RecordingInfo`]).
//!
//! Where to look:
//! - `writer`: [`write_recording`] (and [`write_recording_into`] an open file; [`write_mcap`]
//!   without the rules), channels and schemas, message order, the display rate, the atomic
//!   write;
//! - `info`: [`RecordingInfo`], the metadata record, and the scene file's SHA-256;
//! - `start_time`: [`parse_rfc3339`], the log time of `t = 0` given as a date;
//! - `schemas`: topics, schema names and the JSON schema texts compiled in;
//! - `messages`: the serde types of the messages (Foxglove's and swabplan's own);
//! - `transforms`: the `/tf` frame tree of one row;
//! - `scene_entities`: scene solids, robot body and swab as Foxglove scene primitives;
//! - `swab_timeline`: where the swab is at each row (holder, tool, broken, released);
//! - `error`: what can go wrong.
//!
//! Units in the file: metres and quaternions for geometry (the planner's millimetres are
//! converted in `messages`, rounded to 1 µm); joint-space channels keep the schedule's units,
//! named in their field names (`angles_rad`, `lengths_mm`, `stage_mm`). Times are the
//! schedule's `t` from a fixed epoch ([`McapOptions::epoch_ns`], default 0), never the wall
//! clock unless the caller asks for it, so the same input gives the same bytes.

mod error;
mod info;
mod messages;
mod scene_entities;
mod schemas;
mod start_time;
mod swab_timeline;
mod transforms;
mod writer;

pub use error::McapError;
pub use info::{sha256_hex, RecordingInfo, METADATA_NAME};
pub use messages::GEOMETRY_STEP;
pub use start_time::{parse_rfc3339, StartTimeError};
pub use swab_timeline::{SwabPhase, SwabTimeline};
pub use writer::{write_mcap, write_mcap_into, write_recording, write_recording_into};

use planner::collision::SceneCollision;
use planner::scene::Scene;

use crate::schedule::Schedule;
use crate::validate::PhaseRules;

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
    /// The 3D topics (`/tf`, `/scene`) are written at most at this rate (Hz): at the first row of
    /// every 1/rate-long slot from the start, the last row, and every row where the swab
    /// changes hands; the data topics keep every row. `None`: every row.
    pub display_rate: Option<f64>,
    /// Written as the metadata record [`METADATA_NAME`]; `None`: no metadata record.
    pub info: Option<RecordingInfo>,
}

/// The default display rate (Hz): smooth on screen, a third of the clinic's 100 Hz rows.
pub const DEFAULT_DISPLAY_RATE: f64 = 30.0;

impl Default for McapOptions {
    fn default() -> Self {
        Self {
            epoch_ns: 0,
            static_period: Some(1.0),
            hide_released_swab: false,
            compress: true,
            display_rate: Some(DEFAULT_DISPLAY_RATE),
            info: None,
        }
    }
}

/// What is recorded: the schedule played in the scene, its events, and, when known, the plan's
/// rules per phase (what is held, the contacts allowed) with the collision world they were
/// resolved against, from which `/clearance` and `/swab/tip_speed` are measured
/// ([`crate::validate::trace_with_rules`]). Without the rules, those channels stay empty:
/// what is held is not guessed.
#[derive(Debug, Clone, Copy)]
pub struct Recording<'a> {
    pub scene: &'a Scene,
    pub schedule: &'a Schedule,
    pub events: &'a [Event],
    pub rules: Option<(&'a SceneCollision, &'a PhaseRules)>,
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
