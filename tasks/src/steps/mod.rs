//! The geometry of each step of the procedure: where it starts (its entry configuration, which
//! a free-space motion must reach from the previous step's end) and, where the step moves in a
//! contact-sensitive place, its guided segments, each certified with the step's allowed
//! contacts. One file per step.
//!
//! Allowed contacts (every other pair keeps the scene margin):
//! - grasp: descent onto the handle, nothing; lift out of the holder, `swab_tip` vs `holder` by
//!   [`HOLDER_REST`] (the tip end rests on the hole's floor when gripped);
//! - insert, retract: nothing at all (no lips, teeth, tongue, palate, uvula, cheeks);
//! - sample: per region, approach and return nothing; press, strokes and lift-off only
//!   `swab_tip` vs that region, by the press depth + [`PRESS_TOLERANCE`];
//! - tube: nothing: the modelled bore leaves the swab tip radius + the margin around the axis,
//!   so the swab need not touch the tube at all, inside or out;
//! - break: the lean to the rim `swab_shaft` vs `tube`, the bend `swab_shaft` and the handle
//!   part's end vs `tube`, by [`RIM_CONTACT`] (the shaft levered on the rim);
//! - release, park, move, dwell: no guided segment.

pub mod break_off;
mod dwell;
pub(crate) mod grasp;
pub(crate) mod insert;
mod move_to;
mod park;
mod release;
mod retract;
pub mod sample;
pub mod stroke;
pub(crate) mod tube;

pub use insert::WALL_GAP;

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion};
use thiserror::Error;

use planner::collision::{AllowedContact, AllowedContacts, CollisionError, SceneCollision, State, Swab};
use planner::scene::Scene;

use crate::guided::{Certificate, Guide, GuideOptions, GuidedError, Handle, Waypoint};
use crate::sequencer::EventKind;
use planner::scene::task::{MoveTarget, Step};

/// How deep the resting swab tip may touch the holder's floor (mm).
pub const HOLDER_REST: f64 = 0.5;
/// Extra penetration over the press depth a sampling contact may reach (mm): the wipe's
/// position error.
pub const PRESS_TOLERANCE: f64 = 0.5;
/// How far the levered shaft may press into the tube's rim (mm).
pub const RIM_CONTACT: f64 = 1.0;

/// What the tool holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Holding {
    Nothing,
    /// The whole swab.
    Swab,
    /// The handle part left after the break.
    Handle,
}

impl Holding {
    /// The body the collision model attaches to the tool for this holding: the swab, the
    /// handle part, or nothing.
    pub fn part(self, collision: &SceneCollision) -> Option<&Swab> {
        match self {
            Holding::Nothing => None,
            Holding::Swab => Some(&collision.swab),
            Holding::Handle => Some(&collision.handle_part),
        }
    }
}

/// One guided, certified motion of a step.
#[derive(Debug, Clone)]
pub struct Segment {
    /// What the motion does ("corridor", "stroke 2 tonsil_left"...).
    pub label: String,
    /// One state per waypoint; consecutive pairs are certified straight-line motions.
    pub states: Vec<State>,
    /// What the tool holds during the motion.
    pub holding: Holding,
    /// The contacts allowed during the motion.
    pub allowed: AllowedContacts,
    pub certificate: Certificate,
    /// The event the motion causes when it ends (the grasp's descent grips the handle).
    pub event_at_end: Option<EventKind>,
}

/// The geometry of one step.
#[derive(Debug, Clone)]
pub struct StepPlan {
    /// 1-based position in the task.
    pub index: usize,
    pub step: Step,
    /// Where the step starts, to be reached by a free motion from the previous step's end;
    /// `None` when it starts where the previous step ended.
    pub entry: Option<State>,
    /// Its guided motions, in order; the first starts at the entry (or the previous end).
    pub segments: Vec<Segment>,
    /// Where it ends.
    pub end: State,
    /// What the tool holds during the free motion to the entry.
    pub holding_before: Holding,
    /// What the tool holds after the step.
    pub holding_after: Holding,
    /// For `break`: the tip part left in the tube, from the break point to the tip end.
    pub left_in_tube: Option<(Point3<f64>, Point3<f64>)>,
    /// The event the step causes once its motions are done (the release's `suction_off`).
    pub event_at_end: Option<EventKind>,
    /// For `sample`: the stroke achieved at each region, in the order wiped.
    pub strokes: Vec<stroke::StrokeRecord>,
}

