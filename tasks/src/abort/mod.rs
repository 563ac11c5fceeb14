//! Abort: a certified retreat from the state a procedure's schedule is in at time `t` to park.
//!
//! The state is the schedule's row at `t` snapped to the nearest tick of the control period. The schedule must be the scene's
//! procedure as planned with the same seed (every row's phase the planned one, see
//! [`Procedure::check_phases`]): what the tool holds comes from the planned motion that
//! contains `t`, never from the phase's name; the phase of the row ending that motion says
//! where the swab is and so which way out:
//! - in the mouth (`insert`, `sample`, `retract`): from a sampling position the tip is first
//!   lifted off the nearest target along its normal (with the sampling contacts), then brought
//!   back to the corridor's end turning about the mouth centre as the strokes do, touching
//!   nothing (when the head moved since the strokes were placed, the shaft crosses the mouth
//!   off its centre: the lift turns about where it crosses and the way back brings the pivot
//!   over to the centre); then, with the tip on the corridor's axis and the swab along it, straight out
//!   along the corridor to the pre-insertion pose, touching nothing;
//! - in the tube (`tube`, `break`, `break_handle`): straight up the tube's axis until the swab
//!   tip (the break point, for the handle part) is clear of the rim, with the step's contacts;
//! - at the swab holder (`grasp`, `grasp_lift`): along the hole's axis, back up to the grasp's
//!   approach height empty-handed, or on with the lift until the swab's tip end is clear of the
//!   holder (its tip may rest on the hole's floor, as in the lift);
//! - then a free motion to the park (start) configuration through `planner::pipeline`.
//!
//! Every guided leg is certified pair by pair ([`Context::segment`]); the free motion by the
//! pipeline's final check. Each leg is time-scaled from rest to rest with the sequencer's limits
//! (cables, stage, the swab-tip cap in the mouth zone).
//!
//! Before the legs, the abort stops (`stop`): from the schedule's state and velocity at `t`,
//! braking along the schedule's own path within the same limits, so that the retreat's schedule
//! continues the procedure's at `t` (its first row is the procedure's row at `t`, its first
//! interval continues the procedure's interval before `t`); the legs start where it comes to
//! rest, on the path of the motion that contains `t`. A schedule at rest at `t` (a dwell, the
//! end of a motion) needs no stop.
//!
//! Modules: `stop` (the stop from motion, [`StopBy`], [`StopSummary`]).

pub(crate) mod stop;

pub use stop::{stop_sweep, StopBy, StopSummary, StopSweep, WINDOW};

use nalgebra::{Point3, Unit};
use thiserror::Error;

use planner::collision::{AllowedContact, AllowedContacts, CollisionError, PartId, SceneCollision, State};
use planner::pipeline::PlanFailure;
use planner::scene::Scene;
use planner::space::Config;
use planner::timing::{ControlPeriod, TimingError, Trajectory};

use crate::guided::{line, pivot_line, pivot_line_moving, AxisRule, Waypoint};
use crate::schedule::Schedule;
use crate::sequencer::sequence::{SegmentTiming, SegmentTimingError, DEPART};
use crate::sequencer::{assemble, AssemblyError, Phase, Piece, Procedure, SequenceOptions};
use crate::steps::sample::LIFT_GAP;
use crate::steps::tube::ABOVE_RIM;
use crate::steps::{Context, Holding, Segment, StepFailure, PRESS_TOLERANCE, RIM_CONTACT};
use planner::scene::task::{InsertParams, Step, StepKind};

/// Phase of the retreat's guided rows, and of its free motion's.
pub const RETREAT: Phase = Phase::Retreat;
pub const RETREAT_PARK: Phase = Phase::RetreatPark;

/// How far from the corridor's axis (mm) and its direction (rad) the tip may be to back out
/// along it.
const ON_AXIS: f64 = 0.5;
const ON_AXIS_ANGLE: f64 = 0.02;
/// How far off the mouth's centre the shaft must cross the mouth for the lift to turn about
/// where it crosses instead (mm): the plan's own strokes turn about the centre itself.
const PIVOT_OFF_CENTRE: f64 = 0.01;
/// Extra lifts beyond the approach's height tried in turn (mm).
const LIFT_EXTRA: [f64; 7] = [0.0, 1.0, 2.0, 3.0, 5.0, 7.0, 10.0];

