//! [`write_recording`]: checks the inputs, then streams every message in log-time order into a
//! temporary file beside the target and renames it over the target once the summary is
//! written, so the target is either the whole file or untouched.
//!
//! First the metadata record `swabplan` (with [`McapOptions::info`]). Per schedule row, at the
//! row's time: at a display row ([`McapOptions::display_rate`]) one `/tf` and one `/scene`
//! (robot and swab; the static scene too on the first row and then at the first display row
//! [`McapOptions::static_period`] after the previous sending); at every row one `/tool`, one
//! `/robot/angles`, one `/robot/cables`, at a change of phase and with each static scene one
//! `/phase`, at a contact tick one `/swab/contact` (the row of contacts.csv,
//! [`crate::contacts::contacts_of`]), and with the plan's rules one `/clearance` and one
//! `/swab/tip_speed` for the motion ending at the row (from the second row on,
//! [`crate::validate::trace_with_rules`]). One `/events` message per event at its time. The
//! mcap crate's writer adds message indexes, chunk indexes, statistics and summary offsets
//! (its defaults, kept); zstd runs single-threaded, whose output does not depend on the
//! machine's core count.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;

use files::TempFile;

use std::borrow::Cow;

use mcap::records::{MessageHeader, Metadata};
use nalgebra::Isometry3;
use planner::collision::{SceneCollision, State};
use planner::scene::Scene;
use serde::Serialize;

use super::messages::{
    Angles, Cables, ClearanceMessage, ContactMessage, EventMessage, PhaseMessage, Pose, PoseInFrame, SceneUpdate, Time,
    TipSpeedMessage,
};
use super::scene_entities::{robot_entity, static_entities, swab_entities};
use super::schemas::{ChannelSpec, CHANNELS, MESSAGE_ENCODING, SCHEMA_ENCODING};
use super::swab_timeline::SwabTimeline;
use super::transforms::{base_from_tool, row_transforms, WORLD};
use super::{Event, McapError, McapOptions, McapSummary, Recording, METADATA_NAME};
use crate::schedule::Schedule;
use crate::sequencer::Phase;
use crate::validate::{ClearanceSample, EndSpeedSample, ValidateOptions};

/// Writes the MCAP file of `schedule` played in `scene`, with `events` (no rules: `/clearance`
/// and `/swab/tip_speed` stay empty; [`write_recording`] with them).
pub fn write_mcap(
    path: &Path,
    scene: &Scene,
    schedule: &Schedule,
    events: &[Event],
    options: &McapOptions,
) -> Result<McapSummary, McapError> {
    write_recording(path, &Recording { scene, schedule, events, rules: None }, options)
}

/// [`write_mcap`] into `out`, which the caller commits (several files that must appear
/// together: `files::commit_all`); the summary's `bytes` is left 0.
pub fn write_mcap_into<W: Write + std::io::Seek>(
    out: &mut W,
    scene: &Scene,
    schedule: &Schedule,
    events: &[Event],
    options: &McapOptions,
) -> Result<McapSummary, McapError> {
    write_recording_into(out, &Recording { scene, schedule, events, rules: None }, options)
}

/// Writes the MCAP file of `recording`.
pub fn write_recording(path: &Path, recording: &Recording, options: &McapOptions) -> Result<McapSummary, McapError> {
    write_atomic(path, |out| write_recording_into(out, recording, options))
}

/// [`write_recording`] into `out`, which the caller commits; the summary's `bytes` is left 0.
pub fn write_recording_into<W: Write + std::io::Seek>(
    out: &mut W,
    recording: &Recording,
    options: &McapOptions,
) -> Result<McapSummary, McapError> {
    check_options(options)?;
    let rows = check_schedule(recording.scene, recording.schedule, options.epoch_ns)?;
    let events = check_events(recording.events, options.epoch_ns)?;
    let plan = Plan::new(recording, &rows, &events, options)?;
    plan.write(out, options)
}

fn check_options(o: &McapOptions) -> Result<(), McapError> {
    if let Some(p) = o.static_period.filter(|p| !(p.is_finite() && *p > 0.0)) {
        return Err(McapError::BadOption {
            option: "static_period",
            what: format!("expected a positive number of seconds, got {p}"),
        });
    }
    if let Some(r) = o.display_rate.filter(|r| !(r.is_finite() && *r > 0.0)) {
        return Err(McapError::BadOption {
            option: "display_rate",
            what: format!("expected a positive rate (Hz), got {r}"),
        });
    }
    Ok(())
}

