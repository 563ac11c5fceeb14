//! Plans each step from the end state of the one before, carrying what the tool holds: the free
//! motion to the step's entry (RRT-Connect, smoothing, time scaling and the final certified
//! check of `planner::pipeline`), then the step's guided segments, each time-scaled with the
//! same limits (cables, stage, and the swab tip's speed cap in the mouth zone).
//!
//! Where a step's entry is an inverse-kinematics pose, the free motion is first planned to the
//! entry the step chose; when that fails, the step is re-planned from other seeds (the park
//! pose, the straight robot at the ends and middle of the stage travel), and the free motion
//! may reach any of the distinct entries found, before the step is declared failed.
//!
//! After `break` the handle part is levered on the rim, inside the margin, where no free
//! motion can start; the break therefore ends with a guided lift of the handle part off the
//! rim along the tube's axis ([`DEPART`] mm beyond the margin), with the bend's contacts.

use nalgebra::{Isometry3, Point3};
use thiserror::Error;

use kinematics::KinematicsError;
use planner::collision::{AllowedContact, AllowedContacts, CollisionError, SceneCollision, State};
use planner::pipeline::{
    plan_between, resolve_start, GoalSpec, MotionRequest, MouthZone, NearFace, NearFaceLimit, PipelineError,
    PipelineSettings, PlanFailure, StageTimes, StartSpec,
};
use planner::scene::Scene;
use planner::space::{Config, PlanningSpace};
use planner::timing::{
    stop_along, time_by_cause, time_scale, ControlPeriod, DriveLimit, StageLimits, TimeByCause, TimingError,
    TimingLimits, TimingSettings, TipSpeedLimit, Trajectory, TrajectoryReport, DEFAULT_MOUTH_TIP_SPEED,
};
use planner::validity::CollisionValidity;

use super::assembly::AssemblyError;
use super::event::EventKind;
use super::phase::Phase;
use crate::guided::{line, AxisRule, GuideOptions};
use crate::steps::{plan_step, Context, FailureKind, Holding, Progress, Segment, StepFailure, StepPlan};
use planner::scene::task::{Step, StepKind};

/// Lift of the handle part off the rim after the bend, beyond the margin (mm).
pub const DEPART: f64 = 10.0;

/// How the sequencer plans.
#[derive(Debug, Clone)]
pub struct SequenceOptions {
    /// Seed of every free motion (step `i` uses `seed + i`).
    pub seed: u64,
    /// Iteration limit of each free motion.
    pub iterations: usize,
    pub guide: GuideOptions,
    /// Control period (s).
    pub period: f64,
    /// Swab-tip speed cap inside the mouth zone (mm/s).
    pub tip_speed_cap: f64,
    /// The speed rule for the tool and swab near the face; `None` only to measure its cost.
    pub near_face: Option<NearFace>,
}

impl Default for SequenceOptions {
    fn default() -> Self {
        Self {
            seed: 0,
            iterations: 10_000,
            guide: GuideOptions::default(),
            period: 0.01,
            tip_speed_cap: DEFAULT_MOUTH_TIP_SPEED,
            near_face: Some(NearFace::default()),
        }
    }
}