/// Why a step has no plan.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum StepFailure {
    #[error("{what}: {source}")]
    Guided { what: String, source: Box<GuidedError> },
    #[error("{0}")]
    Precondition(String),
    #[error("{0}")]
    Geometry(String),
    #[error(transparent)]
    Collision(#[from] CollisionError),
}

impl StepFailure {
    pub(crate) fn guided(what: impl Into<String>) -> impl FnOnce(GuidedError) -> StepFailure {
        let what = what.into();
        move |source| StepFailure::Guided { what, source: Box::new(source) }
    }

    /// The machine-readable kind of this failure of `step`, from its type (see [`FailureKind`]
    /// for the mapping).
    pub fn kind_in(&self, step: &Step) -> FailureKind {
        match self {
            StepFailure::Guided { source, .. } => match source.as_ref() {
                GuidedError::Unreachable { .. } => FailureKind::Unreachable,
                GuidedError::OffPath { .. } | GuidedError::Jump { .. } => FailureKind::OffPath,
                GuidedError::NotFree { .. } => FailureKind::NotCertified,
                GuidedError::Collision(_) => FailureKind::Internal,
            },
            StepFailure::Precondition(_) => FailureKind::Precondition,
            // `move` to a configuration and `park` have one geometric failure each: the target
            // does not keep the margin (move_to.rs, park.rs). `move` to a tool pose has one:
            // no collision-free inverse-kinematics solution, which is reported as unreachable.
            StepFailure::Geometry(_) => match step {
                Step::Move(MoveTarget::Angles { .. }) | Step::Park => FailureKind::GoalInCollision,
                Step::Move(MoveTarget::ToolPose { .. }) => FailureKind::Unreachable,
                _ => FailureKind::Infeasible,
            },
            // Angles beyond their limits or a stage position beyond its travel come from the
            // task's parameters (`move`); the rest cannot be caused by the input.
            StepFailure::Collision(CollisionError::Kinematics(_) | CollisionError::StageOutOfRange { .. }) => {
                FailureKind::InvalidTask
            }
            StepFailure::Collision(_) => FailureKind::Internal,
        }
    }
}

/// Why a step, or the procedure, has no plan, in a form a program can match (the `failure` of
/// a regression expectation, `tasks::regression`). Derived from the typed failures, never from
/// their text:
/// - [`StepFailure`] ([`StepFailure::kind_in`]): a guided pose no configuration reaches →
///   `unreachable`; a guided path that cannot be followed (off the path, or an IK branch jump)
///   → `off_path`; a guided motion not certified free → `not_certified`; a precondition →
///   `precondition`; the target of `move` (angles) or `park` inside the margin →
///   `goal_in_collision`; `move` to a tool pose with no collision-free solution →
///   `unreachable`; any other geometric failure (no lever direction, no stroke window, a
///   corridor too short) → `infeasible`;
/// - the free motion to a step's entry (`planner::pipeline::PlanFailure`): its own kind
///   (`start_in_collision`, `goal_in_collision`, `unreachable`, `no_path`, `time_limit`;
///   `invalid_request` and `internal` → `internal`);
/// - the sequencer: a malformed task → `invalid_task`; a scene start that does not keep the
///   margin → `start_in_collision` (step 0, `start`); the time scaling of a certified segment
///   → `internal`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum FailureKind {
    InvalidTask,
    StartInCollision,
    GoalInCollision,
    Unreachable,
    OffPath,
    NotCertified,
    NoPath,
    TimeLimit,
    Precondition,
    Infeasible,
    /// `swabplan place` (and `--place`): no candidate placement of the platform plans and
    /// certifies the task (`tasks::placement`).
    NoPlacement,
    Internal,
}