/// Seconds from the start to a log time (ns from 0); `None` when negative, not finite or past
/// what the schema's u32 seconds hold.
fn log_time(t: f64, epoch_ns: u64) -> Option<u64> {
    if !(t.is_finite() && t >= 0.0) {
        return None;
    }
    let ns = (t * 1e9).round();
    // u32 seconds: the limit of the messages' `timestamp`.
    if ns >= f64::from(u32::MAX) * 1e9 {
        return None;
    }
    let ns = epoch_ns.checked_add(ns as u64)?;
    Time::from_ns(ns).map(|_| ns)
}

/// Checks the rows against the scene's robot; returns their log times.
fn check_schedule(scene: &Scene, schedule: &Schedule, epoch_ns: u64) -> Result<Vec<u64>, McapError> {
    if schedule.rows.is_empty() {
        return Err(McapError::EmptySchedule);
    }
    let robot = &scene.robot;
    if schedule.cable_names.len() != robot.cables().len() {
        return Err(McapError::BadRow {
            row: 0,
            what: format!(
                "the schedule names {} cables, the scene's robot has {}",
                schedule.cable_names.len(),
                robot.cables().len()
            ),
        });
    }
    let mut times = Vec::with_capacity(schedule.rows.len());
    for (i, r) in schedule.rows.iter().enumerate() {
        let bad = |what: String| McapError::BadRow { row: i, what };
        let ns = log_time(r.t, epoch_ns)
            .ok_or_else(|| bad(format!("t = {} s: expected a finite time ≥ 0 s (and below 2^32 s)", r.t)))?;
        if let Some(&prev) = times.last() {
            if ns < prev {
                return Err(bad(format!("t = {} s goes back in time from the previous row", r.t)));
            }
        }
        if r.angles.len() != robot.dof() {
            return Err(bad(format!("{} angles, expected {} (one per section)", r.angles.len(), robot.dof())));
        }
        if r.cables.len() != schedule.cable_names.len() {
            return Err(bad(format!("{} cable lengths, expected {}", r.cables.len(), schedule.cable_names.len())));
        }
        let finite = r.angles.iter().chain(&r.cables).chain(&r.stage).all(|v| v.is_finite());
        if !finite {
            return Err(bad("a non-finite angle, cable length or stage position".into()));
        }
        times.push(ns);
    }
    Ok(times)
}

/// An event with its log time.
struct TimedEvent<'a> {
    ns: u64,
    event: &'a Event,
}

/// Checks the events and orders them by time (stable, so same-time events keep their order).
fn check_events(events: &[Event], epoch_ns: u64) -> Result<Vec<TimedEvent<'_>>, McapError> {
    let mut out = Vec::with_capacity(events.len());
    for (index, event) in events.iter().enumerate() {
        let ns = log_time(event.t, epoch_ns).ok_or_else(|| McapError::BadEvent {
            index,
            name: event.kind.name().to_string(),
            what: format!("t = {} s: expected a finite time ≥ 0 s", event.t),
        })?;
        out.push(TimedEvent { ns, event });
    }
    out.sort_by_key(|e| e.ns);
    Ok(out)
}

/// Everything computed from the inputs before writing.
struct Plan<'a> {
    scene: &'a Scene,
    schedule: &'a Schedule,
    times: &'a [u64],
    events: &'a [TimedEvent<'a>],
    /// The rules' collision world when given, else the scene's, built here.
    model: Cow<'a, SceneCollision>,
    /// The collision model's state of each row (checked against limits and travel).
    states: Vec<State>,
    world_from_base: Vec<Isometry3<f64>>,
    world_from_tool: Vec<Isometry3<f64>>,
    world_from_held_swab: Vec<Isometry3<f64>>,
    timeline: SwabTimeline,
    /// Per row, its contact tick, if it is one.
    contacts: Vec<Option<crate::contacts::ContactRow>>,
    /// Per row, whether the 3D topics are written at it.
    display: Vec<bool>,
    /// Per row, the motion ending at it as the validator measures it (with the rules only).
    clearance: Vec<Option<ClearanceSample>>,
    end_speed: Vec<Option<EndSpeedSample>>,
    mouth_tip_speed: f64,
}