/// Why the procedure could not be planned.
#[derive(Debug, Error)]
pub enum SequenceError {
    /// A step has no plan: its index (1-based; 0 for the start), kind, why in a form a program
    /// can match (see [`FailureKind`]) and the reason.
    #[error("step {index} (`{kind}`): {reason}")]
    Step { index: usize, kind: &'static str, failure: FailureKind, reason: String },
    /// Something that should not fail did (see [`SequenceInternal`]).
    #[error("internal: {0}")]
    Internal(#[source] SequenceInternal),
}

/// What failed in the sequencer where nothing should (the failure kind `internal`).
#[derive(Debug, Error)]
pub enum SequenceInternal {
    /// The options' control period is not a positive, representable number of seconds.
    #[error("{0}")]
    ControlPeriod(#[source] TimingError),
    /// A dwell whose duration no whole number of ticks covers (not finite, or too long).
    #[error("a dwell of {seconds} s has no whole number of ticks")]
    DwellTicks { seconds: f64 },
    /// The dwell's samples do not make a trajectory.
    #[error("{0}")]
    DwellTrajectory(#[source] TimingError),
    /// The scene's start configuration is not a state of the collision model.
    #[error("{0}")]
    Start(#[source] CollisionError),
    /// The steps' timed motions do not join into one trajectory and schedule.
    #[error("{0}")]
    Assembly(#[source] AssemblyError),
    /// The contacts allowed in a phase (the union of its motions') are not valid together.
    #[error("allowed contacts of `{phase}`: {source}")]
    PhaseContacts {
        phase: Phase,
        #[source]
        source: CollisionError,
    },
}

/// Why a guided segment could not be time-scaled (`SegmentTiming::timed`).
#[derive(Debug, Error)]
pub enum SegmentTimingError {
    /// The robot's cable limits do not make timing limits.
    #[error("{0}")]
    Limits(#[source] TimingError),
    #[error("time scaling: {0}")]
    TimeScaling(#[source] TimingError),
    #[error("tip travel: {0}")]
    TipTravel(#[source] KinematicsError),
}

impl SequenceError {
    /// The machine-readable kind: the step's, or `internal`.
    pub fn failure_kind(&self) -> FailureKind {
        match self {
            SequenceError::Step { failure, .. } => *failure,
            SequenceError::Internal(_) => FailureKind::Internal,
        }
    }
}

/// A failure of one part of a step: its kind and reason.
#[derive(Debug, Clone, PartialEq)]
struct Failed {
    kind: FailureKind,
    reason: String,
}

impl std::fmt::Display for Failed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.reason)
    }
}

impl Failed {
    fn new(kind: FailureKind, reason: impl std::fmt::Display) -> Self {
        Self { kind, reason: reason.to_string() }
    }
}

/// One timed motion of a step.
#[derive(Debug, Clone)]
pub struct Piece {
    /// What it is ("free motion", or the guided segment's label).
    pub label: String,
    /// The schedule's step name for its rows.
    pub phase: Phase,
    pub holding: Holding,
    /// The event the motion causes when it ends (the grasp's descent grips, the bend breaks).
    pub event_at_end: Option<EventKind>,
    pub allowed: AllowedContacts,
    /// From t = 0, at rest at both ends.
    pub trajectory: Trajectory,
    /// Metric path length (mm).
    pub displacement_bound_mm: f64,
    /// How far the held part's far end (the swab's tip), or the tool's origin, travels (mm).
    pub tip_travel_mm: f64,
    /// Peak cable speed the time scaling measured, and its limit (mm/s).
    pub peak_cable_speed: Option<(f64, f64)>,
    /// The path came from the sampling planner's random samples: the only motions the seed
    /// changes. False for guided segments, dwells, stops and free motions whose straight
    /// connection was proven free (the planner's direct try, no sample drawn).
    pub sampled: bool,
    /// A free motion's wall-clock time per stage of the planning pipeline (goal resolution,
    /// search, smoothing, time scaling, certification), for benchmarks and profiles; never
    /// written to an output (it differs from run to run). `None` for every other motion.
    pub pipeline_times: Option<StageTimes>,
}

/// A step with its timed motions.
#[derive(Debug, Clone)]
pub struct StepMotion {
    pub plan: StepPlan,
    pub pieces: Vec<Piece>,
    /// The control period its pieces' durations are whole numbers of.
    pub period: ControlPeriod,
}

impl StepMotion {
    /// Duration (s, exact): the sum of its pieces' whole ticks.
    pub fn duration(&self) -> f64 {
        // Every piece is whole ticks (the assembly refuses one that is not), so `ceil` is exact.
        let ticks = self.pieces.iter().map(|p| self.period.ceil(p.trajectory.duration()).unwrap_or(0)).sum();
        self.period.seconds(ticks)
    }
}

/// The steps planned, and the failure that stopped the sequence, if any.
#[derive(Debug)]
pub struct Sequenced {
    pub steps: Vec<StepMotion>,
    pub failure: Option<SequenceError>,
    /// The kinds of every step of the task, in order.
    pub kinds: Vec<StepKind>,
}

/// Where a sequence starts: the scene's start (park) with nothing held, or step `index`
/// (1-based) of the task from `state` holding `holding` (a re-plan of the task's remainder; the
/// steps before it are taken as done).
#[derive(Debug, Clone)]
pub(crate) enum SequenceStart {
    Scene,
    Step { index: usize, state: State, holding: Holding },
}

/// Plans the scene's task, step by step from `from`; stops at the first failure.
pub(crate) fn sequence_from(
    scene: &Scene,
    collision: &SceneCollision,
    options: &SequenceOptions,
    from: &SequenceStart,
    on_step: &mut dyn FnMut(usize, usize, &str),
) -> Sequenced {
    let mut out = Sequenced { steps: Vec::new(), failure: None, kinds: Vec::new() };
    let steps = &scene.task;
    out.kinds = steps.iter().map(Step::kind).collect();
    let at_start = |failure, reason: String| SequenceError::Step { index: 0, kind: "start", failure, reason };
    let period = match ControlPeriod::from_seconds(options.period) {
        Ok(p) => p,
        Err(e) => {
            out.failure = Some(SequenceError::Internal(SequenceInternal::ControlPeriod(e)));
            return out;
        }
    };
    let ctx = match Context::new(scene, collision, options.guide) {
        Ok(c) => c,
        Err(e) => {
            // The swab's handle part or the guide's robot model: not the input's doing.
            out.failure = Some(at_start(FailureKind::Internal, e.to_string()));
            return out;
        }
    };
    let start = match collision.start_state(scene) {
        Ok(s) => s,
        Err(e) => {
            out.failure = Some(at_start(FailureKind::Internal, e.to_string()));
            return out;
        }
    };
    let seq = Sequencer { ctx: &ctx, scene, collision, options, period, start: start.clone() };
    let (first, mut progress) = match from {
        SequenceStart::Scene => {
            // Checked here, as `plan` checks its start: otherwise the first free motion's planner
            // reports the invalid start as an internal failure.
            if let Err(e) = resolve_start(scene, &seq.world(Holding::Nothing), &StartSpec::SceneStart) {
                out.failure = Some(at_start(FailureKind::of_plan(&e), e.to_string()));
                return out;
            }
            (1, Progress { state: start, holding: Holding::Nothing, insertion: None })
        }
        SequenceStart::Step { index, state, holding } => {
            (*index, Progress { state: state.clone(), holding: *holding, insertion: None })
        }
    };
    for (i, step) in steps.iter().enumerate().skip(first.saturating_sub(1)) {
        on_step(i + 1, steps.len(), step.kind().name());
        match seq.step(&mut progress, i + 1, step) {
            Ok(m) => out.steps.push(m),
            Err(e) => {
                out.failure = Some(e);
                break;
            }
        }
    }
    out
}

struct Sequencer<'a> {
    ctx: &'a Context<'a>,
    scene: &'a Scene,
    collision: &'a SceneCollision,
    options: &'a SequenceOptions,
    period: ControlPeriod,
    start: State,
}

impl Sequencer<'_> {
    fn fail(index: usize, step: &Step, failure: FailureKind, reason: impl std::fmt::Display) -> SequenceError {
        SequenceError::Step { index, kind: step.kind().name(), failure, reason: reason.to_string() }
    }

    fn world(&self, holding: Holding) -> CollisionValidity<'_> {
        self.timing().world(holding)
    }

    fn config(&self, s: &State) -> Config {
        self.timing().config(s)
    }

    fn timing(&self) -> SegmentTiming<'_> {
        SegmentTiming { ctx: self.ctx, scene: self.scene, collision: self.collision, options: self.options }
    }

    fn step(&self, progress: &mut Progress, index: usize, step: &Step) -> Result<StepMotion, SequenceError> {
        let mut trial = progress.clone();
        let plan = plan_step(self.ctx, &mut trial, index, step)
            .map_err(|e| Self::fail(index, step, e.reason.kind_in(step), e.reason))?;
        let kind = step.kind();
        let mut pieces = Vec::new();
        let (plan, trial) = match &plan.entry {
            None => (plan, trial),
            Some(entry) => {
                let phase = Phase::of(kind, plan.holding_before);
                match self.free_motion(
                    &progress.state,
                    std::slice::from_ref(entry),
                    plan.holding_before,
                    (index, phase),
                ) {
                    Ok((piece, _)) => {
                        pieces.extend(piece);
                        (plan, trial)
                    }
                    Err(first) => {
                        // Other inverse-kinematics solutions of the entry, from other seeds.
                        // The kind of the last attempt, the one that had every entry to reach.
                        let (alternatives, piece) = self.alternatives(progress, index, step, &plan).map_err(|e| {
                            Self::fail(index, step, e.kind, format!("free motion to the step's entry: {first}; {e}"))
                        })?;
                        let Some((plan, trial)) = alternatives else {
                            return Err(Self::fail(
                                index,
                                step,
                                first.kind,
                                format!("free motion to the step's entry: {first}"),
                            ));
                        };
                        pieces.extend(piece);
                        (plan, trial)
                    }
                }
            }
        };
        for seg in &plan.segments {
            let piece = self
                .timing()
                .timed(seg, Phase::of(kind, seg.holding))
                .map_err(|e| Self::fail(index, step, FailureKind::Internal, format!("{}: {e}", seg.label)))?;
            pieces.extend(piece);
        }
        let mut plan = plan;
        let mut trial = trial;
        if matches!(step, Step::Break(_)) {
            if let Some(last) = plan.segments.last().cloned() {
                let depart = self.depart(&plan.end, last.allowed).map_err(|e| Self::fail(index, step, e.kind, e))?;
                let piece = self
                    .timing()
                    .timed(&depart, Phase::of(kind, Holding::Handle))
                    .map_err(|e| Self::fail(index, step, FailureKind::Internal, format!("{}: {e}", depart.label)))?;
                pieces.extend(piece);
                if let Some(s) = depart.states.last() {
                    plan.end = s.clone();
                    trial.state = s.clone();
                }
                plan.segments.push(depart);
            }
        }
        if let Step::Dwell { seconds } = step {
            pieces.push(self.dwell(&plan.end, *seconds, kind, trial.holding)?);
        }
        *progress = trial;
        Ok(StepMotion { plan, pieces, period: self.period })
    }

    /// Re-plans the step from other seeds; the free motion may reach any distinct entry.
    #[allow(clippy::type_complexity)]
    fn alternatives(
        &self,
        progress: &Progress,
        index: usize,
        step: &Step,
        first: &StepPlan,
    ) -> Result<(Option<(StepPlan, Progress)>, Option<Piece>), Failed> {
        let mut seeds = vec![self.start.clone()];
        if let Some(stage) = &self.scene.stage {
            let zeros = vec![0.0; self.scene.robot.dof()];
            let [lo, hi] = [stage.travel[0], stage.travel[1]];
            for s in [lo, 0.5 * (lo + hi), hi] {
                if let Ok(st) = self.collision.model.state(&zeros, s) {
                    seeds.push(st);
                }
            }
        }
        let mut candidates: Vec<(StepPlan, Progress)> = Vec::new();
        for seed in seeds {
            let mut trial = Progress { state: seed, ..progress.clone() };
            let Ok(plan) = plan_step(self.ctx, &mut trial, index, step) else { continue };
            let Some(entry) = &plan.entry else { continue };
            let distinct = std::iter::once(first)
                .chain(candidates.iter().map(|(p, _)| p))
                .filter_map(|p| p.entry.as_ref())
                .all(|e| self.world(Holding::Nothing).space().distance(&self.config(e), &self.config(entry)) > 1e-3);
            if distinct {
                candidates.push((plan, trial));
            }
        }
        if candidates.is_empty() {
            return Ok((None, None));
        }
        let entries: Vec<State> = candidates.iter().filter_map(|(p, _)| p.entry.clone()).collect();
        let phase = Phase::of(step.kind(), first.holding_before);
        let (piece, reached) = self.free_motion(&progress.state, &entries, first.holding_before, (index, phase))?;
        // The seed only steered the entry's pose: the step's plan starts at its entry.
        let chosen = candidates.swap_remove(reached.min(candidates.len() - 1));
        Ok((Some(chosen), piece))
    }

    /// The free motion from `from` to any of `goals` (step `index`'s seed); `None` when already
    /// there. Returns the index of the goal reached.
    fn free_motion(
        &self,
        from: &State,
        goals: &[State],
        holding: Holding,
        (index, phase): (usize, Phase),
    ) -> Result<(Option<Piece>, usize), Failed> {
        let seed = self.options.seed.wrapping_add(index as u64);
        let m = self
            .timing()
            .free_motion(from, goals, holding, seed, ("free motion", phase))
            .map_err(|e| Failed::new(FailureKind::of_plan(&e), &e))?;
        Ok((m.piece, m.goal))
    }

    /// The handle part lifted off the rim along the tube's axis.
    fn depart(&self, from: &State, allowed: AllowedContacts) -> Result<crate::steps::Segment, Failed> {
        let bp = self.ctx.break_point();
        let here = self.ctx.here(&bp, from);
        let up = self.scene.tube.axis.into_inner();
        let to = here.point + up * (self.scene.margin + DEPART);
        let entries: Vec<AllowedContact> = allowed.entries().to_vec();
        // The lift is part of `break`: its failures are the kinds of the break's own.
        let step = Step::Break(Default::default());
        let failed = |e: StepFailure| Failed::new(e.kind_in(&step), &e);
        let allowed = self.ctx.allowed(entries).map_err(failed)?;
        let waypoints = line(here.point, to, AxisRule::Fixed(here.axis), self.ctx.guide.options.step);
        let seg =
            self.ctx.segment("lift off the rim", &bp, from, &waypoints, Holding::Handle, allowed).map_err(failed)?;
        let end = seg.states.last().ok_or_else(|| Failed::new(FailureKind::Internal, "lift off the rim: no states"))?;
        if !self.ctx.free(end, Holding::Handle) {
            return Err(Failed::new(
                FailureKind::Infeasible,
                format!("the handle part is still within the margin {} mm above the rim", self.scene.margin + DEPART),
            ));
        }
        Ok(seg)
    }

    /// Holding still for `seconds`, rounded up to whole ticks (at least one).
    fn dwell(&self, at: &State, seconds: f64, kind: StepKind, holding: Holding) -> Result<Piece, SequenceError> {
        let q = self.config(at);
        let n =
            self.period.ceil(seconds).ok_or(SequenceError::Internal(SequenceInternal::DwellTicks { seconds }))?.max(1);
        let times: Vec<f64> = (0..=n).map(|k| self.period.seconds(k)).collect();
        let configs = vec![q; times.len()];
        let trajectory = Trajectory::new(times, configs)
            .map_err(|e| SequenceError::Internal(SequenceInternal::DwellTrajectory(e)))?;
        Ok(Piece {
            label: "dwell".into(),
            phase: Phase::of(kind, holding),
            holding,
            event_at_end: None,
            allowed: self.collision.touch_nothing.clone(),
            trajectory,
            displacement_bound_mm: 0.0,
            tip_travel_mm: 0.0,
            peak_cable_speed: None,
            sampled: false,
            pipeline_times: None,
        })
    }
}

/// The time scaling of a guided segment's states, shared by the sequencer and the abort planner
/// so that both time a segment the same way.
/// A planned free motion (see [`SegmentTiming::free_motion`]).
pub(crate) struct FreeMotion {
    /// `None` when the start already is at the goal.
    pub piece: Option<Piece>,
    /// Index of the goal reached.
    pub goal: usize,
    /// Smallest certified clearance along the motion (mm); infinite without one.
    pub min_clearance: f64,
}

#[derive(Clone, Copy)]
pub(crate) struct SegmentTiming<'a> {
    pub ctx: &'a Context<'a>,
    pub scene: &'a Scene,
    pub collision: &'a SceneCollision,
    pub options: &'a SequenceOptions,
}

impl<'a> SegmentTiming<'a> {
    /// The planners' view of the collision model with what `holding` attaches.
    pub(crate) fn world(&self, holding: Holding) -> CollisionValidity<'a> {
        CollisionValidity::new(
            &self.collision.model,
            self.ctx.attached(holding),
            &self.collision.touch_nothing,
            self.scene.stage.is_some(),
        )
    }