/// Why there is no retreat.
#[derive(Debug, Error)]
pub enum AbortError {
    /// The request is wrong (a time outside the schedule, a schedule without step names).
    #[error(transparent)]
    Invalid(#[from] AbortRequestError),
    /// No retreat found.
    #[error("no retreat from `{step}` at {at} s: {reason}")]
    NoRetreat {
        step: Phase,
        at: f64,
        #[source]
        reason: RetreatError,
    },
    /// Something that should not fail did.
    #[error("internal: {0}")]
    Internal(#[source] AbortInternal),
}

/// Why an abort request does not fit its schedule or procedure.
#[derive(Debug, Error)]
pub enum AbortRequestError {
    #[error("the schedule has no rows")]
    NoRows,
    /// `at` is more than half a control period before the first row or after the last.
    #[error("time {at} s is outside the schedule ({first} to {last} s, to half a control period of {period} s)")]
    Outside { at: f64, first: f64, last: f64, period: f64 },
    #[error("the schedule has no `step` column: what is held is not known")]
    NoStepColumn,
    /// The row's phase is not the planned procedure's at its time.
    #[error("the schedule's row at {t} s is in phase `{found}`, the planned procedure's in `{planned}`")]
    PhaseMismatch { t: f64, found: Phase, planned: Phase },
    #[error("the schedule's row at {t} s is past the planned procedure's end: what is held is not known")]
    PastEnd { t: f64 },
    #[error("the schedule does not fit the scene's robot and stage")]
    Dimension,
    /// The schedule's configuration at `at` is not a state of the robot (beyond its limits).
    #[error("{0}")]
    State(#[source] CollisionError),
}

/// Why no certified retreat was found from a valid starting point.
#[derive(Debug, Error)]
pub enum RetreatError {
    /// The contacts a guided leg allows are not valid for the scene.
    #[error("{0}")]
    Contacts(#[source] StepFailure),
    /// A guided leg cannot be followed or certified.
    #[error("{0}")]
    Leg(#[source] StepFailure),
    /// Lifting the tip off the target it touches fails.
    #[error("lift off the target: {0}")]
    LiftOff(#[source] StepFailure),
    /// The longest lift off the target tried still ends within the margin.
    #[error("lift off the target: lifted {lifted:.1} mm, still within the margin")]
    LiftTooShort { lifted: f64 },
    /// The guided legs' end (or the start, without them) keeps no margin, so the free motion
    /// to park cannot start there.
    #[error(
        "the retreat's {} does not keep the margin ({clearance:.3} mm{}): no free motion can start there",
        if *.guided { "guided end" } else { "start" },
        .pair.as_ref().map_or_else(String::new, |[a, b]| format!(", {a} against {b}"))
    )]
    NotFree { guided: bool, clearance: f64, pair: Option<[String; 2]> },
    /// A guided leg's time scaling.
    #[error("{label}: {source}")]
    Timing {
        label: String,
        #[source]
        source: SegmentTimingError,
    },
    /// The free motion to park.
    #[error("free motion to park: {0}")]
    FreeMotion(#[source] PlanFailure),
    /// The stop's path leaves the schedule (its rows end before the motion does).
    #[error("stop: the schedule ends before the motion that contains the abort's time")]
    StopOutsideSchedule,
    #[error("stop: {0}")]
    StopTrajectory(#[source] TimingError),
    /// Where the stop ends is not a state of the collision model.
    #[error("stop: {0}")]
    StopState(#[source] CollisionError),
}

/// What failed in the abort planner where nothing should (the failure kind `internal`).
#[derive(Debug, Error)]
pub enum AbortInternal {
    #[error("{0}")]
    ControlPeriod(#[source] TimingError),
    /// The steps' context (the swab's handle part, the guide's robot model).
    #[error("{0}")]
    Context(#[source] StepFailure),
    /// The scene's park configuration is not a state of the collision model.
    #[error("{0}")]
    Park(#[source] CollisionError),
    /// The one-tick hold at park is not a trajectory.
    #[error("{0}")]
    Hold(#[source] TimingError),
    /// The legs do not join into one trajectory and schedule.
    #[error("{0}")]
    Assembly(#[source] AssemblyError),
}

/// A planned retreat.
#[derive(Debug, Clone)]
pub struct Retreat {
    /// The schedule's phase at `at`.
    pub from_step: Phase,
    pub at: f64,
    pub holding: Holding,
    /// Where it starts (the schedule at `at`).
    pub start: State,
    /// How it came to rest before the retreat's legs (the first piece when it moved).
    pub stop: StopSummary,
    /// The timed legs in order: the stop (named by the phase it stops in), the guided legs named
    /// [`RETREAT`], the free motion [`RETREAT_PARK`].
    pub pieces: Vec<Piece>,
    pub trajectory: Trajectory,
    /// Resampled at the control period, rows named by their leg's step name.
    pub schedule: Schedule,
    /// Smallest certified clearance over the legs (mm).
    pub min_clearance: f64,
}

impl Retreat {
    pub fn duration(&self) -> f64 {
        self.trajectory.duration()
    }
}

/// Where the retreat starts: `at` snapped to the nearest tick of `period` (any time within half
/// a tick of one is that tick), the schedule's state there, the phase and time of the row ending
/// the motion that contains it, and the snapped time. A time more than half a tick before the
/// first row or after the last is outside the schedule.
pub fn state_at(schedule: &Schedule, at: f64, period: ControlPeriod) -> Result<(Config, Phase, f64, f64), AbortError> {
    let rows = &schedule.rows;
    let (Some(first), Some(last)) = (rows.first(), rows.last()) else {
        return Err(AbortRequestError::NoRows.into());
    };
    let outside = || {
        AbortError::from(AbortRequestError::Outside { at, first: first.t, last: last.t, period: period.as_seconds() })
    };
    let tick = period.nearest(at).ok_or_else(outside)?;
    let (Some(k_first), Some(k_last)) = (period.nearest(first.t), period.nearest(last.t)) else {
        return Err(outside());
    };
    if tick < k_first || tick > k_last {
        return Err(outside());
    }
    let at = period.seconds(tick);
    // The first row at or after `at`: it names the motion that contains `at`.
    let j = rows.iter().position(|r| period.nearest(r.t).is_some_and(|k| k >= tick)).unwrap_or(rows.len() - 1);
    let row = &rows[j];
    let Some(step) = row.step else {
        return Err(AbortRequestError::NoStepColumn.into());
    };
    let config = |r: &crate::schedule::ScheduleRow| {
        let mut q = r.angles.clone();
        q.extend(r.stage);
        q
    };
    let q = if j == 0 || row.t == at {
        config(row)
    } else {
        // A schedule with rows sparser than the ticks: between its rows.
        let prev = &rows[j - 1];
        let s = (at - prev.t) / (row.t - prev.t);
        config(prev).iter().zip(config(row)).map(|(a, b)| a + (b - a) * s).collect()
    };
    Ok((q, step, row.t, at))
}

/// The abort's stop and guided legs from the schedule's state at `at`, without the free motion
/// to park (a re-plan's way out of the mouth before it tries again).
pub(crate) fn plan_way_out(
    scene: &Scene,
    collision: &SceneCollision,
    procedure: &Procedure,
    schedule: &Schedule,
    at: f64,
    options: &SequenceOptions,
) -> Result<WayOut, AbortError> {
    with_planner(scene, collision, options, |p| p.way_out(procedure, schedule, at))
}

/// Runs `f` with the abort planner of the scene (its steps' context built once).
fn with_planner<R>(
    scene: &Scene,
    collision: &SceneCollision,
    options: &SequenceOptions,
    f: impl FnOnce(&Planner) -> Result<R, AbortError>,
) -> Result<R, AbortError> {
    let ctx =
        Context::new(scene, collision, options.guide).map_err(|e| AbortError::Internal(AbortInternal::Context(e)))?;
    f(&Planner { ctx: &ctx, scene, collision, options, extra_allowance: 0.0 })
}

/// The abort's stop alone from the schedule's state at `at` (a re-plan from where it rests): as
/// [`plan_way_out`] without the guided legs.
pub(crate) fn plan_stop_at(
    scene: &Scene,
    collision: &SceneCollision,
    procedure: &Procedure,
    schedule: &Schedule,
    at: f64,
    options: &SequenceOptions,
) -> Result<WayOut, AbortError> {
    let (stopped, origin, step, holding, at) =
        with_planner(scene, collision, options, |p| p.stop_at(procedure, schedule, at))?;
    Ok(WayOut {
        summary: stopped.summary,
        origin,
        step,
        holding,
        at,
        pieces: stopped.piece.into_iter().collect(),
        end: stopped.end,
        guided: false,
        min_clearance: f64::INFINITY,
    })
}

/// Plans the retreat from the schedule's state at `at` (see the module documentation);
/// `procedure` is the scene's task planned with `options.seed`, which `schedule` follows. The
/// sampling contacts are allowed `extra_allowance` mm deeper than their press and tolerance
/// (mm, ≥ 0; 0 but for the escape of `tasks::replan` from a tip the head came onto).
pub(crate) fn plan_abort(
    scene: &Scene,
    collision: &SceneCollision,
    procedure: &Procedure,
    schedule: &Schedule,
    at: f64,
    options: &SequenceOptions,
    extra_allowance: f64,
) -> Result<Retreat, AbortError> {
    let ctx =
        Context::new(scene, collision, options.guide).map_err(|e| AbortError::Internal(AbortInternal::Context(e)))?;
    let planner = Planner { ctx: &ctx, scene, collision, options, extra_allowance };
    let WayOut { summary, origin, step, holding, at, mut pieces, end: here, guided, mut min_clearance } =
        planner.way_out(procedure, schedule, at)?;
    let no = |reason: RetreatError| AbortError::NoRetreat { step, at, reason };
    let period = ControlPeriod::from_seconds(options.period)
        .map_err(|e| AbortError::Internal(AbortInternal::ControlPeriod(e)))?;
    let park = collision.start_state(scene).map_err(|e| AbortError::Internal(AbortInternal::Park(e)))?;
    if !ctx.free(&here, holding) {
        let c = collision.model.clearance(&here, ctx.attached(holding), &collision.touch_nothing);
        let pair = c.closest.as_ref().map(planner::collision::pair_names);
        return Err(no(RetreatError::NotFree { guided, clearance: c.distance, pair }));
    }
    if let Some((p, clearance)) = planner.free_motion(&here, &park, holding).map_err(no)? {
        min_clearance = min_clearance.min(clearance);
        pieces.push(p);
    }
    let mut first = origin.angles().to_vec();
    if scene.stage.is_some() {
        first.push(origin.stage());
    }
    if pieces.iter().all(|p| p.phase != RETREAT && p.phase != RETREAT_PARK) {
        // Already parked (from the start, or where the stop came to rest): hold still for one
        // control period.
        let mut parked = here.angles().to_vec();
        if scene.stage.is_some() {
            parked.push(here.stage());
        }
        let trajectory = Trajectory::new(vec![0.0, period.seconds(1)], vec![parked.clone(), parked])
            .map_err(|e| AbortError::Internal(AbortInternal::Hold(e)))?;
        pieces.push(Piece {
            label: "hold at park".into(),
            phase: RETREAT_PARK,
            holding,
            allowed: collision.touch_nothing.clone(),
            event_at_end: None,
            trajectory,
            displacement_bound_mm: 0.0,
            tip_travel_mm: 0.0,
            peak_cable_speed: None,
            sampled: false,
            pipeline_times: None,
        });
    }
    let all: Vec<&Piece> = pieces.iter().collect();
    let assembly = assemble(&scene.robot, scene.stage.is_some(), options.period, first, &all)
        .map_err(|e| AbortError::Internal(AbortInternal::Assembly(e)))?;
    Ok(Retreat {
        from_step: step,
        at,
        holding,
        start: origin,
        stop: summary,
        pieces,
        trajectory: assembly.trajectory,
        schedule: assembly.schedule,
        min_clearance,
    })
}

/// An abort's stop and guided legs, and where they end.
pub(crate) struct WayOut {
    pub summary: StopSummary,
    /// The state at `at`.
    pub origin: State,
    /// The phase at `at` and what is held (from the plan).
    pub step: Phase,
    pub holding: Holding,
    /// `at` snapped to its tick.
    pub at: f64,
    /// The stop (when it moves), then the guided legs.
    pub pieces: Vec<Piece>,
    pub end: State,
    /// Whether there are guided legs.
    pub guided: bool,
    /// Smallest certified clearance of the guided legs (mm).
    pub min_clearance: f64,
}

struct Planner<'a> {
    ctx: &'a Context<'a>,
    scene: &'a Scene,
    collision: &'a SceneCollision,
    options: &'a SequenceOptions,
    /// Added to the sampling contacts' allowance (mm; 0 but for an escape).
    extra_allowance: f64,
}

impl Planner<'_> {
    /// The stop and the guided legs of the retreat (out of the mouth, up the tube, off the
    /// holder), without the free motion to park.
    fn way_out(&self, procedure: &Procedure, schedule: &Schedule, at: f64) -> Result<WayOut, AbortError> {
        let planner = self;
        let (stopped, origin, step, holding, at) = planner.stop_at(procedure, schedule, at)?;
        let no = |reason: RetreatError| AbortError::NoRetreat { step, at, reason };
        let start = stopped.end.clone();
        use StepKind as K;
        let segments = match step {
            Phase::Step(K::Insert | K::Sample | K::Retract) => {
                planner.out_of_mouth(&start, step == Phase::Step(K::Sample)).map_err(no)?
            }
            Phase::Step(K::Tube | K::Break) | Phase::Handle(K::Break) => {
                planner.up_the_tube(&start, holding, step).map_err(no)?
            }
            Phase::Step(K::Grasp) | Phase::GraspLift => planner.off_the_holder(&start, holding).map_err(no)?,
            _ => Vec::new(),
        };
        let mut pieces: Vec<Piece> = stopped.piece.into_iter().collect();
        let mut min_clearance = f64::INFINITY;
        let mut here = start.clone();
        for seg in &segments {
            min_clearance = min_clearance.min(seg.certificate.min_clearance);
            if let Some(p) = planner.timed(seg).map_err(no)? {
                pieces.push(p);
            }
            if let Some(s) = seg.states.last() {
                here = s.clone();
            }
        }
        Ok(WayOut {
            summary: stopped.summary,
            origin,
            step,
            holding,
            at,
            pieces,
            end: here,
            guided: !segments.is_empty(),
            min_clearance,
        })
    }

    /// The stop from the schedule's motion at `at` (see the module documentation): the stop,
    /// the state at `at`, the phase and what is held there (from the plan), and `at` snapped
    /// to its tick.
    fn stop_at(
        &self,
        procedure: &Procedure,
        schedule: &Schedule,
        at: f64,
    ) -> Result<(stop::Stop, State, Phase, Holding, f64), AbortError> {
        let (scene, collision, options) = (self.scene, self.collision, self.options);
        let period = ControlPeriod::from_seconds(options.period)
            .map_err(|e| AbortError::Internal(AbortInternal::ControlPeriod(e)))?;
        let (q, step, row_t, at) = state_at(schedule, at, period)?;
        // What is held comes from the planned motion of that row.
        let span_index = period.nearest(row_t).and_then(|k| procedure.spans.iter().position(|s| k <= s.ticks.1));
        let holding = match procedure.span_at(row_t) {
            Some(span) if span.phase == step => span.holding,
            Some(span) => {
                return Err(AbortRequestError::PhaseMismatch { t: row_t, found: step, planned: span.phase }.into())
            }
            None => return Err(AbortRequestError::PastEnd { t: row_t }.into()),
        };
        let dof = scene.robot.dof();
        if q.len() != dof + usize::from(scene.stage.is_some()) {
            return Err(AbortRequestError::Dimension.into());
        }
        let stage = if scene.stage.is_some() { q[dof] } else { scene.start_stage };
        let origin = collision.model.state(&q[..dof], stage).map_err(AbortRequestError::State)?;
        let no = |reason: RetreatError| AbortError::NoRetreat { step, at, reason };
        let tick = period.nearest(at).unwrap_or(0);
        let stopped = stop::plan_stop(
            &self.timing(),
            (scene, collision),
            (procedure, schedule),
            (tick, period),
            span_index.unwrap_or(usize::MAX),
            &origin,
        )
        .map_err(no)?;
        Ok((stopped, origin, step, holding, at))
    }

    fn none(&self) -> Result<AllowedContacts, RetreatError> {
        self.ctx.allowed(Vec::new()).map_err(RetreatError::Contacts)
    }

    /// The sampling contacts of the task (every sample step's regions, their press depth).
    fn sample_contacts(&self) -> Result<AllowedContacts, RetreatError> {
        let mut entries: Vec<AllowedContact> = Vec::new();
        for s in &self.scene.task {
            if let Step::Sample(p) = s {
                for r in &p.regions {
                    // The region's own depth: a press given as a force depends on its stiffness.
                    let depth = p.press_depth_in(self.scene.head.params.tissue.stiffness(*r));
                    let world = self.ctx.collision.model.world();
                    for g in r.wiped_groups().iter().filter(|g| world.group_index(g).is_some()) {
                        let allowance = depth + PRESS_TOLERANCE + self.extra_allowance;
                        entries.push(AllowedContact::new(PartId::SwabTip, *g, allowance));
                    }
                }
            }
        }
        entries.sort_by(|a, b| a.group.cmp(&b.group).then(b.max_penetration.total_cmp(&a.max_penetration)));
        entries.dedup_by(|a, b| a.group == b.group);
        self.ctx.allowed(entries).map_err(RetreatError::Contacts)
    }

    fn standoff(&self) -> f64 {
        self.scene
            .task
            .iter()
            .find_map(|s| if let Step::Insert(p) = s { Some(p.standoff) } else { None })
            .unwrap_or_else(|| InsertParams::default().standoff)
    }

    fn segment(
        &self,
        label: &str,
        handle: &crate::guided::Handle,
        from: &State,
        waypoints: &[Waypoint],
        holding: Holding,
        allowed: AllowedContacts,
    ) -> Result<Segment, StepFailure> {
        self.ctx.segment(label, handle, from, waypoints, holding, allowed)
    }

    /// Out of the mouth (see the module documentation).
    fn out_of_mouth(&self, start: &State, sampling: bool) -> Result<Vec<Segment>, RetreatError> {
        let scene = self.scene;
        let lm = &scene.head.landmarks;
        let tip = self.ctx.swab_tip();
        let step = self.ctx.guide.options.step;
        let depth = lm.corridor_length - scene.margin - crate::steps::insert::WALL_GAP;
        let mut segs = Vec::new();
        let mut state = start.clone();
        if sampling {
            let r = scene.swab.tip_radius;
            let pivot = lm.mouth_centre;
            let here = self.ctx.here(&tip, &state);
            let centre = here.point - here.axis.into_inner() * r;
            // Where the shaft crosses the mouth now: the mouth's centre, unless the head moved
            // since the strokes were placed; then the lift turns about where the shaft is and the
            // way back to the corridor brings the pivot over to the centre, so that no waypoint
            // turns the axis at once (a jump the guided path refuses).
            let axis = here.axis.into_inner();
            let crossing = here.point + axis * (pivot - here.point).dot(&axis);
            let crossing = if (crossing - pivot).norm() > PIVOT_OFF_CENTRE { crossing } else { pivot };
            let centres = |from: Point3<f64>, to: Point3<f64>| pivot_line(from, to, crossing, r, step);
            // The target touched (the closest region when within the margin), else the nearest:
            // lift off it along its normal when nearer than the approach.
            let off = r + scene.margin + LIFT_GAP;
            let targets = lm.targets();
            let c0 =
                self.collision.model.clearance(&state, self.ctx.attached(Holding::Swab), &self.collision.touch_nothing);
            let touched = c0
                .closest
                .as_ref()
                .map(planner::collision::pair_names)
                .and_then(|[a, b]| targets.iter().find(|t| t.region == a || t.region == b).copied());
            let nearest = touched.filter(|_| c0.distance < scene.margin).or_else(|| {
                targets.iter().copied().min_by(|a, b| (a.point - centre).norm().total_cmp(&(b.point - centre).norm()))
            });
            let mut c = centre;
            if let Some(t) = nearest {
                let n = t.normal.into_inner();
                let height = (centre - t.point).dot(&n);
                // In contact only where the step was (press, strokes, lift-off): clear of
                // everything at `t` (approach, return), nothing is allowed.
                let free = self.ctx.free(&state, Holding::Swab);
                let allowed = if free { self.none()? } else { self.sample_contacts()? };
                let base = (off - height).max(0.0);
                // Up to the approach's height above the target's plane; where the surface
                // curves nearer than that (a stroke's end), on until the margin is kept.
                let mut lifted = None;
                let mut last_error = None;
                for extra in LIFT_EXTRA {
                    let d = base + extra;
                    if d < 0.05 && free {
                        break;
                    }
                    let to = centre + n * d;
                    match self.segment(
                        "lift off the target",
                        &tip,
                        &state,
                        &centres(centre, to),
                        Holding::Swab,
                        allowed.clone(),
                    ) {
                        Ok(seg) => match seg.states.last() {
                            Some(end) if self.ctx.free(end, Holding::Swab) => {
                                lifted = Some((seg, to));
                                break;
                            }
                            _ => last_error = Some(RetreatError::LiftTooShort { lifted: d }),
                        },
                        Err(e) => last_error = Some(RetreatError::LiftOff(e)),
                    }
                }
                match (lifted, last_error) {
                    (Some((seg, to)), _) => {
                        state = seg.states.last().cloned().unwrap_or(state);
                        segs.push(seg);
                        c = to;
                    }
                    (None, Some(e)) if !free => return Err(e),
                    _ => {}
                }
            }
            let home = lm.corridor_point(depth);
            let home_centre = home - lm.corridor_direction.into_inner() * r;
            let back = pivot_line_moving(c, home_centre, crossing, pivot, r, step);
            let seg = self
                .segment("back to the corridor", &tip, &state, &back, Holding::Swab, self.none()?)
                .map_err(RetreatError::Leg)?;
            state = seg.states.last().cloned().unwrap_or(state);
            segs.push(seg);
        }
        let here = self.ctx.here(&tip, &state);
        let out = lm.corridor_point(-self.standoff());
        // Not on the corridor (the free motion to the pre-insertion pose, named `insert` too),
        // or not past the pre-insertion pose: nothing to back out of.
        let rel = here.point - lm.mouth_centre;
        let along = rel.dot(&lm.corridor_direction);
        let off_axis = (rel - lm.corridor_direction.into_inner() * along).norm();
        let on_axis = off_axis <= ON_AXIS && here.axis.angle(&lm.corridor_direction) <= ON_AXIS_ANGLE;
        if !sampling && (!on_axis || along <= -self.standoff() + 1e-6) {
            return Ok(segs);
        }
        let seg = self
            .segment(
                "out along the corridor",
                &tip,
                &state,
                &line(here.point, out, AxisRule::Fixed(lm.corridor_direction), step),
                Holding::Swab,
                self.none()?,
            )
            .map_err(RetreatError::Leg)?;
        segs.push(seg);
        Ok(segs)
    }

    /// Away from the swab holder along its hole's axis (see the module documentation): back up
    /// to the grasp's approach height empty-handed, or on with the lift until the swab's tip
    /// end is clear of the holder, the tip allowed to rest on the hole's floor as in the lift.
    fn off_the_holder(&self, start: &State, holding: Holding) -> Result<Vec<Segment>, RetreatError> {
        let scene = self.scene;
        let world_from_tool = scene.holder.world_from_swab * scene.swab.tool_from_swab.inverse();
        let down = Unit::new_normalize(world_from_tool.rotation * nalgebra::Vector3::z());
        let grip = Point3::from(world_from_tool.translation.vector);
        let tool = self.ctx.tool();
        let here = self.ctx.here(&tool, start);
        // How far the tool is above the grip, along the hole's axis.
        let raised = (grip - here.point).dot(&down);
        let (want, allowed) = match holding {
            Holding::Nothing => (crate::steps::grasp::APPROACH, self.none()?),
            _ => (
                scene.holder.hole_depth + scene.margin + crate::steps::grasp::LIFT_CLEARANCE,
                self.ctx
                    .allowed(vec![AllowedContact::new(PartId::SwabTip, "holder", crate::steps::HOLDER_REST)])
                    .map_err(RetreatError::Contacts)?,
            ),
        };
        if raised >= want {
            return Ok(Vec::new());
        }
        let to = here.point - down.into_inner() * (want - raised);
        self.straight("up the holder's axis", &tool, start, (here, to), holding, allowed)
    }

    /// One guided leg moving `handle` in a straight line from `from` (its pose at `start`) to
    /// `to`, its axis fixed.
    fn straight(
        &self,
        label: &str,
        handle: &crate::guided::Handle,
        start: &State,
        (from, to): (Waypoint, Point3<f64>),
        holding: Holding,
        allowed: AllowedContacts,
    ) -> Result<Vec<Segment>, RetreatError> {
        let waypoints = line(from.point, to, AxisRule::Fixed(from.axis), self.ctx.guide.options.step);
        Ok(vec![self.segment(label, handle, start, &waypoints, holding, allowed).map_err(RetreatError::Leg)?])
    }

    /// Up the tube's axis (see the module documentation).
    fn up_the_tube(&self, start: &State, holding: Holding, phase: Phase) -> Result<Vec<Segment>, RetreatError> {
        let scene = self.scene;
        let tube = &scene.tube;
        let up = tube.axis.into_inner();
        let (handle, above) = match holding {
            Holding::Handle => (self.ctx.break_point(), scene.margin + DEPART),
            _ => (self.ctx.swab_tip(), scene.margin + ABOVE_RIM),
        };
        let here = self.ctx.here(&handle, start);
        let height = (here.point - tube.rim_centre).dot(&up);
        if height >= above {
            return Ok(Vec::new());
        }
        let to = here.point + up * (above - height);
        let allowed = if phase == Phase::Step(StepKind::Tube) {
            self.none()?
        } else {
            self.ctx
                .allowed(vec![
                    AllowedContact::new(PartId::SwabShaft, "tube", RIM_CONTACT),
                    AllowedContact::new(PartId::SwabTip, "tube", RIM_CONTACT),
                ])
                .map_err(RetreatError::Contacts)?
        };
        self.straight("up the tube's axis", &handle, start, (here, to), holding, allowed)
    }

    fn timing(&self) -> SegmentTiming<'_> {
        SegmentTiming { ctx: self.ctx, scene: self.scene, collision: self.collision, options: self.options }
    }

    /// The free motion to `goal` with its smallest clearance; `None` when already there.
    fn free_motion(&self, from: &State, goal: &State, holding: Holding) -> Result<Option<(Piece, f64)>, RetreatError> {
        let m = self
            .timing()
            .free_motion(
                from,
                std::slice::from_ref(goal),
                holding,
                self.options.seed,
                ("free motion to park", RETREAT_PARK),
            )
            .map_err(RetreatError::FreeMotion)?;
        Ok(m.piece.map(|p| (p, m.min_clearance)))
    }

    /// A guided leg's states time-scaled as the sequencer times its segments; `None` when it does
    /// not move.
    fn timed(&self, seg: &Segment) -> Result<Option<Piece>, RetreatError> {
        self.timing().timed(seg, RETREAT).map_err(|source| RetreatError::Timing { label: seg.label.clone(), source })
    }
}
