//! The stop that starts an abort from motion: the schedule's own path from its state at `t`,
//! braking as hard as the cable, stage and mouth-zone limits allow (`planner::timing::stop_along`),
//! continuing the schedule's last interval before `t`, to rest.
//!
//! Every piece of a procedure ends at rest, so the stop never leaves the motion that contains
//! `t`: its path is the schedule's rows from `t` to that motion's end (first a window of
//! [`WINDOW`] ticks, then the whole rest), and the schedule's own deceleration to the motion's end
//! is always a stop within the limits. The braking stop's samples lie on that path, but the
//! straight line between two of them may cut a corner between rows, so each of its motions is
//! certified again with the motion's own contacts; when braking cannot stop on the path or a
//! motion is not certified, the stop is the schedule's own rows to the motion's end
//! ([`StopBy::Schedule`]), which the planning certified.

use planner::collision::{MotionOptions, SceneCollision, State};
use planner::scene::Scene;
use planner::space::Config;
use planner::timing::{ControlPeriod, Tick, Trajectory};
use serde::Serialize;

use crate::schedule::Schedule;
use crate::sequencer::sequence::SegmentTiming;
use crate::sequencer::{Piece, Procedure, SequenceOptions};

/// Ticks of the schedule's path the braking stop tries first (then the motion's whole rest).
pub const WINDOW: Tick = 50;

/// How an abort comes to rest before its retreat.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StopBy {
    /// The schedule is still at `t` (or its motion ends there): nothing to stop.
    AtRest,
    /// Braking along the schedule's path as hard as the limits allow.
    Braking,
    /// The schedule's own motion to its end (braking could not stop, or not certifiably).
    Schedule,
}

/// The stop of an abort, measured.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StopSummary {
    pub by: StopBy,
    /// Time to rest (s, whole ticks).
    pub time_s: f64,
    /// How far the held swab's tip (the tool's origin when nothing is held) travels (mm).
    pub distance_mm: f64,
    /// Metric length of the stop's path (mm), an upper bound on any point's displacement.
    pub displacement_bound_mm: f64,
    /// The schedule's speed at `t` along its path (metric mm/s, over the interval before `t`).
    pub speed_mm_s: f64,
}

/// The stop: its piece (`None` at rest), where it ends and its summary.
pub(crate) struct Stop {
    pub piece: Option<Piece>,
    pub end: State,
    pub summary: StopSummary,
}

/// The schedule's configuration at `t` (s), linear between rows; `None` outside it.
pub(crate) fn config_at(schedule: &Schedule, t: f64) -> Option<Config> {
    let rows = &schedule.rows;
    let config = |r: &crate::schedule::ScheduleRow| {
        let mut q = r.angles.clone();
        q.extend(r.stage);
        q
    };
    let (first, last) = (rows.first()?, rows.last()?);
    if t < first.t || t > last.t {
        return None;
    }
    // The first row at or after `t` (row times and `t` are exact tick times).
    let j = rows.partition_point(|r| r.t < t).min(rows.len() - 1);
    let row = &rows[j];
    if j == 0 || row.t == t {
        return Some(config(row));
    }
    let prev = &rows[j - 1];
    let s = (t - prev.t) / (row.t - prev.t);
    Some(config(prev).iter().zip(config(row)).map(|(a, b)| a + (b - a) * s).collect())
}

/// Plans the stop from the schedule's state at `tick`, inside the procedure's motion `span`
/// (its index among the procedure's pieces), holding `holding`.
pub(crate) fn plan_stop(
    timing: &SegmentTiming,
    (scene, collision): (&Scene, &SceneCollision),
    (procedure, schedule): (&Procedure, &Schedule),
    (tick, period): (Tick, ControlPeriod),
    span: usize,
    start: &State,
) -> Result<Stop, super::RetreatError> {
    let piece = procedure.steps.iter().flat_map(|m| &m.pieces).nth(span);
    let (k1, holding, phase) = match (procedure.spans.get(span), piece) {
        (Some(s), Some(_)) => (s.ticks.1, s.holding, s.phase),
        _ => return Ok(at_rest(start, 0.0)),
    };
    let allowed = piece.map_or_else(|| collision.touch_nothing.clone(), |p| p.allowed.clone());
    let here = timing.config(start);
    let before = tick.checked_sub(1).and_then(|k| config_at(schedule, period.seconds(k)));
    let space = timing.world(holding);
    let speed = before.as_ref().map_or(0.0, |b| space.space().distance(b, &here) / period.as_seconds());
    let Some(before) = before.filter(|_| speed > 0.0 && tick < k1) else {
        return Ok(at_rest(start, speed));
    };
    let path_to = |end: Tick| -> Option<Vec<Config>> {
        (tick..=end)
            .map(|k| if k == tick { Some(here.clone()) } else { config_at(schedule, period.seconds(k)) })
            .collect()
    };
    let label = ("stop along the path", phase, &allowed);
    let mut braking = None;
    // When the face is nearer than the plan was made for (a moved head), the speed rule near
    // the face may already be broken at `tick`, and no stop keeps it: braking within the drives'
    // limits alone then still slows every point sooner than the schedule's own motion would.
    let without_rule = SequenceOptions { near_face: None, ..timing.options.clone() };
    let unruled = SegmentTiming { options: &without_rule, ..*timing };
    'timings: for t in [timing, &unruled] {
        for end in [(tick + WINDOW).min(k1), k1] {
            let Some(path) = path_to(end) else { break };
            match t.stop(&path, &before, holding, label) {
                Ok(Some(p)) => {
                    braking = Some(p);
                    break 'timings;
                }
                Ok(None) => return Ok(at_rest(start, speed)),
                Err(_) if end < k1 => continue,
                Err(_) => break,
            }
        }
        if timing.options.near_face.is_none() {
            break;
        }
    }
    let certified = braking.filter(|p| certify(scene, collision, timing, p));
    let (piece, by) = match certified {
        Some(p) => (p, StopBy::Braking),
        None => {
            // The schedule's own motion to its end, on its ticks.
            let configs = path_to(k1).ok_or(super::RetreatError::StopOutsideSchedule)?;
            let times = (0..configs.len() as Tick).map(|k| period.seconds(k)).collect();
            let trajectory = Trajectory::new(times, configs).map_err(super::RetreatError::StopTrajectory)?;
            let p = timing
                .piece_of(trajectory, holding, label)
                .map_err(|source| super::RetreatError::Timing { label: label.0.into(), source })?;
            (p, StopBy::Schedule)
        }
    };
    let last = piece.trajectory.configs.last().cloned().unwrap_or(here);
    let dof = scene.robot.dof();
    let stage = if scene.stage.is_some() { last[dof] } else { scene.start_stage };
    let end = collision.model.state(&last[..dof], stage).map_err(super::RetreatError::StopState)?;
    let summary = StopSummary {
        by,
        time_s: piece.trajectory.duration(),
        distance_mm: piece.tip_travel_mm,
        displacement_bound_mm: piece.displacement_bound_mm,
        speed_mm_s: speed,
    };
    Ok(Stop { piece: Some(piece), end, summary })
}