    /// The planning configuration of a state: its angles, then the stage when there is one.
    pub(crate) fn config(&self, s: &State) -> Config {
        let mut q = s.angles().to_vec();
        if self.scene.stage.is_some() {
            q.push(s.stage());
        }
        q
    }

    /// The speed rule near the face in `world`, when the options have one.
    fn near_face<'w>(&self, world: &'w CollisionValidity<'w>) -> Option<NearFaceLimit<'w>> {
        self.options.near_face.map(|rule| NearFaceLimit::new(rule, world, self.scene.world_from_base))
    }

    /// The time scaling's limits for `holding` (the capped point: the held part's far end, or
    /// the tool's origin; the capped body near the face: the tool and the held part).
    fn limits<'z>(
        &'z self,
        holding: Holding,
        zone_cap: planner::timing::ZoneCap<'z>,
        near_face: Option<&'z NearFaceLimit<'z>>,
    ) -> Result<TimingLimits<'z>, SegmentTimingError> {
        let robot = &self.scene.robot;
        let mut limits = TimingLimits::from_robot(robot).map_err(SegmentTimingError::Limits)?;
        if let Some(stage) = &self.scene.stage {
            limits = limits.with_stage(StageLimits {
                index: robot.dof(),
                limit: DriveLimit { max_speed: stage.max_speed, max_accel: stage.max_accel },
                axis: self.scene.world_from_base.rotation * stage.direction.into_inner(),
            });
        }
        let tip_from_tool = robot.tip_from_tool().copied().unwrap_or_else(Isometry3::identity);
        let tip_from_point = match self.ctx.attached(holding) {
            Some(s) => tip_from_tool * s.tool_from_swab() * Isometry3::translation(0.0, 0.0, s.length()),
            None => tip_from_tool,
        };
        let limits =
            limits.with_tip(TipSpeedLimit { tip_from_point, world_from_base: self.scene.world_from_base, zone_cap });
        Ok(match near_face {
            Some(n) => limits.with_body(n.limit()),
            None => limits,
        })
    }

    /// A free motion from `from` to one of `goals` through the planning pipeline (sampling,
    /// smoothing, time scaling, the final certified check), touching nothing, seeded with
    /// `seed`: the piece (labelled `label`, its rows named `phase`), the goal reached and the
    /// smallest certified clearance. No piece when `from` already is at a goal.
    pub(crate) fn free_motion(
        &self,
        from: &State,
        goals: &[State],
        holding: Holding,
        seed: u64,
        (label, phase): (&str, Phase),
    ) -> Result<FreeMotion, PlanFailure> {
        let world = self.world(holding);
        let start = self.config(from);
        let configs: Vec<Config> = goals.iter().map(|g| self.config(g)).collect();
        if let Some(goal) = configs.iter().position(|g| world.space().distance(&start, g) < 1e-9) {
            return Ok(FreeMotion { piece: None, goal, min_clearance: f64::INFINITY });
        }
        let Some(first) = configs.first() else {
            return Err(PipelineError::Invariant("a free motion needs a goal").into());
        };
        let mut request = MotionRequest::new(StartSpec::Config(start.clone()), GoalSpec::Config(first.clone()));
        request.attached = holding != Holding::Nothing;
        request.seed = seed;
        request.iterations = self.options.iterations;
        request.settings = PipelineSettings {
            period: self.options.period,
            tip_speed_cap: self.options.tip_speed_cap,
            near_face: self.options.near_face,
            ..PipelineSettings::default()
        };
        let key = format!("{}#holding={holding:?}", self.scene.source.display());
        let plan = plan_between(self.scene, &world, start, configs, &request, None, &key)?;
        let piece = Piece {
            label: label.into(),
            phase,
            holding,
            event_at_end: None,
            allowed: self.collision.touch_nothing.clone(),
            trajectory: plan.trajectory().clone(),
            displacement_bound_mm: plan.displacement_bound_mm,
            tip_travel_mm: plan.tip_travel_mm,
            peak_cable_speed: plan.timed.report.peak_cable_speed.as_ref().map(|p| (p.value, p.limit)),
            sampled: plan.planner_stats.iterations > 0,
            pipeline_times: Some(plan.times),
        };
        Ok(FreeMotion { piece: Some(piece), goal: plan.goal_index, min_clearance: plan.min_clearance })
    }

    /// A guided segment's states, time-scaled (stage, cable and mouth-zone tip limits), its rows
    /// named `phase`, carrying the segment's event; `None` when they do not move.
    pub(crate) fn timed(&self, seg: &Segment, phase: Phase) -> Result<Option<Piece>, SegmentTimingError> {
        let Segment { label, states, holding, allowed, event_at_end, .. } = seg;
        let holding = *holding;
        let world = self.world(holding);
        let space: &PlanningSpace = world.space();
        let mut path: Vec<Config> = Vec::with_capacity(states.len());
        for s in states {
            let q = self.config(s);
            // The time scaling needs distinct consecutive configurations.
            if path.last().is_none_or(|p| space.distance(p, &q) > 1e-9) {
                path.push(q);
            }
        }
        self.timed_path(&path, holding, (label, phase, allowed), *event_at_end)
    }

    /// A path of distinct consecutive configurations time-scaled from rest to rest as
    /// [`Self::timed`] does a segment's (the same limits and settings), its rows named `phase`;
    /// `None` for fewer than two configurations.
    pub(crate) fn timed_path(
        &self,
        path: &[Config],
        holding: Holding,
        (label, phase, allowed): (&str, Phase, &AllowedContacts),
        event_at_end: Option<EventKind>,
    ) -> Result<Option<Piece>, SegmentTimingError> {
        let world = self.world(holding);
        let space: &PlanningSpace = world.space();
        if path.len() < 2 {
            return Ok(None);
        }
        let length: f64 = path.windows(2).map(|w| space.distance(&w[0], &w[1])).sum();
        let defaults = PipelineSettings::default();
        let settings = TimingSettings {
            period: self.options.period,
            max_step: (length / defaults.grid_steps).clamp(defaults.min_grid_step, defaults.max_grid_step),
            safety: defaults.timing_safety,
            ..TimingSettings::default()
        };
        let timed = self.with_limits(&world, holding, |limits| {
            time_scale(space, path, limits, &settings).map_err(SegmentTimingError::TimeScaling)
        })?;
        let peak = timed.report.peak_cable_speed.as_ref().map(|p| (p.value, p.limit));
        let tip_travel_mm =
            planner::pipeline::tip_travel_mm(self.scene, self.ctx.attached(holding), &timed.trajectory.configs)
                .map_err(SegmentTimingError::TipTravel)?;
        Ok(Some(Piece {
            label: label.into(),
            phase,
            holding,
            event_at_end,
            allowed: allowed.clone(),
            trajectory: timed.trajectory,
            displacement_bound_mm: length,
            tip_travel_mm,
            peak_cable_speed: peak,
            sampled: false,
            pipeline_times: None,
        }))
    }

    /// Runs `f` with the limits [`Self::timed`] scales to in `world` (holding `holding`): the
    /// cables and stage, the mouth zone's tip cap, the speed rule near the face.
    fn with_limits<R>(
        &self,
        world: &CollisionValidity<'_>,
        holding: Holding,
        f: impl FnOnce(&TimingLimits<'_>) -> Result<R, SegmentTimingError>,
    ) -> Result<R, SegmentTimingError> {
        let zone = MouthZone::from_landmarks(&self.scene.head.landmarks);
        let cap = self.options.tip_speed_cap;
        let zone_cap = move |p: &Point3<f64>, _: &[f64]| zone.contains(p).then_some(cap);
        let near_face = self.near_face(world);
        f(&self.limits(holding, &zone_cap, near_face.as_ref())?)
    }

    /// Where `piece`'s time goes ([`planner::timing::time_by_cause`]), measured against the
    /// limits [`Self::timed`] scales to.
    pub(crate) fn causes(&self, piece: &Piece) -> Result<TimeByCause, SegmentTimingError> {
        let world = self.world(piece.holding);
        self.with_limits(&world, piece.holding, |limits| {
            time_by_cause(&piece.trajectory, limits).map_err(SegmentTimingError::TimeScaling)
        })
    }

    /// The shortest stop along `path` (the schedule's own rows from the state to stop from)
    /// continuing the motion `before → path[0]`, with the limits of [`Self::timed`] at their
    /// full value (the schedule being stopped already keeps its planning fraction of them): the
    /// piece (labelled `label`, its rows named `phase`, with `allowed`), or `None` at rest.
    pub(crate) fn stop(
        &self,
        path: &[Config],
        before: &Config,
        holding: Holding,
        (label, phase, allowed): (&str, Phase, &AllowedContacts),
    ) -> Result<Option<Piece>, SegmentTimingError> {
        let world = self.world(holding);
        let space: &PlanningSpace = world.space();
        let length: f64 = path.windows(2).map(|w| space.distance(&w[0], &w[1])).sum();
        let defaults = PipelineSettings::default();
        let settings = TimingSettings {
            period: self.options.period,
            max_step: (length / defaults.grid_steps).clamp(defaults.min_grid_step, defaults.max_grid_step),
            safety: 1.0,
            ..TimingSettings::default()
        };
        let timed = self.with_limits(&world, holding, |limits| {
            stop_along(space, path, limits, &settings, before).map_err(SegmentTimingError::TimeScaling)
        })?;
        if timed.trajectory.configs.len() < 2 {
            return Ok(None);
        }
        Ok(Some(self.piece_of(timed.trajectory, holding, (label, phase, allowed))?))
    }

    /// How a trajectory (samples a control period apart, ending at rest) uses the limits
    /// [`Self::timed`] scales to, at their full value (like [`Self::stop`]): from rest, or
    /// continuing the motion through `before`, one period before its first sample. A path
    /// changed under an existing timing (a re-anchored one) keeps that timing only when its
    /// worst ratio is at most 1.
    pub(crate) fn evaluate(
        &self,
        trajectory: &Trajectory,
        holding: Holding,
        before: Option<&Config>,
    ) -> Result<TrajectoryReport, SegmentTimingError> {
        let world = self.world(holding);
        self.with_limits(&world, holding, |limits| {
            match before {
                Some(b) => planner::timing::evaluate_continuing(trajectory, limits, b, self.options.period),
                None => planner::timing::evaluate(trajectory, limits),
            }
            .map_err(SegmentTimingError::TimeScaling)
        })
    }

    /// A timed trajectory as a piece, measured (metric length, tip travel, peak cable speed).
    pub(crate) fn piece_of(
        &self,
        trajectory: Trajectory,
        holding: Holding,
        (label, phase, allowed): (&str, Phase, &AllowedContacts),
    ) -> Result<Piece, SegmentTimingError> {
        let world = self.world(holding);
        let space: &PlanningSpace = world.space();
        let length: f64 = trajectory.configs.windows(2).map(|w| space.distance(&w[0], &w[1])).sum();
        let tip_travel_mm =
            planner::pipeline::tip_travel_mm(self.scene, self.ctx.attached(holding), &trajectory.configs)
                .map_err(SegmentTimingError::TipTravel)?;
        let no_cap = |_: &Point3<f64>, _: &[f64]| None;
        let limits = self.limits(holding, &no_cap, None)?;
        let peak = planner::timing::evaluate(&trajectory, &limits)
            .ok()
            .and_then(|r| r.peak_cable_speed.map(|p| (p.value, p.limit)));
        Ok(Piece {
            label: label.into(),
            phase,
            holding,
            event_at_end: None,
            allowed: allowed.clone(),
            trajectory,
            displacement_bound_mm: length,
            tip_travel_mm,
            peak_cable_speed: peak,
            sampled: false,
            pipeline_times: None,
        })
    }
}