impl<'a> Plan<'a> {
    fn new(
        recording: &Recording<'a>,
        times: &'a [u64],
        events: &'a [TimedEvent<'a>],
        options: &McapOptions,
    ) -> Result<Self, McapError> {
        let (scene, schedule) = (recording.scene, recording.schedule);
        let model = match recording.rules {
            Some((collision, _)) => Cow::Borrowed(collision),
            None => Cow::Owned(SceneCollision::new(scene)?),
        };
        let mut states = Vec::with_capacity(times.len());
        let mut world_from_base = Vec::with_capacity(times.len());
        let mut world_from_tool = Vec::with_capacity(times.len());
        let mut world_from_held_swab = Vec::with_capacity(times.len());
        for (row, r) in schedule.rows.iter().enumerate() {
            // The model's own checks: angle limits and stage travel.
            let state = model
                .model
                .state(&r.angles, r.stage.unwrap_or(0.0))
                .map_err(|source| McapError::Robot { row, source })?;
            states.push(state);
            let w = scene.world_from_base_at(r.stage.unwrap_or(0.0));
            let tool = w * base_from_tool(&scene.robot, &r.angles);
            world_from_base.push(w);
            world_from_tool.push(tool);
            world_from_held_swab.push(tool * scene.swab.tool_from_swab);
        }
        let row_times: Vec<f64> = schedule.rows.iter().map(|r| r.t).collect();
        let row_phases: Vec<Option<Phase>> =
            schedule.rows.iter().map(|r| r.step.filter(|_| schedule.has_step)).collect();
        let sorted: Vec<Event> = events.iter().map(|e| e.event.clone()).collect();
        let timeline = SwabTimeline::new(&row_times, &row_phases, &world_from_held_swab, &sorted);
        let display = display_rows(times, options.display_rate, &timeline);
        let n = schedule.rows.len();
        let (mut clearance, mut end_speed) = (vec![None; n], vec![None; n]);
        let mut mouth_tip_speed = 0.0;
        if let Some((collision, rules)) = recording.rules {
            let trace =
                crate::validate::trace_with_rules(scene, collision, schedule, rules, &ValidateOptions::default())?;
            for c in trace.clearance {
                clearance[c.row] = Some(c);
            }
            for v in trace.end_speed {
                end_speed[v.row] = Some(v);
            }
            mouth_tip_speed = trace.mouth_tip_speed;
        }
        let mut contacts = vec![None; schedule.rows.len()];
        let mut rows = crate::contacts::contacts_of(scene, schedule)?.into_iter().peekable();
        for (slot, r) in contacts.iter_mut().zip(&schedule.rows) {
            if let Some(c) = rows.next_if(|c| c.t == r.t) {
                *slot = Some(c);
            }
        }
        Ok(Self {
            scene,
            schedule,
            times,
            events,
            model,
            states,
            world_from_base,
            world_from_tool,
            world_from_held_swab,
            timeline,
            contacts,
            display,
            clearance,
            end_speed,
            mouth_tip_speed,
        })
    }

    fn write<W: Write + std::io::Seek>(&self, out: W, options: &McapOptions) -> Result<McapSummary, McapError> {
        let mut out = Output::new(out, options)?;
        let static_period_ns = options.static_period.map(|p| (p * 1e9).round() as u64);
        let mut static_sent: Option<u64> = None;
        let mut next_event = 0;
        // The phase of the previous row and since when (the schedule's t, which prints as its
        // tick's decimal) it lasts.
        let mut current: Option<(Phase, f64)> = None;
        for (i, row) in self.schedule.rows.iter().enumerate() {
            let ns = self.times[i];
            while let Some(e) = self.events.get(next_event).filter(|e| e.ns < ns) {
                out.event(e)?;
                next_event += 1;
            }
            let time = stamp(ns);
            let mut resent = false;
            if self.display[i] {
                out.write(TF, ns, &row_transforms(&self.scene.robot, &self.world_from_base[i], &row.angles, time))?;
                resent = match (static_sent, static_period_ns) {
                    (None, _) => true,
                    (Some(last), Some(period)) => ns >= last.saturating_add(period),
                    (Some(_), None) => false,
                };
                out.write(SCENE, ns, &self.scene_update(i, resent, time, options)?)?;
                if resent {
                    static_sent = Some(ns);
                }
            }
            let phase = row.step.filter(|_| self.schedule.has_step);
            if let Some(p) = phase {
                let changed = current.is_none_or(|(c, _)| c != p);
                if changed {
                    current = Some((p, row.t));
                }
                if let (true, Some((_, since))) = (changed || resent, current) {
                    let m = PhaseMessage {
                        timestamp: time,
                        phase: p.to_string(),
                        step: p.kind().map(|k| k.name().to_string()).unwrap_or_default(),
                        since_s: since,
                    };
                    out.write(PHASE, ns, &m)?;
                }
            }

            let tool =
                PoseInFrame { timestamp: time, frame_id: WORLD.into(), pose: Pose::from_mm(&self.world_from_tool[i]) };
            out.write(TOOL, ns, &tool)?;

            let step = phase.map(|p| p.to_string()).unwrap_or_default();
            let angles = Angles {
                timestamp: time,
                step: step.clone(),
                names: (1..=row.angles.len()).map(|k| format!("section{k}")).collect(),
                angles_rad: row.angles.clone(),
                angles_deg: row.angles.iter().map(|a| a.to_degrees()).collect(),
                stage_mm: row.stage.unwrap_or(0.0),
            };
            out.write(ANGLES, ns, &angles)?;
            let cables = Cables {
                timestamp: time,
                step: step.clone(),
                names: self.schedule.cable_names.clone(),
                lengths_mm: row.cables.clone(),
            };
            out.write(CABLES, ns, &cables)?;
            if let Some(c) = &self.contacts[i] {
                let contact = ContactMessage {
                    timestamp: time,
                    stroke: c.stroke,
                    region: c.region.name(),
                    press_mm: c.press_mm,
                    force_n: c.force_n,
                    abort_force_n: c.abort_force_n,
                };
                out.write(CONTACT, ns, &contact)?;
            }
            if let Some(c) = &self.clearance[i] {
                let m =
                    ClearanceMessage { timestamp: time, step: step.clone(), clearance_mm: c.mm, margin_mm: c.margin };
                out.write(CLEARANCE, ns, &m)?;
            }
            if let Some(v) = &self.end_speed[i] {
                let m = TipSpeedMessage {
                    timestamp: time,
                    step,
                    speed_mm_s: v.speed,
                    in_mouth_zone: v.in_mouth_zone,
                    cap_mm_s: self.mouth_tip_speed,
                };
                out.write(TIP_SPEED, ns, &m)?;
            }
        }
        for e in &self.events[next_event..] {
            out.event(e)?;
        }
        out.finish()
    }

    /// The `/scene` update of display row `i`: the static scene when `with_static`, the robot
    /// and the swab.
    fn scene_update(
        &self,
        i: usize,
        with_static: bool,
        time: Time,
        options: &McapOptions,
    ) -> Result<SceneUpdate, McapError> {
        let mut update = SceneUpdate { deletions: Vec::new(), entities: Vec::new() };
        if with_static {
            update.entities.extend(static_entities(&self.scene.solids, time)?);
        }
        update.entities.push(robot_entity(&self.model.model.capsules(&self.states[i], None), time));
        if let Some(phase) = self.timeline.phase(i) {
            let (entities, deletions) = swab_entities(
                &self.scene.swab,
                phase,
                &self.world_from_held_swab[i],
                &self.scene.holder.world_from_swab,
                options.hide_released_swab,
                time,
            );
            update.entities.extend(entities);
            update.deletions.extend(deletions);
        }
        Ok(update)
    }
}

