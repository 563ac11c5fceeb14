//! The answer to a head update: the cheapest decision whose plan is still proven against the
//! reported head, with its solids grown by the report's widening
//! ([`PoseUncertainty::widening`]), for at least the next `horizon` seconds:
//! 1. `continue`: the current plan itself ([`certify_remainder`]);
//! 2. `replanned`, the swab (or the tool) outside the mouth zone: the stop along the current
//!    path (the abort's), then the task's remainder planned again against the reported head
//!    from where it rests, starting with the step under way (only when that step has not yet
//!    changed what is held: a grasp that gripped, a break that broke, is not restarted);
//! 3. `reanchored`, the swab in the mouth zone during a head-frame step and the head moved
//!    little: the rest of those steps moved with the head ([`crate::replan`]'s `reanchor`);
//! 4. `retreat_and_retry`, the swab in the mouth zone: the abort's stop and way out of the mouth
//!    along the reported head's corridor, then the task again from its `insert` step;
//! 5. `abort`: the certified retreat to park, planned against the reported head; when the
//!    robot is already within the margin plus the widening of the reported head (the head came
//!    onto it between two reports, so that no motion from where it is keeps the margin), the
//!    escape: the same retreat planned and certified keeping what the state still keeps less
//!    [`ESCAPE_SLACK_MM`] (`Replan::margin`, never under [`ESCAPE_FLOOR_MM`]), and a tip pressed
//!    beyond its allowance allowed that much deeper, so that the way out is proven not to come
//!    nearer than where it starts.
//!
//! Every new plan is planned with the scene's margin against the reported head (the best
//! estimate of where it is), then certified with the widening from its first row, the state at
//! `at`, whose first motion continues the current plan's (the stop from motion). The answer says
//! how far each plan is proven (`certified_until`); past it a controller needs a newer answer.
//! When not even the abort is proven for the horizon, the answer is an error: nothing to do that
//! is known to be free.

use std::collections::BTreeMap;
use std::fmt;

use nalgebra::{Isometry3, Point3};
use thiserror::Error;

use kinematics::forward::base_from_tip;
use kinematics::KinematicsError;
use planner::collision::{AllowedContacts, SceneCollision, State, Swab};
use planner::geometry::Rig;
use planner::pipeline::MouthZone;
use planner::scene::task::Step;
use planner::scene::{HeadError, PoseUncertainty, Scene};

use planner::timing::{ControlPeriod, Tick};

use super::certify::{certify_remainder, certify_schedule, Certified, CertifyError, CertifyFailure};
use super::reanchor::{reanchor, HeadMotion};
use crate::abort::{plan_stop_at, plan_way_out, AbortError, Retreat, RetreatError};
use crate::schedule::Schedule;
use crate::sequencer::{plan_remainder, Phase, Procedure, SequenceOptions, SequenceStart};
use crate::steps::Holding;
use crate::sweep::variant::VariantError;
use crate::{MouthFit, Planner, PlannerError};

/// How a head update is answered.
#[derive(Debug, Clone)]
pub struct ReplanSettings {
    /// The oldest a report is while its answer is still executed (s): from the camera's frame to
    /// the answer, plus the time until the next answer replaces it.
    pub latency: f64,
    /// Bound on the speed of every head point (mm/s).
    pub head_speed: f64,
    /// How far ahead (s) a decision must be proven: the next 0.5 s by default.
    pub horizon: f64,
    /// The report's own uncertainty; `None`: the scene head's (`head.uncertainty`).
    pub uncertainty: Option<PoseUncertainty>,
    /// How every new plan is planned (the seed, the control period...).
    pub options: SequenceOptions,
}

impl Default for ReplanSettings {
    fn default() -> Self {
        Self {
            latency: DEFAULT_LATENCY_S,
            head_speed: DEFAULT_HEAD_SPEED_MM_S,
            horizon: DEFAULT_HORIZON_S,
            uncertainty: None,
            options: SequenceOptions::default(),
        }
    }
}

/// A head update: where the camera sees the head and, when it measures it, the mouth's
/// opening. A bare pose (`Isometry3`) is a report that says nothing about the mouth: the
/// opening stays what the planner has.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadReport {
    /// `world_from_head`, absolute (as the loader computes it from the file's `head.pose`).
    pub world_from_head: Isometry3<f64>,
    /// The mouth opening (mm, `head.mouth.height`); `None`: unchanged.
    pub mouth_opening: Option<f64>,
}

