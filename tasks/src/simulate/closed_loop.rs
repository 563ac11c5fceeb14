//! One simulated execution of a procedure with a moving head (see the module root).

use std::collections::BTreeMap;

use planner::collision::AllowedContacts;
use serde::Serialize;
use thiserror::Error;

use super::head_motion::{HeadMotion, HeadMotionSettings};
use crate::replan::{
    certify_by_rows, loosened, HeadReport, NewPlan, Refusal, ReplanError, ReplanSettings, MOUTH_OPENING_TOLERANCE_MM,
};
use crate::schedule::Schedule;
use crate::sequencer::{Phase, Procedure};
use crate::steps::Holding;
use crate::{Planner, PlannerError};
use planner::collision::FailureReason;

/// How the controller and the camera run.
#[derive(Debug, Clone)]
pub struct LoopSettings {
    /// The answers' settings. Its `latency` must be the oldest a report is while its answer is
    /// still executed: one frame to arrive, `answer_s`, and one more frame until the next answer
    /// replaces it ([`LoopSettings::latency`]).
    pub replan: ReplanSettings,
    pub head: HeadMotionSettings,
    /// Camera rate (Hz): a report is the true head at its frame, delivered one frame later plus
    /// `answer_s`.
    pub camera_hz: f64,
    /// The answer's time, modelled (s): a simulation that timed the answers would not repeat.
    pub answer_s: f64,
}

impl LoopSettings {
    /// The oldest a report is while its answer is executed (s): two frames and the answer.
    pub fn latency(camera_hz: f64, answer_s: f64) -> f64 {
        2.0 / camera_hz + answer_s
    }
}

impl Default for LoopSettings {
    fn default() -> Self {
        Self {
            replan: ReplanSettings { latency: Self::latency(30.0, 0.010), ..ReplanSettings::default() },
            head: HeadMotionSettings::default(),
            camera_hz: 30.0,
            answer_s: 0.010,
        }
    }
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// The task's last row reached.
    Finished,
    /// An abort's retreat followed to park.
    Aborted,
    /// A report with no proven answer: the controller stopped there (the run ends).
    NoRetreat,
    /// Still going after three times the plan's duration (retries that keep failing).
    Unfinished,
}

/// What one run measured against the true head.
#[derive(Debug, Clone, Serialize)]
pub struct RunStats {
    pub seed: u64,
    pub outcome: Outcome,
    /// Ticks executed (100 Hz with the clinic's period).
    pub ticks: usize,
    /// Smallest distance of the pairs that must keep the margin, against the true head (mm).
    pub min_clearance: f64,
    /// Ticks at which a pair that must keep the margin is below it, and at or below 0 (a
    /// collision), against the true head.
    pub below_margin: usize,
    pub below_zero: usize,
    /// Of `below_zero`, the ticks at which the true head had moved since the report answered
    /// last by no more than the widening (its mouth centre's shift plus the corridor's length
    /// times its turn): the certification's premise held, so each would be a collision the
    /// planner missed (0 expected). The others are the head outrunning the speed bound.
    pub below_zero_within_bound: usize,
    /// Ticks at which an allowed contact (the swab tip on a sampled region) presses beyond its
    /// allowance into the true head: the head came toward the pressing swab; a force-limited
    /// controller would stop there (the force is not simulated).
    pub beyond_allowance: usize,
    /// Answers by decision (`continue`, `replanned`, ...).
    pub decisions: BTreeMap<&'static str, usize>,
    /// Ticks of a plan executed past the latest answer's `certified_until` (0: every tick was
    /// proven against the last report; a retreat that runs past what its reports proved ends
    /// the run, [`Outcome::NoRetreat`]).
    pub beyond_certified: usize,
    /// The jerks' start times (s).
    pub jerks: Vec<f64>,
    /// How far this run's mouth closes (mm; 0: it does not).
    pub mouth_closes_mm: f64,
    /// For a run that ended with no proven answer: when and why.
    pub no_retreat: Option<NoRetreat>,
    /// Answers that were an escape (an `abort` keeping less than the margin, `tasks::replan`).
    pub escapes: usize,
}

