//! Hold and resume: the controller stops the procedure where it is and later carries on.
//!
//! - [`Planner::hold`](crate::Planner::hold): from a procedure's schedule at `t`, the abort's stop (`crate::abort::stop`):
//!   braking along the schedule's own path within the sequencer's limits (or the schedule's own
//!   motion to its end when braking cannot be certified), to rest on the path of the motion that
//!   contains `t`. Its schedule continues the procedure's at `t`.
//! - [`Planner::resume`](crate::Planner::resume): from where the hold rests, the rest of the interrupted motion along the
//!   same path (the schedule's rows from the rest point to the motion's end) time-scaled again
//!   from rest to rest with the sequencer's limits, every sampled motion certified again with the
//!   motion's own contacts and what it holds; then the rest of the procedure's motions unchanged.
//!   The result is a [`Procedure`] starting at the rest point (time 0), so that anything done to
//!   a plan (abort, hold again, certify) is done to it the same way. An interrupted dwell keeps
//!   its whole remaining duration from the hold's `t` (the time spent held does not count).
//!
//! Nothing here moves off the planned path, so nothing is planned anew: what was certified
//! along the path stays certified, and the re-timed samples are checked again because the
//! straight line between two of them may cut a corner between rows.

use thiserror::Error;

use planner::collision::{CollisionError, SceneCollision};
use planner::scene::Scene;
use planner::space::Config;
use planner::timing::{ControlPeriod, Tick, TimingError, Trajectory};

use crate::abort::stop::{certify, config_at, plan_stop};
use crate::abort::{state_at, AbortError, AbortInternal, AbortRequestError, RetreatError, StopSummary};
use crate::schedule::Schedule;
use crate::sequencer::sequence::{SegmentTiming, SegmentTimingError};
use crate::sequencer::{assemble, join_steps, Phase, Piece, Procedure, SequenceError, SequenceOptions};
use crate::steps::{Context, Holding};