impl From<Isometry3<f64>> for HeadReport {
    fn from(world_from_head: Isometry3<f64>) -> Self {
        Self { world_from_head, mouth_opening: None }
    }
}

/// A reported opening within this of the planner's (mm) is the same mouth: a camera's
/// measurement of the opening jitters by far more than this, and rebuilding the head for it
/// would change nothing the certification can see.
pub const MOUTH_OPENING_TOLERANCE_MM: f64 = 1e-6;

/// The oldest a report is while its answer is still executed: one 30 Hz camera frame to arrive
/// (33.3 ms), about 10 ms to answer, and one more frame until the next answer replaces it (the
/// closed-loop simulation shows one frame less is not enough: BENCHMARKS.md).
pub const DEFAULT_LATENCY_S: f64 = 2.0 / 30.0 + 0.010;
/// A patient's head at rest sways at a few mm/s; 30 mm/s bounds a slow deliberate motion.
pub const DEFAULT_HEAD_SPEED_MM_S: f64 = 30.0;
/// The "next 0.5 s": the time to contact the speed rule near the face keeps.
pub const DEFAULT_HORIZON_S: f64 = 0.5;

/// What to do now.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Decision {
    Continue,
    Replanned,
    Reanchored,
    RetreatAndRetry,
    Abort,
}

impl Decision {
    /// The answer's `decision` string.
    pub fn name(self) -> &'static str {
        match self {
            Decision::Continue => "continue",
            Decision::Replanned => "replanned",
            Decision::Reanchored => "reanchored",
            Decision::RetreatAndRetry => "retreat_and_retry",
            Decision::Abort => "abort",
        }
    }
}

impl fmt::Display for Decision {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Why a decision was not taken.
#[derive(Debug, Clone)]
pub enum Refusal {
    /// Its plan is proven only up to `until` (s, the current plan's clock), short of the horizon.
    NotCertified { until: f64, failure: Option<CertifyFailure> },
    /// The swab or the tool is in the mouth zone (of the planned or of the reported head).
    InMouth,
    /// Neither is: nothing to retreat from the mouth.
    OutsideMouth,
    /// The step under way already changed what is held: it cannot start again from here.
    NotRestartable { step: usize },
    /// The task has no `insert` step up to the one under way.
    NoInsert,
    /// The head moved (at the mouth's centre) or turned more than re-anchoring follows.
    TooFar { shift_mm: f64, turn_deg: f64 },
    /// The motion under way is not in a head-frame step holding the swab.
    NotHeadFrame,
    /// A moved pose is out of reach: the local solve ends this far from it (mm).
    Unreachable { position_error_mm: f64 },
    /// The motion back to the plan after the head-frame steps is not proven free.
    BackNotFree,
    /// The re-anchored rows use `ratio` times the limit of `name` at `t` (s after the update).
    Limits { name: String, ratio: f64, t: f64 },
    /// The report changed the mouth's opening (mm): the strokes were placed in the old
    /// mouth's shape, and moving them rigidly with the head does not follow a changed shape.
    MouthChanged { from_mm: f64, to_mm: f64 },
    /// The reported mouth is too small for the swab with the margin (the head model's reason):
    /// nothing is planned into it.
    MouthTooSmall { opening_mm: f64, why: HeadError },
    /// Planning the new plan failed (the planner's message).
    Planning(String),
    /// No escape: the state keeps `clearance_mm` from the grown head, the margin (`floor_mm`
    /// none: nothing to escape from, the retreat's own refusal stands), or not above `floor_mm`.
    NoEscape { clearance_mm: f64, floor_mm: Option<f64> },
}

impl fmt::Display for Refusal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Refusal::NotCertified { until, failure } => {
                write!(f, "proven against the reported head only until {until:.2} s")?;
                if let Some(x) = failure {
                    write!(f, " ({:?} in the motion from {:.2} s", x.reason, x.t0)?;
                    if let Some([a, b]) = &x.pair {
                        write!(f, ", {a} against {b}")?;
                    }
                    f.write_str(")")?;
                }
                Ok(())
            }
            Refusal::InMouth => f.write_str("the swab is in the mouth zone"),
            Refusal::OutsideMouth => f.write_str("the swab is outside the mouth zone"),
            Refusal::NotRestartable { step } => write!(f, "step {step} already changed what is held"),
            Refusal::NoInsert => f.write_str("the task has no insert step to retry"),
            Refusal::TooFar { shift_mm, turn_deg } => write!(
                f,
                "the head moved {shift_mm:.1} mm and turned {turn_deg:.1}° (re-anchoring follows up to {} mm and {}°)",
                super::reanchor::MAX_SHIFT_MM,
                super::reanchor::MAX_TURN_DEG
            ),
            Refusal::NotHeadFrame => f.write_str("the motion under way is not in a head-frame step holding the swab"),
            Refusal::Unreachable { position_error_mm } => {
                write!(f, "a moved pose is out of reach (the solve ends {position_error_mm:.2} mm from it)")
            }
            Refusal::BackNotFree => f.write_str("the motion back to the plan is not proven free"),
            Refusal::Limits { name, ratio, t } => {
                write!(f, "the re-anchored rows use {ratio:.2} × the limit of {name} {t:.2} s after the update")
            }
            Refusal::MouthChanged { from_mm, to_mm } => {
                write!(f, "the mouth's opening changed from {from_mm:.1} to {to_mm:.1} mm")
            }
            Refusal::MouthTooSmall { opening_mm, why } => {
                write!(f, "a mouth opened {opening_mm:.1} mm is too small for the swab: {why}")
            }
            Refusal::Planning(m) => write!(f, "planning: {m}"),
            Refusal::NoEscape { clearance_mm, floor_mm: None } => write!(
                f,
                "no escape: where the robot is keeps the margin from the grown head ({clearance_mm:.2} mm): nothing to escape from"
            ),
            Refusal::NoEscape { clearance_mm, floor_mm: Some(floor) } => write!(
                f,
                "no escape: the robot is {clearance_mm:.2} mm from the grown head, an escape needs more than {floor:.2} mm"
            ),
        }
    }
}