/// Per row, whether the 3D topics are written at it: the first row of every 1/`rate` slot
/// from the first row's time, the last row, and every row where the swab's phase changes
/// (picked, broken, let go), so that these are drawn where they happen. All rows without a
/// rate.
fn display_rows(times: &[u64], rate: Option<f64>, timeline: &SwabTimeline) -> Vec<bool> {
    let n = times.len();
    let Some(rate) = rate else { return vec![true; n] };
    let period_ns = 1e9 / rate;
    let t0 = times.first().copied().unwrap_or(0);
    let mut last_slot = None;
    (0..n)
        .map(|i| {
            let slot = ((times[i] - t0) as f64 / period_ns).floor() as u64;
            let swab_changes = i > 0 && timeline.phase(i) != timeline.phase(i - 1);
            let show = last_slot != Some(slot) || i + 1 == n || swab_changes;
            if show {
                last_slot = Some(slot);
            }
            show
        })
        .collect()
}

// Indexes into `CHANNELS`.
const TF: usize = 0;
const SCENE: usize = 1;
const TOOL: usize = 2;
const ANGLES: usize = 3;
const CABLES: usize = 4;
const EVENTS: usize = 5;
const CONTACT: usize = 6;
const PHASE: usize = 7;
const CLEARANCE: usize = 8;
const TIP_SPEED: usize = 9;