fn at_rest(start: &State, speed: f64) -> Stop {
    let summary = StopSummary {
        by: StopBy::AtRest,
        time_s: 0.0,
        distance_mm: 0.0,
        displacement_bound_mm: 0.0,
        speed_mm_s: speed,
    };
    Stop { piece: None, end: start.clone(), summary }
}

/// Every motion between consecutive samples of the braking stop passes the certified check
/// with what is held and the motion's contacts.
pub(crate) fn certify(scene: &Scene, collision: &SceneCollision, timing: &SegmentTiming, piece: &Piece) -> bool {
    let dof = scene.robot.dof();
    let held = timing.ctx.attached(piece.holding);
    let state = |q: &Config| {
        let stage = if scene.stage.is_some() { q[dof] } else { scene.start_stage };
        collision.model.state(&q[..dof], stage).ok()
    };
    let states: Option<Vec<State>> = piece.trajectory.configs.iter().map(state).collect();
    let Some(states) = states else { return false };
    states
        .windows(2)
        .all(|w| collision.model.check_motion(&w[0], &w[1], held, &piece.allowed, &MotionOptions::default()).free)
}

/// The worst stop over a procedure's schedule (the dry-run's `stop`): the stop of an abort
/// planned from every `every`-th tick.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StopSweep {
    /// Times tried and the spacing between them (s).
    pub samples: usize,
    pub every_s: f64,
    /// The longest stop (s) and the time it starts from (s).
    pub worst_time_s: f64,
    pub worst_time_at: f64,
    /// The longest stop's swab-tip travel (mm) and the time it starts from (s).
    pub worst_distance_mm: f64,
    pub worst_distance_at: f64,
    /// How many stops were the schedule's own motion to its end (braking did not stop on the path).
    pub by_schedule: usize,
    /// Times from which no stop was found (the first reason kept).
    pub failures: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failure: Option<String>,
}

/// The stop from every `every`-th tick of `procedure`'s schedule (at least 1).
pub fn stop_sweep(
    scene: &Scene,
    collision: &SceneCollision,
    procedure: &Procedure,
    options: &crate::sequencer::SequenceOptions,
    every: Tick,
) -> Result<StopSweep, super::AbortError> {
    use super::{AbortError, AbortInternal, AbortRequestError};
    let ctx = crate::steps::Context::new(scene, collision, options.guide)
        .map_err(|e| AbortError::Internal(AbortInternal::Context(e)))?;
    let timing = SegmentTiming { ctx: &ctx, scene, collision, options };
    let period = procedure.period;
    let end = procedure.schedule.rows.len().saturating_sub(1) as Tick;
    let every = every.max(1);
    let mut out = StopSweep {
        samples: 0,
        every_s: period.seconds(every),
        worst_time_s: 0.0,
        worst_time_at: 0.0,
        worst_distance_mm: 0.0,
        worst_distance_at: 0.0,
        by_schedule: 0,
        failures: 0,
        failure: None,
    };
    let dof = scene.robot.dof();
    for tick in (0..=end).step_by(every as usize) {
        out.samples += 1;
        let at = period.seconds(tick);
        let Some(q) = config_at(&procedure.schedule, at) else { continue };
        let stage = if scene.stage.is_some() { q[dof] } else { scene.start_stage };
        let span = procedure.spans.iter().position(|s| tick <= s.ticks.1).unwrap_or(usize::MAX);
        let result = collision
            .model
            .state(&q[..dof], stage)
            .map_err(|e| AbortError::from(AbortRequestError::State(e)).to_string())
            .and_then(|start| {
                plan_stop(&timing, (scene, collision), (procedure, &procedure.schedule), (tick, period), span, &start)
                    .map_err(|e| e.to_string())
            });
        match result {
            Ok(stop) => {
                let s = stop.summary;
                out.by_schedule += usize::from(s.by == StopBy::Schedule);
                if s.time_s > out.worst_time_s {
                    (out.worst_time_s, out.worst_time_at) = (s.time_s, at);
                }
                if s.distance_mm > out.worst_distance_mm {
                    (out.worst_distance_mm, out.worst_distance_at) = (s.distance_mm, at);
                }
            }
            Err(e) => {
                out.failures += 1;
                out.failure.get_or_insert(e);
            }
        }
    }
    Ok(out)
}