/// A new plan from the state at `at`: its first row is that state, its time 0 is `at`.
#[derive(Debug, Clone)]
pub enum NewPlan {
    /// The task (or its remainder) again: a procedure, to be re-planned again on a newer update.
    Procedure(Box<Procedure>),
    /// The retreat to park.
    Retreat(Box<Retreat>),
}

impl NewPlan {
    pub fn schedule(&self) -> &Schedule {
        match self {
            NewPlan::Procedure(p) => &p.schedule,
            NewPlan::Retreat(r) => &r.schedule,
        }
    }
}

/// What an escape gives up (mm): it keeps the state's clearance from the grown head less this,
/// and a press that far deeper than the state's (room for the motion check's cover radii).
pub const ESCAPE_SLACK_MM: f64 = 0.1;
/// The least margin an escape keeps (mm): below it the robot model's own error (the margin's
/// reason) could already touch; nothing is proven then.
pub const ESCAPE_FLOOR_MM: f64 = 0.5;

/// The answer to a head update.
#[derive(Debug, Clone)]
pub struct Replan {
    pub decision: Decision,
    /// The update's time snapped to its tick (s, the current plan's clock).
    pub at: f64,
    /// Up to when the chosen plan is proven against the reported head (s, the current plan's
    /// clock): at least `at + horizon` (or the plan's end); for `abort`, how far the whole
    /// retreat is.
    pub certified_until: f64,
    /// The widening the certification used (mm).
    pub widening: f64,
    /// The margin the certificate keeps from the grown head (mm): the scene's, or for an
    /// escape less (see the module documentation).
    pub margin: f64,
    /// For an `abort` that escapes: the margin it keeps and how much deeper than planned its
    /// contacts may press ([`loosened`] gives its rules).
    pub escape: Option<Escape>,
    /// The chosen plan's certification (its own clock: 0 is `at` for a new plan).
    pub certified: Certified,
    /// The new plan; `None` for `continue`.
    pub plan: Option<NewPlan>,
    /// The cheaper decisions refused, in order, and why.
    pub refused: Vec<(Decision, Refusal)>,
}