impl FailureKind {
    pub const ALL: [FailureKind; 12] = [
        FailureKind::InvalidTask,
        FailureKind::StartInCollision,
        FailureKind::GoalInCollision,
        FailureKind::Unreachable,
        FailureKind::OffPath,
        FailureKind::NotCertified,
        FailureKind::NoPath,
        FailureKind::TimeLimit,
        FailureKind::Precondition,
        FailureKind::Infeasible,
        FailureKind::NoPlacement,
        FailureKind::Internal,
    ];

    /// The name as written in expectations and printed (`start_in_collision`...).
    pub fn name(self) -> &'static str {
        match self {
            FailureKind::InvalidTask => "invalid_task",
            FailureKind::StartInCollision => "start_in_collision",
            FailureKind::GoalInCollision => "goal_in_collision",
            FailureKind::Unreachable => "unreachable",
            FailureKind::OffPath => "off_path",
            FailureKind::NotCertified => "not_certified",
            FailureKind::NoPath => "no_path",
            FailureKind::TimeLimit => "time_limit",
            FailureKind::Precondition => "precondition",
            FailureKind::Infeasible => "infeasible",
            FailureKind::NoPlacement => "no_placement",
            FailureKind::Internal => "internal",
        }
    }

    pub fn parse(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }

    /// The kind of a failed single-motion plan.
    pub fn of_plan(f: &planner::pipeline::PlanFailure) -> Self {
        use planner::pipeline::PlanFailure as P;
        match f {
            P::StartInCollision { .. } => FailureKind::StartInCollision,
            P::GoalInCollision { .. } => FailureKind::GoalInCollision,
            P::Unreachable { .. } => FailureKind::Unreachable,
            P::NoPath { .. } => FailureKind::NoPath,
            P::TimeLimit { .. } => FailureKind::TimeLimit,
            P::InvalidRequest(_) | P::Internal(_) => FailureKind::Internal,
        }
    }
}

impl std::fmt::Display for FailureKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A failed step, named by its index and kind.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("step {index} (`{kind}`): {reason}")]
pub struct StepError {
    pub index: usize,
    pub kind: &'static str,
    pub reason: StepFailure,
}

/// Where the procedure stands between steps.
#[derive(Debug, Clone)]
pub struct Progress {
    pub state: State,
    pub holding: Holding,
    /// The last insertion's states (pre-insertion pose first), for the retraction.
    pub insertion: Option<Vec<State>>,
}

/// The scene, its collision model and the guide, shared by the steps.
#[derive(Debug, Clone)]
pub struct Context<'a> {
    pub scene: &'a Scene,
    pub collision: &'a SceneCollision,
    pub guide: Guide<'a>,
    /// The handle part that stays gripped after the break: a shaft from the handle end to the
    /// break point (its "tip" capsule is the last shaft diameter, at the break point).
    pub handle_part: Swab,
}

impl<'a> Context<'a> {
    pub fn new(scene: &'a Scene, collision: &'a SceneCollision, options: GuideOptions) -> Result<Self, StepFailure> {
        let handle_part = collision.handle_part.clone();
        let guide = Guide::new(&collision.model, options).map_err(StepFailure::guided("the robot"))?;
        Ok(Self { scene, collision, guide, handle_part })
    }

    /// The held part as the collision model sees it.
    pub fn attached(&self, h: Holding) -> Option<&Swab> {
        match h {
            Holding::Nothing => None,
            Holding::Swab => Some(&self.collision.swab),
            Holding::Handle => Some(&self.handle_part),
        }
    }

    fn swab_point(&self, from_tip: f64, name: &'static str) -> Handle {
        let s = &self.scene.swab;
        let along = Isometry3::from_parts(Translation3::new(0.0, 0.0, s.length - from_tip), UnitQuaternion::identity());
        Handle { tool_from_point: s.tool_from_swab * along, name }
    }

    /// The swab's tip end.
    pub fn swab_tip(&self) -> Handle {
        self.swab_point(0.0, "swab tip")
    }

    /// The swab's break point.
    pub fn break_point(&self) -> Handle {
        self.swab_point(self.scene.swab.break_point, "break point")
    }

    /// The tool's origin (the gripping face).
    pub fn tool(&self) -> Handle {
        Handle::along_tool(0.0, "tool")
    }