/// The message `timestamp` of a log time that `log_time` accepted.
fn stamp(ns: u64) -> Time {
    Time::from_ns(ns).unwrap_or(Time { sec: u32::MAX, nsec: 0 })
}

/// The mcap writer with the channels registered and the counts kept.
struct Output<W: Write + std::io::Seek> {
    writer: mcap::Writer<W>,
    channel_ids: Vec<u16>,
    sequences: Vec<u32>,
    counts: Vec<u64>,
    bounds: Option<(u64, u64)>,
}

impl<W: Write + std::io::Seek> Output<W> {
    fn new(out: W, options: &McapOptions) -> Result<Self, McapError> {
        let compression = options.compress.then_some(mcap::Compression::Zstd);
        let mut writer = mcap::WriteOptions::new().compression(compression).compression_threads(0).create(out)?;
        let mut channel_ids = Vec::with_capacity(CHANNELS.len());
        for ChannelSpec { topic, schema_name, schema } in CHANNELS {
            let schema_id = writer.add_schema(schema_name, SCHEMA_ENCODING, schema.as_bytes())?;
            channel_ids.push(writer.add_channel(schema_id, topic, MESSAGE_ENCODING, &BTreeMap::new())?);
        }
        if let Some(info) = &options.info {
            writer.write_metadata(&Metadata { name: METADATA_NAME.to_string(), metadata: info.to_map() })?;
        }
        let n = CHANNELS.len();
        Ok(Self { writer, channel_ids, sequences: vec![0; n], counts: vec![0; n], bounds: None })
    }

    fn write<T: Serialize>(&mut self, channel: usize, ns: u64, message: &T) -> Result<(), McapError> {
        let data = serde_json::to_vec(message)?;
        let header = MessageHeader {
            channel_id: self.channel_ids[channel],
            sequence: self.sequences[channel],
            log_time: ns,
            publish_time: ns,
        };
        self.writer.write_to_known_channel(&header, &data)?;
        self.sequences[channel] = self.sequences[channel].wrapping_add(1);
        self.counts[channel] += 1;
        self.bounds = Some(self.bounds.map_or((ns, ns), |(a, b)| (a.min(ns), b.max(ns))));
        Ok(())
    }

    fn event(&mut self, e: &TimedEvent<'_>) -> Result<(), McapError> {
        let m = EventMessage {
            timestamp: stamp(e.ns),
            name: e.event.kind.name().to_string(),
            detail: e.event.description.clone(),
        };
        self.write(EVENTS, e.ns, &m)
    }

    fn finish(mut self) -> Result<McapSummary, McapError> {
        self.writer.finish()?;
        let messages = CHANNELS.iter().zip(&self.counts).map(|(c, &n)| (c.topic.to_string(), n)).collect();
        let (start_time_ns, end_time_ns) = self.bounds.unwrap_or((0, 0));
        Ok(McapSummary { messages, message_count: self.counts.iter().sum(), start_time_ns, end_time_ns, bytes: 0 })
    }
}

/// Runs `write` on a temporary file beside `path`, then renames it over `path`
/// (`files::atomic`); on any error the temporary file is removed and `path` is left as it was.
fn write_atomic(
    path: &Path,
    write: impl FnOnce(&mut TempFile) -> Result<McapSummary, McapError>,
) -> Result<McapSummary, McapError> {
    let io = |source| McapError::Io { path: path.to_path_buf(), source };
    let mut file = TempFile::create(path).map_err(io)?;
    let mut summary = write(&mut file)?;
    summary.bytes = file.flushed_len().map_err(io)?;
    file.commit().map_err(io)?;
    Ok(summary)
}