/// Why there is no hold.
#[derive(Debug, Error)]
pub enum HoldError {
    /// The request does not fit the procedure (a time outside its schedule).
    #[error(transparent)]
    Invalid(#[from] AbortRequestError),
    /// No certified stop.
    #[error("no stop from `{step}` at {at} s: {reason}")]
    NoStop {
        step: Phase,
        at: f64,
        #[source]
        reason: RetreatError,
    },
    #[error("internal: {0}")]
    Internal(#[source] AbortInternal),
}

/// Why a hold cannot be resumed.
#[derive(Debug, Error)]
pub enum ResumeError {
    /// The hold rests at the procedure's end: nothing is left to do.
    #[error("the procedure had ended where the hold rests: nothing is left to resume")]
    NothingLeft,
    /// The re-timed rest of the interrupted motion.
    #[error("re-timing the rest of `{label}` from rest: {source}")]
    Timing {
        label: String,
        #[source]
        source: SegmentTimingError,
    },
    /// A re-timed sample's straight motion to the next is not proven free with the motion's
    /// contacts.
    #[error("the rest of `{label}` re-timed from rest is not certified between two of its samples")]
    NotCertified { label: String },
    /// The hold's rest point is not on its motion's path (it came from another procedure).
    #[error("the hold's rest point is not on the path of the procedure's motion from {at} s")]
    NotOnPath { at: f64 },
    /// An interrupted dwell's remaining ticks do not make a trajectory.
    #[error("internal: the rest of the dwell: {0}")]
    Dwell(#[source] TimingError),
    #[error("internal: {0}")]
    Context(#[source] crate::steps::StepFailure),
    #[error("internal: {0}")]
    State(#[source] CollisionError),
    /// The resumed motions do not join into one procedure.
    #[error("internal: joining the resumed motions: {0}")]
    Join(#[source] SequenceError),
}

/// A planned hold.
#[derive(Debug, Clone)]
pub struct Hold {
    /// The time held from, snapped to its tick (s, the procedure's time).
    pub at: f64,
    /// The phase of the motion it stops in.
    pub from_step: Phase,
    pub holding: Holding,
    pub stop: StopSummary,
    /// The stop's schedule from the procedure's row at `at` to rest (rows named by the phase it
    /// stops in); one control period at rest when already still.
    pub schedule: Schedule,
    /// Where it rests (the planning configuration: angles, then the stage when there is one).
    pub rest: Config,
    /// The tick of `at` and the index of the procedure's motion that contains it (`None` past
    /// the last motion).
    tick: Tick,
    span: Option<usize>,
}

impl Hold {
    /// When it rests, in the procedure's time (s): `at` plus the stop's duration.
    pub fn rest_t(&self) -> f64 {
        self.at + self.stop.time_s
    }
}

/// Plans the hold from `procedure`'s schedule at `at` (see the module documentation).
pub(crate) fn plan_hold(
    scene: &Scene,
    collision: &SceneCollision,
    procedure: &Procedure,
    at: f64,
    options: &SequenceOptions,
) -> Result<Hold, HoldError> {
    let schedule = &procedure.schedule;
    let period = procedure.period;
    let (q, step, row_t, at) = state_at(schedule, at, period).map_err(|e| match e {
        AbortError::Invalid(e) => HoldError::Invalid(e),
        AbortError::Internal(e) => HoldError::Internal(e),
        // `state_at` only refuses the request.
        AbortError::NoRetreat { step, at, reason } => HoldError::NoStop { step, at, reason },
    })?;
    let tick = period.nearest(at).unwrap_or(0);
    let span = period.nearest(row_t).and_then(|k| procedure.spans.iter().position(|s| k <= s.ticks.1));
    let holding = span.and_then(|i| procedure.spans.get(i)).map_or(Holding::Nothing, |s| s.holding);
    let dof = scene.robot.dof();
    if q.len() != dof + usize::from(scene.stage.is_some()) {
        return Err(AbortRequestError::Dimension.into());
    }
    let stage = if scene.stage.is_some() { q[dof] } else { scene.start_stage };
    let origin = collision.model.state(&q[..dof], stage).map_err(AbortRequestError::State)?;
    let ctx =
        Context::new(scene, collision, options.guide).map_err(|e| HoldError::Internal(AbortInternal::Context(e)))?;
    let timing = SegmentTiming { ctx: &ctx, scene, collision, options };
    let stopped = plan_stop(
        &timing,
        (scene, collision),
        (procedure, schedule),
        (tick, period),
        span.unwrap_or(usize::MAX),
        &origin,
    )
    .map_err(|reason| HoldError::NoStop { step, at, reason })?;
    let rest = timing.config(&stopped.end);
    let piece = match stopped.piece {
        Some(p) => p,
        None => {
            // Already still: one control period at rest, so that the hold has a schedule.
            let trajectory = Trajectory::new(vec![0.0, period.seconds(1)], vec![q.clone(), q.clone()])
                .map_err(|e| HoldError::Internal(AbortInternal::Hold(e)))?;
            Piece {
                label: "hold".into(),
                phase: step,
                holding,
                event_at_end: None,
                allowed: collision.touch_nothing.clone(),
                trajectory,
                displacement_bound_mm: 0.0,
                tip_travel_mm: 0.0,
                peak_cable_speed: None,
                sampled: false,
                pipeline_times: None,
            }
        }
    };
    let assembly = assemble(&scene.robot, scene.stage.is_some(), options.period, q, &[&piece])
        .map_err(|e| HoldError::Internal(AbortInternal::Assembly(e)))?;
    Ok(Hold { at, from_step: step, holding, stop: stopped.summary, schedule: assembly.schedule, rest, tick, span })
}

/// Plans the resumption of `hold` (planned on `procedure`), see the module documentation.
pub(crate) fn plan_resume(
    scene: &Scene,
    collision: &SceneCollision,
    procedure: &Procedure,
    hold: &Hold,
    options: &SequenceOptions,
) -> Result<Procedure, ResumeError> {
    let period: ControlPeriod = procedure.period;
    let Some(index) = hold.span else { return Err(ResumeError::NothingLeft) };
    let Some(span) = procedure.spans.get(index) else { return Err(ResumeError::NothingLeft) };
    // The interrupted motion's step and its place among the step's pieces.
    let Some((m, j)) = procedure.motion_place(index) else { return Err(ResumeError::NothingLeft) };
    let original = &procedure.steps[m].pieces[j];
    let ctx = Context::new(scene, collision, options.guide).map_err(ResumeError::Context)?;
    let timing = SegmentTiming { ctx: &ctx, scene, collision, options };
    let k1 = span.ticks.1;
    let label = format!("resume {}", original.label);
    let resumed: Option<Piece> = if hold.tick >= k1 {
        None
    } else if original.displacement_bound_mm == 0.0 {
        // A dwell: the rest of its ticks from the hold's time, at the rest point.
        let n = k1 - hold.tick;
        let times: Vec<f64> = (0..=n).map(|k| period.seconds(k)).collect();
        let configs = vec![hold.rest.clone(); times.len()];
        let trajectory = Trajectory::new(times, configs).map_err(ResumeError::Dwell)?;
        Some(Piece { label: label.clone(), trajectory, ..original.clone() })
    } else {
        let path = remaining_path(&procedure.schedule, period, (hold.tick, &hold.rest), k1)
            .ok_or(ResumeError::NotOnPath { at: hold.at })?;
        let piece = timing
            .timed_path(&path, original.holding, (&label, original.phase, &original.allowed), original.event_at_end)
            .map_err(|source| ResumeError::Timing { label: original.label.clone(), source })?;
        if let Some(p) = &piece {
            if !certify(scene, collision, &timing, p) {
                return Err(ResumeError::NotCertified { label: original.label.clone() });
            }
        }
        piece
    };
    let mut steps = Vec::with_capacity(procedure.steps.len() - m);
    let mut current = procedure.steps[m].clone();
    current.pieces = resumed.into_iter().chain(current.pieces[j + 1..].iter().cloned()).collect();
    if !current.pieces.is_empty() {
        steps.push(current);
    }
    steps.extend(procedure.steps[m + 1..].iter().cloned());
    if steps.is_empty() {
        return Err(ResumeError::NothingLeft);
    }
    let mut resumed = join_steps(scene, collision, options.period, hold.rest.clone(), steps)
        .map_err(|f| ResumeError::Join(f.error))?;
    // The same motions, placed for the same head.
    resumed.world_from_head = procedure.world_from_head;
    Ok(resumed)
}

/// The schedule's path from a stop's rest point to the motion's end tick `k1`: the rest point,
/// then the rows after it (the path the stop braked along is the rows from its `tick` on, and
/// the stop ends on it). `None` when the rest point is on none of its segments.
pub(crate) fn remaining_path(
    schedule: &Schedule,
    period: ControlPeriod,
    (tick, rest): (Tick, &Config),
    k1: Tick,
) -> Option<Vec<Config>> {
    let rows: Vec<Config> = (tick..=k1).map(|k| config_at(schedule, period.seconds(k))).collect::<Option<_>>()?;
    // The first segment the rest point lies on (the stop only moves forward along the path).
    let on = (0..rows.len().saturating_sub(1)).find(|&i| distance_to_segment(rest, &rows[i], &rows[i + 1]) < 1e-6)?;
    let mut path = vec![rest.clone()];
    for q in &rows[on + 1..] {
        if path.last().is_none_or(|p| euclid(p, q) > 1e-9) {
            path.push(q.clone());
        }
    }
    Some(path)
}

/// Euclidean distance of two configurations.
pub(crate) fn euclid(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt()
}

/// Euclidean distance of the configuration `p` from the straight segment `a`–`b`.
fn distance_to_segment(p: &[f64], a: &[f64], b: &[f64]) -> f64 {
    let ab: Vec<f64> = a.iter().zip(b).map(|(x, y)| y - x).collect();
    let len2: f64 = ab.iter().map(|v| v * v).sum();
    let s = if len2 > 0.0 {
        (p.iter().zip(a).zip(&ab).map(|((p, a), d)| (p - a) * d).sum::<f64>() / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let foot: Vec<f64> = a.iter().zip(&ab).map(|(a, d)| a + d * s).collect();
    euclid(p, &foot)
}