/// Where a run with no proven answer ended.
#[derive(Debug, Clone, Serialize)]
pub struct NoRetreat {
    /// The tick's time (s).
    pub t: f64,
    /// How far the true head moved between the report answered last and the one refused (mm,
    /// the widening's measure).
    pub head_moved_mm: f64,
    /// `head_moved_mm` within the widening: the head kept to the speed bound, and still nothing
    /// was proven (the robot was already where the plan keeps the least room).
    pub within_bound: bool,
    /// Why the plan itself was refused (`continue`), when it was a motion that failed: the
    /// widened margin, an allowance (the head came onto a pressing tip), ...; and the pair.
    /// `retreat_unproven`: a retreat under way that the reports no longer proved.
    pub plan_failure: Option<&'static str>,
    pub plan_pair: Option<String>,
    /// The refusals, each decision's.
    pub why: String,
}

#[derive(Debug, Error)]
pub enum LoopError {
    #[error(transparent)]
    Replan(ReplanError),
    #[error(transparent)]
    Pose(#[from] PlannerError),
    #[error("the plan's row at tick {0} is not a state of the robot")]
    Row(usize),
}

/// What the controller executes: a plan, the rules of its phases, and where it started.
struct Current {
    procedure: Option<Procedure>,
    schedule: Schedule,
    rules: BTreeMap<Phase, (Holding, AllowedContacts)>,
    /// Global tick of its row 0.
    start: usize,
}

impl Current {
    fn phase(&self, local: usize) -> Option<Phase> {
        match &self.procedure {
            Some(p) => p.phase_at(p.period.seconds(local as u64)),
            None => self.schedule.rows.get(local).and_then(|r| r.step),
        }
    }
}

/// Runs `procedure` (planned by `planner`, with the head where it is) against a head moving as
/// `seed` draws it; `planner` is cloned twice (the controller's, the truth's).
pub fn run(planner: &Planner, procedure: &Procedure, seed: u64, s: &LoopSettings) -> Result<RunStats, LoopError> {
    let period = procedure.period.as_seconds();
    let planned_head = *planner.head_pose();
    let mut service = planner.clone();
    let mut truth = planner.clone();
    // Long enough for a retry or two (the motion keeps its last offset past the draw).
    let duration = procedure.schedule.duration();
    let motion = HeadMotion::draw(seed, (3.0 * duration / period) as usize, period, duration, &s.head);
    let mut stats = RunStats {
        seed,
        outcome: Outcome::Finished,
        ticks: 0,
        min_clearance: f64::INFINITY,
        below_margin: 0,
        below_zero: 0,
        below_zero_within_bound: 0,
        beyond_allowance: 0,
        decisions: BTreeMap::new(),
        beyond_certified: 0,
        jerks: motion.jerks.iter().map(|j| j.t0).collect(),
        mouth_closes_mm: motion.closing.as_ref().map_or(0.0, |c| c.mm),
        no_retreat: None,
        escapes: 0,
    };
    let mut current = Current {
        procedure: Some(procedure.clone()),
        schedule: procedure.schedule.clone(),
        rules: procedure.phases.clone(),
        start: 0,
    };
    let frame = 1.0 / s.camera_hz;
    let mut next_frame = 0usize;
    let mut certified_until = f64::INFINITY; // the plan as made: proven for the still head
    let margin = planner.scene().margin;
    let head = &planner.scene().head;
    let uncertainty = s.replan.uncertainty.unwrap_or(head.params.uncertainty);
    let lever = head.landmarks.corridor_length;
    let widening = uncertainty.widening(lever, s.replan.head_speed, s.replan.latency);
    let mouth_in_head = planned_head.inverse() * head.landmarks.mouth_centre;
    let opening = head.params.mouth.height.0;
    // When the report answered last was captured (s).
    let mut answered: Option<f64> = None;
    // How far the true head moved from `then` to `now` (s): a bound on every point within the
    // corridor's length of the mouth, the widening's own terms; each jaw moves by half the
    // opening's change (the model opens it symmetrically).
    let moved_since = |then: f64, now: f64| {
        let (a, b) = (planned_head * motion.at(then), planned_head * motion.at(now));
        let moved = b * a.inverse();
        let mouth = a * mouth_in_head;
        let jaw = 0.5 * (motion.closed_by(now) - motion.closed_by(then)).abs();
        (moved * mouth - mouth).norm() + lever * moved.rotation.angle() + jaw
    };
    let mut k = 0usize;
    loop {
        if k >= motion.offsets.len() {
            stats.outcome = Outcome::Unfinished;
            return Ok(stats);
        }
        let t = k as f64 * period;
        // Reports delivered by now: the head at frame j, delivered at j·frame + frame + answer.
        while (next_frame as f64) * frame + frame + s.answer_s <= t + 1e-9 {
            let captured = next_frame as f64 * frame;
            next_frame += 1;
            let local = (k - current.start) as f64 * period;
            let Some(p) = current.procedure.as_ref() else {
                // A retreat is followed to its end (there is nothing to switch to), each report
                // proving what is left of it for the horizon again: proven, the report counts as
                // answered; not, it runs on while the last proven report still covers the head
                // (its latency), and past that the run ends.
                if local > current.schedule.duration() {
                    continue;
                }
                service.set_head_pose(planned_head * motion.at(captured))?;
                let open = opening - motion.closed_by(captured);
                if (open - service.scene().head.params.mouth.height.0).abs() > MOUTH_OPENING_TOLERANCE_MM
                    && service.set_mouth_opening(open).is_err()
                {
                    certified_until = certified_until.min(answered.unwrap_or(0.0) + s.replan.latency);
                    *stats.decisions.entry("retreat_unproven").or_default() += 1;
                    continue;
                }
                let until = (local + s.replan.horizon).min(current.schedule.duration());
                let c = certify_by_rows(
                    service.collision(),
                    &current.schedule,
                    &current.rules,
                    procedure.period,
                    local,
                    until,
                    widening,
                );
                match c {
                    Ok(c) if c.certified_until >= until - 1e-9 => {
                        answered = Some(captured);
                        certified_until = t + (c.certified_until - local);
                        *stats.decisions.entry("retreat_proven").or_default() += 1;
                    }
                    _ => {
                        // What the last proven report proved holds only while the head is
                        // within the widening of it: for the latency after its frame.
                        certified_until = certified_until.min(answered.unwrap_or(0.0) + s.replan.latency);
                        *stats.decisions.entry("retreat_unproven").or_default() += 1;
                    }
                }
                continue;
            };
            if local > p.schedule.duration() {
                continue;
            }
            let reported = HeadReport {
                world_from_head: planned_head * motion.at(captured),
                mouth_opening: Some(opening - motion.closed_by(captured)),
            };
            match service.replan(p, local, reported, &s.replan) {
                Ok(a) => {
                    answered = Some(captured);
                    *stats.decisions.entry(a.decision.name()).or_default() += 1;
                    certified_until = t + (a.certified_until - local);
                    match a.plan {
                        None => {}
                        Some(NewPlan::Procedure(new)) => {
                            current = Current {
                                schedule: new.schedule.clone(),
                                rules: new.phases.clone(),
                                procedure: Some(*new),
                                start: k,
                            };
                        }
                        Some(NewPlan::Retreat(r)) => {
                            let mut rules =
                                p.continuation_rules(local, &service.collision().touch_nothing).unwrap_or_default();
                            if let Some(e) = a.escape {
                                rules = loosened(service.collision(), &rules, e.margin, e.deeper)
                                    .map_err(|e| LoopError::Pose(PlannerError::Collision(e)))?;
                                stats.escapes += 1;
                            }
                            current = Current { procedure: None, schedule: r.schedule.clone(), rules, start: k };
                        }
                    }
                }
                Err(e @ (ReplanError::NoRetreat { .. } | ReplanError::MouthClosed { .. })) => {
                    *stats.decisions.entry("no_retreat").or_default() += 1;
                    stats.outcome = Outcome::NoRetreat;
                    let moved = moved_since(answered.unwrap_or(0.0), captured);
                    // Why the plan itself stopped holding: the first refusal's failure.
                    let first = match &e {
                        ReplanError::NoRetreat { refused } => refused.first().and_then(|(_, r)| match r {
                            Refusal::NotCertified { failure: Some(f), .. } => {
                                Some((f.reason, f.pair.as_ref().map(|[a, b]| format!("{a} vs {b}"))))
                            }
                            _ => None,
                        }),
                        _ => None,
                    };
                    stats.no_retreat = Some(NoRetreat {
                        t,
                        head_moved_mm: moved,
                        within_bound: moved <= widening,
                        plan_failure: first.as_ref().map(|(r, _)| match r {
                            FailureReason::Collision => "collision",
                            FailureReason::Margin => "margin",
                            FailureReason::Allowance => "allowance",
                            FailureReason::Unproven => "unproven",
                        }),
                        plan_pair: first.and_then(|(_, p)| p),
                        why: e.to_string(),
                    });
                    return Ok(stats);
                }
                Err(e) => return Err(LoopError::Replan(e)),
            }
        }
        let local = k - current.start;
        let Some(row) = current.schedule.rows.get(local) else {
            stats.outcome = if current.procedure.is_some() { Outcome::Finished } else { Outcome::Aborted };
            return Ok(stats);
        };
        if t > certified_until + 1e-9 {
            if current.procedure.is_some() {
                stats.beyond_certified += 1;
            } else {
                // A retreat the reports no longer prove: nothing is, as for a report with no
                // proven answer; the controller stops there, unproven, and the run ends.
                *stats.decisions.entry("no_retreat").or_default() += 1;
                stats.outcome = Outcome::NoRetreat;
                let moved = moved_since(answered.unwrap_or(0.0), t);
                stats.no_retreat = Some(NoRetreat {
                    t,
                    head_moved_mm: moved,
                    within_bound: moved <= widening,
                    plan_failure: Some("retreat_unproven"),
                    plan_pair: None,
                    why: "the retreat under way is no longer proven against the reports since".into(),
                });
                return Ok(stats);
            }
        }
        // Against the true head, with the rules of the tick's phase.
        truth.set_head_pose(planned_head * motion.at(t))?;
        let open_now = opening - motion.closed_by(t);
        if (open_now - truth.scene().head.params.mouth.height.0).abs() > MOUTH_OPENING_TOLERANCE_MM {
            truth.set_mouth_opening(open_now)?;
        }
        let phase = current.phase(local).ok_or(LoopError::Row(k))?;
        let (holding, table) = current.rules.get(&phase).ok_or(LoopError::Row(k))?;
        let model = &truth.collision().model;
        let state = model.state(&row.angles, row.stage.unwrap_or(0.0)).map_err(|_| LoopError::Row(k))?;
        let c = model.clearance(&state, holding.part(truth.collision()), table);
        stats.min_clearance = stats.min_clearance.min(c.distance);
        stats.below_margin += usize::from(c.distance < margin);
        stats.below_zero += usize::from(c.distance <= 0.0);
        if c.distance <= 0.0 {
            stats.below_zero_within_bound += usize::from(moved_since(answered.unwrap_or(0.0), t) <= widening);
        }
        stats.beyond_allowance += usize::from(c.allowed_slack < 0.0);
        stats.ticks += 1;
        k += 1;
    }
}