impl Replan {
    /// One sentence: why this decision (the refusals before it).
    pub fn reason(&self) -> String {
        let mut s = format!(
            "{}: proven against the reported head (grown by {:.2} mm) until {:.2} s",
            self.decision, self.widening, self.certified_until
        );
        for (d, r) in &self.refused {
            s.push_str(&format!("; not {d}: {r}"));
        }
        s
    }
}

/// Why a head update has no answer.
#[derive(Debug, Error)]
pub enum ReplanError {
    #[error("time {at} s is outside the plan (0 to {end} s)")]
    OutsideSchedule { at: f64, end: f64 },
    #[error("the settings: {0}")]
    Settings(&'static str),
    /// The reported pose cannot be applied (not finite).
    #[error(transparent)]
    Pose(#[from] PlannerError),
    /// A certification could not be made (a broken invariant of a plan).
    #[error("certifying: {0}")]
    Certify(#[from] CertifyError),
    /// Where the tool is at `at` (a broken invariant: the plan's own row).
    #[error("the tool's pose at the update's time: {0}")]
    Kinematics(#[from] KinematicsError),
    /// The head model cannot be built with the reported opening, not even without the swab's
    /// clearance (the uvula would rest on the tongue): no solids to prove anything against.
    #[error("the head model cannot be built with the mouth opened {opening_mm} mm ({why}): nothing is proven")]
    MouthClosed { opening_mm: f64, why: HeadError },
    /// Not even the retreat is proven against the reported head for the horizon.
    #[error("no retreat is proven against the reported head: {}", .refused.iter().map(|(d, r)| format!("not {d}: {r}")).collect::<Vec<_>>().join("; "))]
    NoRetreat { refused: Vec<(Decision, Refusal)> },
}

impl Planner {
    /// Answers a head update at `at` (s) on `current` (this planner's plan, made with the head
    /// where the planner has it now): the head is re-posed to the report's `world_from_head`
    /// and, when the report changes it, rebuilt with its mouth opening (the planner stays so),
    /// then the decisions are tried cheapest first (see [`crate::replan`]). A changed mouth is
    /// never re-anchored; a mouth too small for the swab gets no new insertion (`continue`
    /// while the plan is still proven, else `abort`).
    pub fn replan(
        &mut self,
        current: &Procedure,
        at: f64,
        report: impl Into<HeadReport>,
        settings: &ReplanSettings,
    ) -> Result<Replan, ReplanError> {
        let HeadReport { world_from_head, mouth_opening } = report.into();
        if !(settings.latency.is_finite() && settings.latency >= 0.0) {
            return Err(ReplanError::Settings("the latency must be a finite time ≥ 0 s"));
        }
        if !(settings.head_speed.is_finite() && settings.head_speed >= 0.0) {
            return Err(ReplanError::Settings("the head's speed bound must be finite and ≥ 0 mm/s"));
        }
        if !(settings.horizon.is_finite() && settings.horizon > 0.0) {
            return Err(ReplanError::Settings("the horizon must be a finite time > 0 s"));
        }
        let end = current.schedule.duration();
        let outside = ReplanError::OutsideSchedule { at, end };
        let period = current.period;
        let Some(tick) = period.nearest(at).filter(|_| at.is_finite() && at >= -0.5 * period.as_seconds()) else {
            return Err(outside);
        };
        let at = period.seconds(tick);
        let (Some(span), Some(row)) = (current.span_at(at).cloned(), current.schedule.rows.get(tick as usize)) else {
            return Err(outside);
        };
        let model = &self.collision().model;
        let here = model
            .state(&row.angles, row.stage.unwrap_or(self.scene().start_stage))
            .map_err(|source| CertifyError::Row { t: at, source })?;
        let held = span.holding.part(self.collision());
        let planned_zone = MouthZone::from_landmarks(&self.scene().head.landmarks);
        let points = tool_points(self.scene(), self.collision(), &here, held)?;
        // From where the current plan's mouth motions were placed, not where the planner's head
        // was last reported: a plan that continued through reports is still placed for its own.
        let head = &self.scene().head;
        let mouth_centre = current.world_from_head * (head.world_from_head.inverse() * head.landmarks.mouth_centre);
        let motion = HeadMotion::new(&current.world_from_head, &world_from_head, mouth_centre);
        let opened = head.params.mouth.height.0;
        let before = *self.head_pose();
        self.set_head_pose(world_from_head)?;
        let mouth = match mouth_opening {
            Some(m) if !(m.is_finite() && (m - opened).abs() <= MOUTH_OPENING_TOLERANCE_MM) => {
                match self.set_mouth_opening(m) {
                    Ok(MouthFit::Fits) => MouthChange::Changed { from_mm: opened, to_mm: m },
                    Ok(MouthFit::TooSmall(why)) => MouthChange::TooSmall { from_mm: opened, to_mm: m, why },
                    Err(e) => {
                        // A bad report changes nothing.
                        self.set_head_pose(before)?;
                        return Err(match e {
                            PlannerError::Mouth(VariantError::Head(why)) => {
                                ReplanError::MouthClosed { opening_mm: m, why }
                            }
                            e => ReplanError::Pose(e),
                        });
                    }
                }
            }
            _ => MouthChange::Same,
        };
        let scene = self.scene();
        let reported_zone = MouthZone::from_landmarks(&scene.head.landmarks);
        let in_mouth = points.iter().any(|p| planned_zone.contains(p) || reported_zone.contains(p));
        let uncertainty = settings.uncertainty.unwrap_or(scene.head.params.uncertainty);
        let widening =
            uncertainty.widening(scene.head.landmarks.corridor_length, settings.head_speed, settings.latency);
        let need = (at + settings.horizon).min(end);
        let mut refused = Vec::new();

        // 1. The plan as it is, for the horizon (checking further would cost time the answer
        // does not have; a newer update extends it).
        let c = self.certify_remainder(current, at, need, widening)?;
        if c.certified_until >= need - 1e-9 {
            let certified_until = c.certified_until;
            return Ok(Replan {
                decision: Decision::Continue,
                at,
                certified_until,
                widening,
                margin: scene.margin,
                escape: None,
                certified: c,
                plan: None,
                refused,
            });
        }
        refused.push((Decision::Continue, Refusal::NotCertified { until: c.certified_until, failure: c.failure }));
        // Every new plan's free motions keep the margin plus the widening from the head, so
        // that they certify; its guided segments (the corridor, the strokes: the mouth leaves no
        // room for much more, the clinic plan keeps 3.16 mm beyond the margin there) keep the margin and
        // are certified like the rest, as far as the horizon.
        self.set_head_growth(Some(widening))?;
        let ladder = Ladder {
            at,
            tick,
            end,
            need,
            widening,
            in_mouth,
            motion,
            span_step: span.step,
            holding: span.holding,
            phase: span.phase,
            here,
            mouth,
        };
        let answer = self.ladder(current, &ladder, settings, refused);
        self.set_head_growth(None)?;
        answer
    }

    /// Grows the head's solids by `by` mm for the free motions the planner plans from now on
    /// (they then keep the margin plus `by` from the head); `None` stops it.
    pub fn set_head_growth(&mut self, by: Option<f64>) -> Result<(), PlannerError> {
        self.collision_mut()
            .set_free_motion_growth(by.map(|w| (planner::geometry::Rig::Head, w)))
            .map_err(|source| PlannerError::Pose { rig: planner::geometry::Rig::Head, source })
    }

    /// Steps 2 to 5 of the decisions.
    fn ladder(
        &self,
        current: &Procedure,
        l: &Ladder,
        settings: &ReplanSettings,
        mut refused: Vec<(Decision, Refusal)>,
    ) -> Result<Replan, ReplanError> {
        let Ladder { at, tick, end, need, widening, in_mouth, motion, span_step, holding, .. } = *l;
        let mouth = &l.mouth;
        let scene = self.scene();
        let period = current.period;
        // A mouth too small gets nothing planned into it; a changed one is not moved rigidly.
        let into_mouth = |a: Attempt| match mouth {
            MouthChange::TooSmall { to_mm, why, .. } => {
                Attempt::Refuse(Refusal::MouthTooSmall { opening_mm: *to_mm, why: why.clone() })
            }
            _ => a,
        };
        let follow = match mouth {
            MouthChange::Same => Attempt::Reanchor,
            MouthChange::Changed { from_mm, to_mm } | MouthChange::TooSmall { from_mm, to_mm, .. } => {
                Attempt::Refuse(Refusal::MouthChanged { from_mm: *from_mm, to_mm: *to_mm })
            }
        };
        let tries: [(Decision, Attempt); 3] = if in_mouth {
            [
                (Decision::Replanned, Attempt::Refuse(Refusal::InMouth)),
                (Decision::Reanchored, follow),
                (Decision::RetreatAndRetry, into_mouth(Attempt::Retry)),
            ]
        } else {
            [
                (Decision::Replanned, into_mouth(Attempt::Restart)),
                (Decision::Reanchored, Attempt::Refuse(Refusal::OutsideMouth)),
                (Decision::RetreatAndRetry, Attempt::Refuse(Refusal::OutsideMouth)),
            ]
        };
        let job = Job { scene, collision: self.collision(), current, at, span_step, holding };
        for (decision, attempt) in tries {
            let planned = match attempt {
                Attempt::Refuse(r) => Err(r),
                Attempt::Restart => job.restart(&settings.options),
                Attempt::Retry => job.retry(&settings.options),
                Attempt::Reanchor => reanchor(scene, job.collision, current, tick, &motion, &settings.options),
            };
            match planned.and_then(|p| job.proven(p, need, widening)) {
                Ok((p, c)) => {
                    return Ok(Replan {
                        decision,
                        at,
                        certified_until: at + c.certified_until,
                        widening,
                        margin: scene.margin,
                        escape: None,
                        certified: c,
                        plan: Some(NewPlan::Procedure(Box::new(p))),
                        refused,
                    })
                }
                Err(r) => refused.push((decision, r)),
            }
        }

        // 5. The retreat to park.
        let collision = self.collision();
        let Some(rules) = current.continuation_rules(at, &collision.touch_nothing) else {
            return Err(ReplanError::OutsideSchedule { at, end });
        };
        // Where the ordinary retreat's stop comes to rest, when the margin refuses it there.
        let mut rest = None;
        let certified = match self.abort(current, &current.schedule, at, &settings.options) {
            Ok(r) => {
                let c = certify_retreat(collision, &r, &rules, period, widening)?;
                if c.certified_until < settings.horizon.min(r.schedule.duration()) - 1e-9 {
                    Err(Refusal::NotCertified { until: at + c.certified_until, failure: c.failure })
                } else {
                    Ok((r, c))
                }
            }
            Err(e) => {
                if let AbortError::NoRetreat { reason: RetreatError::NotFree { clearance, .. }, .. } = &e {
                    rest = Some(*clearance);
                }
                Err(Refusal::Planning(e.to_string()))
            }
        };
        let (retreat, c, escape) = match certified {
            Ok((r, c)) => (r, c, None),
            Err(r) => {
                refused.push((Decision::Abort, r));
                match self.escape(current, l, &rules, rest, settings)? {
                    Ok((r, c, e)) => (r, c, Some(e)),
                    Err(r) => {
                        refused.push((Decision::Abort, r));
                        return Err(ReplanError::NoRetreat { refused });
                    }
                }
            }
        };
        Ok(Replan {
            decision: Decision::Abort,
            at,
            certified_until: at + c.certified_until,
            widening,
            margin: escape.map_or(scene.margin, |e| e.margin),
            escape,
            certified: c,
            plan: Some(NewPlan::Retreat(Box::new(retreat))),
            refused,
        })
    }

    /// The escape (see the module documentation): `Ok(Err(_))` when there is none. `rest`: the
    /// clearance (from the grown head) where the ordinary retreat's stop came to rest, when the
    /// margin refused it there.
    fn escape(
        &self,
        current: &Procedure,
        l: &Ladder,
        rules: &BTreeMap<Phase, (Holding, AllowedContacts)>,
        rest: Option<f64>,
        settings: &ReplanSettings,
    ) -> Result<Result<(Retreat, Certified, Escape), Refusal>, ReplanError> {
        let (at, widening) = (l.at, l.widening);
        let collision = self.collision();
        let model = &collision.model;
        let margin = self.scene().margin;
        let table = rules.get(&l.phase).map_or_else(|| collision.touch_nothing.clone(), |(_, a)| a.clone());
        let grown =
            table.grown(model.world(), Rig::Head, widening).map_err(|source| CertifyError::Row { t: at, source })?;
        let c = model.clearance(&l.here, l.holding.part(collision), &grown);
        let start = rest.map_or(c.distance, |r| r.min(c.distance));
        if start >= margin && c.allowed_slack >= 0.0 {
            // Where it is keeps the margin: the retreat's refusal stands.
            return Ok(Err(Refusal::NoEscape { clearance_mm: start, floor_mm: None }));
        }
        let floor = ESCAPE_FLOOR_MM + ESCAPE_SLACK_MM;
        let deeper = if c.allowed_slack < 0.0 { ESCAPE_SLACK_MM - c.allowed_slack } else { 0.0 };
        // The retreat starts with a stop along the path, which may come nearer still: when its
        // rest is what the margin refuses, once more keeping what the rest keeps.
        let (mut clearance, mut again) = (start, true);
        let retreat = loop {
            if clearance.is_nan() || clearance < floor {
                return Ok(Err(Refusal::NoEscape { clearance_mm: clearance, floor_mm: Some(floor) }));
            }
            let keep = margin.min(clearance - ESCAPE_SLACK_MM);
            let relaxed = self.with_margin(keep)?;
            match relaxed.abort_with(current, at, &settings.options, deeper) {
                Ok(r) => break (r, relaxed, keep),
                Err(AbortError::NoRetreat { reason: RetreatError::NotFree { clearance: rest, .. }, .. })
                    if again && rest < clearance =>
                {
                    (clearance, again) = (rest, false);
                }
                Err(e) => return Ok(Err(Refusal::Planning(format!("escaping with {keep:.2} mm: {e}")))),
            }
        };
        let (retreat, relaxed, keep) = retreat;
        let loose = loosened(collision, rules, keep, deeper).map_err(|source| CertifyError::Row { t: at, source })?;
        let c = certify_retreat(relaxed.collision(), &retreat, &loose, current.period, widening)?;
        if c.certified_until < settings.horizon.min(retreat.schedule.duration()) - 1e-9 {
            return Ok(Err(Refusal::NotCertified { until: at + c.certified_until, failure: c.failure }));
        }
        Ok(Ok((retreat, c, Escape { margin: keep, deeper })))
    }
}

/// What an escape keeps: its margin and how much deeper its contacts may press (mm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Escape {
    pub margin: f64,
    pub deeper: f64,
}

/// `rules` with `margin` for every table and each allowed contact `deeper` mm deeper: an
/// escape's rules ([`Replan::escape`]), to certify it again against a newer report.
pub fn loosened(
    collision: &SceneCollision,
    rules: &BTreeMap<Phase, (Holding, AllowedContacts)>,
    margin: f64,
    deeper: f64,
) -> Result<BTreeMap<Phase, (Holding, AllowedContacts)>, planner::collision::CollisionError> {
    let model = &collision.model;
    rules
        .iter()
        .map(|(phase, (holding, a))| Ok((*phase, (*holding, a.loosened(model.world(), model.dof(), margin, deeper)?))))
        .collect()
}

/// The whole retreat certified (it is the last plan: a controller should know how far it holds).
fn certify_retreat(
    collision: &SceneCollision,
    retreat: &Retreat,
    rules: &BTreeMap<Phase, (Holding, AllowedContacts)>,
    period: ControlPeriod,
    widening: f64,
) -> Result<Certified, CertifyError> {
    certify_by_rows(collision, &retreat.schedule, rules, period, 0.0, retreat.schedule.duration(), widening)
}

/// [`certify_schedule`] of a schedule whose rows name their phase (a retreat's), from `at` to
/// `until` (s).
pub(crate) fn certify_by_rows(
    collision: &SceneCollision,
    schedule: &Schedule,
    rules: &BTreeMap<Phase, (Holding, AllowedContacts)>,
    period: ControlPeriod,
    at: f64,
    until: f64,
    widening: f64,
) -> Result<Certified, CertifyError> {
    let rows = &schedule.rows;
    let phase_of = |t: f64| period.nearest(t).and_then(|k| rows.get(k as usize)).and_then(|r| r.step);
    certify_schedule(collision, schedule, &phase_of, rules, at, until, widening)
}

/// What a report did to the mouth.
#[derive(Clone)]
enum MouthChange {
    Same,
    Changed { from_mm: f64, to_mm: f64 },
    TooSmall { from_mm: f64, to_mm: f64, why: HeadError },
}

/// What the ladder needs of the update.
#[derive(Clone)]
struct Ladder {
    at: f64,
    tick: Tick,
    end: f64,
    need: f64,
    widening: f64,
    in_mouth: bool,
    motion: HeadMotion,
    span_step: usize,
    holding: Holding,
    /// The phase under way and the robot's state at `at`.
    phase: Phase,
    here: State,
    mouth: MouthChange,
}

enum Attempt {
    Refuse(Refusal),
    /// The step under way again from where the stop rests.
    Restart,
    /// Out of the mouth, then the task again from its insert.
    Retry,
    /// The rest of the head-frame steps moved with the head.
    Reanchor,
}

/// What every attempt shares.
struct Job<'a> {
    scene: &'a Scene,
    collision: &'a SceneCollision,
    current: &'a Procedure,
    at: f64,
    span_step: usize,
    holding: Holding,
}

impl Job<'_> {
    fn restart(&self, options: &SequenceOptions) -> Result<Procedure, Refusal> {
        let first_holding = self.current.spans.iter().find(|s| s.step == self.span_step).map(|s| s.holding);
        if first_holding != Some(self.holding) {
            return Err(Refusal::NotRestartable { step: self.span_step });
        }
        let way = plan_stop_at(self.scene, self.collision, self.current, &self.current.schedule, self.at, options)
            .map_err(|e: AbortError| Refusal::Planning(e.to_string()))?;
        let from = SequenceStart::Step { index: self.span_step, state: way.end, holding: self.holding };
        plan_remainder(self.scene, self.collision, options, &from, Some(&way.origin), way.pieces, &mut |_, _, _| {})
            .map_err(|f| Refusal::Planning(f.error.to_string()))
    }

    fn retry(&self, options: &SequenceOptions) -> Result<Procedure, Refusal> {
        let insert = self.scene.task[..self.span_step.min(self.scene.task.len())]
            .iter()
            .rposition(|s| matches!(s, Step::Insert(_)))
            .map(|i| i + 1)
            .ok_or(Refusal::NoInsert)?;
        let way = plan_way_out(self.scene, self.collision, self.current, &self.current.schedule, self.at, options)
            .map_err(|e| Refusal::Planning(e.to_string()))?;
        let from = SequenceStart::Step { index: insert, state: way.end, holding: way.holding };
        plan_remainder(self.scene, self.collision, options, &from, Some(&way.origin), way.pieces, &mut |_, _, _| {})
            .map_err(|f| Refusal::Planning(f.error.to_string()))
    }

    /// The new plan with its certification when it is proven for the horizon (`need`, the
    /// current plan's clock).
    fn proven(&self, p: Procedure, need: f64, widening: f64) -> Result<(Procedure, Certified), Refusal> {
        let end = p.schedule.duration();
        let until = (need - self.at).min(end);
        let c = certify_remainder(self.collision, &p, 0.0, until, widening)
            .map_err(|e| Refusal::Planning(format!("certifying the new plan: {e}")))?;
        if c.certified_until < (need - self.at).min(end) - 1e-9 {
            return Err(Refusal::NotCertified { until: self.at + c.certified_until, failure: c.failure });
        }
        Ok((p, c))
    }
}

/// The tool's origin and, when something is held, its far end (the swab's tip), in the world.
fn tool_points(
    scene: &Scene,
    collision: &SceneCollision,
    state: &State,
    held: Option<&Swab>,
) -> Result<Vec<Point3<f64>>, KinematicsError> {
    let robot = &scene.robot;
    let base_from_tip = base_from_tip(robot, state.angles())?;
    let world_from_tip = collision.model.world_from_base_at(state.stage()) * base_from_tip;
    let world_from_tool = world_from_tip * robot.tip_from_tool().copied().unwrap_or_else(Isometry3::identity);
    let mut points = vec![world_from_tool * Point3::origin()];
    if let Some(s) = held {
        points.push(world_from_tool * s.tool_from_swab() * Point3::new(0.0, 0.0, s.length()));
    }
    Ok(points)
}