    /// The allowed-contact table of a motion.
    pub fn allowed(&self, entries: Vec<AllowedContact>) -> Result<AllowedContacts, StepFailure> {
        Ok(self.collision.model.allowed_contacts(self.scene.margin, entries)?)
    }

    /// Whether `state` keeps the margin from everything with `holding`.
    pub fn free(&self, state: &State, holding: Holding) -> bool {
        self.collision.model.keeps_margin(state, self.attached(holding), &self.collision.touch_nothing)
    }

    /// A collision-free configuration putting `handle` on `wp` (see [`Guide::find_pose`]).
    pub fn pose(&self, handle: &Handle, wp: &Waypoint, seed: &State, holding: Holding) -> Result<State, GuidedError> {
        self.guide.find_pose(handle, wp, seed, &|s| self.free(s, holding))
    }

    /// Follows `waypoints` from `start` and certifies the result.
    pub fn segment(
        &self,
        label: impl Into<String>,
        handle: &Handle,
        start: &State,
        waypoints: &[Waypoint],
        holding: Holding,
        allowed: AllowedContacts,
    ) -> Result<Segment, StepFailure> {
        let label = label.into();
        let states = self.guide.follow(handle, start, waypoints).map_err(StepFailure::guided(label.clone()))?;
        let certificate = self
            .guide
            .certify(&states, self.attached(holding), &allowed)
            .map_err(StepFailure::guided(label.clone()))?;
        Ok(Segment { label, states, holding, allowed, certificate, event_at_end: None })
    }

    /// The current pose of `handle` as a waypoint.
    pub fn here(&self, handle: &Handle, state: &State) -> Waypoint {
        let (point, axis) = self.guide.pose_at(handle, state);
        Waypoint { point, axis }
    }
}

/// Plans one step from `progress`, which it advances on success.
pub fn plan_step(ctx: &Context, progress: &mut Progress, index: usize, step: &Step) -> Result<StepPlan, StepError> {
    let r = match step {
        Step::Grasp => grasp::plan(ctx, progress, index),
        Step::Insert(p) => insert::plan(ctx, progress, index, p),
        Step::Sample(p) => sample::plan(ctx, progress, index, p),
        Step::Retract => retract::plan(ctx, progress, index),
        Step::Tube => tube::plan(ctx, progress, index),
        Step::Break(p) => break_off::plan(ctx, progress, index, p),
        Step::Release => release::plan(ctx, progress, index),
        Step::Park => park::plan(ctx, progress, index),
        Step::Move(t) => move_to::plan(ctx, progress, index, t),
        Step::Dwell { .. } => dwell::plan(ctx, progress, index, step),
    };
    r.map_err(|reason| StepError { index, kind: step.kind().name(), reason })
}

/// Plans the steps in order from the scene's start, empty-handed.
pub fn plan_steps(ctx: &Context, steps: &[Step]) -> Result<Vec<StepPlan>, StepError> {
    let start =
        ctx.collision.start_state(ctx.scene).map_err(|e| StepError { index: 0, kind: "start", reason: e.into() })?;
    let mut progress = Progress { state: start, holding: Holding::Nothing, insertion: None };
    steps.iter().enumerate().map(|(i, s)| plan_step(ctx, &mut progress, i + 1, s)).collect()
}

/// A plan of a step with no guided motion that ends at `end` (reached by a free motion).
pub(crate) fn simple(
    index: usize,
    step: Step,
    progress: &mut Progress,
    entry: Option<State>,
    after: Holding,
) -> StepPlan {
    let end = entry.clone().unwrap_or_else(|| progress.state.clone());
    let plan = StepPlan {
        index,
        step,
        entry,
        segments: Vec::new(),
        end: end.clone(),
        holding_before: progress.holding,
        holding_after: after,
        left_in_tube: None,
        event_at_end: None,
        strokes: Vec::new(),
    };
    progress.state = end;
    progress.holding = after;
    plan
}

/// The last state of the last segment, or `fallback`.
pub(crate) fn last_state(segments: &[Segment], fallback: &State) -> State {
    segments.last().and_then(|s| s.states.last()).cloned().unwrap_or_else(|| fallback.clone())
}
