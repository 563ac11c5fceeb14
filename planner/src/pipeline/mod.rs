//! Single-motion planning: resolve the start and the goal, plan (RRT-Connect, RRT* or a lazy
//! PRM), smooth (shortcut + QP in certified boxes), time-scale (cable, stage and swab-tip
//! limits), and prove the sampled trajectory collision-free segment by segment.
//!
//! Where to look:
//! - `endpoints`: start (configuration, scene start, cable lengths) and goal (configuration
//!   or tool region through the inverse kinematics at a few stage positions);
//! - `zone`: the mouth zone where the swab tip is slowed;
//! - `near_face`: the speed rule for the tool and swab near the face, outside the mouth zone;
//! - `failure`: the failure kinds;
//! - `travel`: the swab tip's travel along an executed motion (mm);
//! - `bench_support`: the fixed queries of the `bench` command, the criterion benches and
//!   the clinic pipeline test (`bench_queries`, re-exported `#[doc(hidden)]`: a fixture, not
//!   an API; [`mouth_approach`] is the one used elsewhere).
//!
//! Determinism: nothing but the time limit depends on the clock; the same scene, request, seed
//! and iteration limit give the same trajectory bit for bit.

mod bench_support;
mod endpoints;
mod failure;
mod near_face;
mod travel;
mod zone;

use std::path::PathBuf;
use std::time::{Duration, Instant};

use kinematics::Robot;
use nalgebra::{Isometry3, Point3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// The benchmark fixtures (the `bench` command's, the benches' and a test's queries): hidden,
/// not an API.
#[doc(hidden)]
pub use bench_support::{bench_queries, NamedQuery};
pub use bench_support::{mouth_approach, APPROACH_STANDOFF};
pub use endpoints::{resolve_goal, resolve_start, GoalSettings, GoalSpec, StartSpec, ToolRegion};
pub use failure::{PipelineError, PlanFailure, RequestError};
pub use near_face::{capped_body, NearFace, NearFaceLimit, DEFAULT_REACH, DEFAULT_TIME_TO_CONTACT};
pub use travel::tip_travel_mm;
pub use zone::MouthZone;

use crate::collision::SceneCollision;
use crate::sampling::{
    rrt_connect, rrt_star, Goal, LazyPrm, Limits, Plan, PlanError, PlanStats, PrmOptions, Query, RrtConnectOptions,
    RrtStarOptions,
};
use crate::scene::Scene;
use crate::smoothing::{smooth_path, SmoothingOutcome, SmoothingReport, SmoothingSettings};
use crate::space::{Config, PlanningSpace};
use crate::timing::{
    time_scale, DriveLimit, StageLimits, TimedTrajectory, TimingLimits, TimingSettings, TipSpeedLimit, Trajectory,
    DEFAULT_MOUTH_TIP_SPEED,
};
use crate::validity::{CheckCounts, CollisionValidity};

/// Which sampling planner runs.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum PlannerChoice {
    #[default]
    RrtConnect,
    RrtStar,
    /// A lazy PRM, loaded from `roadmap` when the file exists (its cached checks are kept only
    /// for the same world key) and saved back there afterwards.
    Prm {
        roadmap: Option<PathBuf>,
    },
}

impl PlannerChoice {
    /// The name the command line uses.
    pub fn name(&self) -> &'static str {
        match self {
            PlannerChoice::RrtConnect => "rrt-connect",
            PlannerChoice::RrtStar => "rrt-star",
            PlannerChoice::Prm { .. } => "prm",
        }
    }
}

/// Settings of every stage after the planner.
#[derive(Debug, Clone, PartialEq)]
pub struct PipelineSettings {
    pub goal: GoalSettings,
    pub smoothing: SmoothingSettings,
    /// Control period (s).
    pub period: f64,
    /// Swab-tip (or, without the swab, tool) speed cap inside the mouth zone (mm/s).
    pub tip_speed_cap: f64,
    /// The speed rule for the tool and swab near the face ([`NearFace`]); `None` only to
    /// measure what it costs.
    pub near_face: Option<NearFace>,
    /// The time-scaling grid: the path is cut into about this many steps, the step kept
    /// within `[min_grid_step, max_grid_step]` mm (metric).
    pub grid_steps: f64,
    pub min_grid_step: f64,
    pub max_grid_step: f64,
    /// Safety factor of the time scaling (fraction of every limit planned with).
    pub timing_safety: f64,
}

impl Default for PipelineSettings {
    fn default() -> Self {
        let smoothing = SmoothingSettings {
            // The planner proved every segment of its raw path; re-proving it is wasted work.
            verify_input: false,
            // Fewer knots: the time scaling's grid is refined around every knot (corner), and
            // its cost grows with them; 24 knots still give a smooth path for one motion.
            knot_count: 24,
            ..SmoothingSettings::default()
        };
        Self {
            goal: GoalSettings::default(),
            smoothing,
            period: 0.01,
            tip_speed_cap: DEFAULT_MOUTH_TIP_SPEED,
            near_face: Some(NearFace::default()),
            grid_steps: 120.0,
            min_grid_step: 0.5,
            max_grid_step: 4.0,
            timing_safety: 0.95,
        }
    }
}

/// One motion to plan.
#[derive(Debug, Clone, PartialEq)]
pub struct MotionRequest {
    pub start: StartSpec,
    pub goal: GoalSpec,
    /// The robot holds the swab.
    pub attached: bool,
    pub planner: PlannerChoice,
    pub seed: u64,
    pub iterations: usize,
    /// Wall-clock limit of the planner (from the start of the request; the goal resolution
    /// counts against it).
    pub time_limit: Option<Duration>,
    /// Key of the world the PRM's cached checks belong to (e.g. a hash of the scene file);
    /// `None`: the scene file's path, the swab flag and the rig poses.
    pub world_key: Option<String>,
    pub settings: PipelineSettings,
}

impl MotionRequest {
    /// A request with the default planner, seed 0, 10 000 iterations and no time limit.
    pub fn new(start: StartSpec, goal: GoalSpec) -> Self {
        Self {
            start,
            goal,
            attached: false,
            planner: PlannerChoice::RrtConnect,
            seed: 0,
            iterations: 10_000,
            time_limit: None,
            world_key: None,
            settings: PipelineSettings::default(),
        }
    }
}

/// Wall-clock time of each stage (ms).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StageTimes {
    /// Start and goal resolution (inverse kinematics).
    pub resolve_ms: f64,
    pub planning_ms: f64,
    pub smoothing_ms: f64,
    pub timing_ms: f64,
    pub verify_ms: f64,
}

impl StageTimes {
    /// The whole pipeline (ms): every stage's time summed.
    pub fn total_ms(&self) -> f64 {
        self.resolve_ms + self.planning_ms + self.smoothing_ms + self.timing_ms + self.verify_ms
    }
}

/// A planned, smoothed, time-scaled and verified motion.
#[derive(Debug, Clone)]
pub struct MotionPlan {
    pub planner: &'static str,
    pub seed: u64,
    pub start: Config,
    /// The goal candidates handed to the planner, and which one was reached.
    pub goals: Vec<Config>,
    pub goal_index: usize,
    /// The planner's raw path.
    pub raw_path: Vec<Config>,
    pub planner_stats: PlanStats,
    pub smoothing: SmoothingReport,
    /// The final geometric path (metric length `displacement_bound_mm`, mm).
    pub path: Vec<Config>,
    pub displacement_bound_mm: f64,
    /// How far the swab's tip (or the tool's origin when nothing is held) travels along the
    /// trajectory's samples (mm; see `travel`).
    pub tip_travel_mm: f64,
    pub timed: TimedTrajectory,
    /// Smallest clearance (mm) over the certified checks of the trajectory's sample segments.
    pub min_clearance: f64,
    /// Sample segments proven.
    pub verified_segments: usize,
    /// Checks made over the whole request.
    pub checks: CheckCounts,
    pub times: StageTimes,
}

impl MotionPlan {
    pub fn trajectory(&self) -> &Trajectory {
        &self.timed.trajectory
    }

    /// Duration of the trajectory (s).
    pub fn duration(&self) -> f64 {
        self.timed.trajectory.duration()
    }

    /// Largest cable speed on the samples (mm/s).
    pub fn max_cable_speed(&self) -> f64 {
        self.timed.report.peak_cable_speed.as_ref().map_or(0.0, |p| p.value)
    }

    /// Whether the QP result was used (not the shortcut path as a fall-back).
    pub fn qp_smoothed(&self) -> bool {
        matches!(self.smoothing.smoothing.outcome, SmoothingOutcome::Smoothed { .. })
    }
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

/// Plans one motion in `scene` (see the module documentation).
pub fn plan_motion(
    scene: &Scene,
    collision: &SceneCollision,
    request: &MotionRequest,
) -> Result<MotionPlan, PlanFailure> {
    let began = Instant::now();
    let world = CollisionValidity::new(
        &collision.model,
        collision.held(request.attached),
        &collision.touch_nothing,
        scene.stage.is_some(),
    );
    let start = resolve_start(scene, &world, &request.start)?;
    let goals = resolve_goal(scene, &world, &request.goal, &start, &request.settings.goal)?;
    let resolve_ms = ms(began.elapsed());
    let time_limit = match request.time_limit {
        Some(limit) => match limit.checked_sub(began.elapsed()) {
            Some(rest) => Some(rest),
            None => {
                return Err(PlanFailure::TimeLimit {
                    iterations: 0,
                    closest: closest_goal(world.space(), &start, &goals),
                    limit_ms: limit.as_millis(),
                })
            }
        },
        None => None,
    };
    // The rig poses are part of the world: a re-posed head or platform is another world to a
    // roadmap's cached checks.
    let key = request.world_key.clone().unwrap_or_else(|| {
        format!("{}#swab={}#rigs={:016x}", scene.source.display(), request.attached, scene.rigs.fingerprint())
    });
    let mut plan = plan_between(scene, &world, start, goals, request, time_limit, &key)?;
    plan.times.resolve_ms = resolve_ms;
    Ok(plan)
}

fn closest_goal(space: &PlanningSpace, start: &[f64], goals: &[Config]) -> f64 {
    goals.iter().map(|g| space.distance(start, g)).fold(f64::INFINITY, f64::min)
}

/// Everything after the start and goal resolution: plan, smooth, time-scale, verify. `goals`
/// must be valid configurations of `world` (as [`resolve_goal`] returns them).
pub fn plan_between(
    scene: &Scene,
    world: &CollisionValidity<'_>,
    start: Config,
    goals: Vec<Config>,
    request: &MotionRequest,
    time_limit: Option<Duration>,
    world_key: &str,
) -> Result<MotionPlan, PlanFailure> {
    let space = world.space().clone();
    let mut limits = Limits::iterations(request.iterations);
    if let Some(t) = time_limit {
        limits = limits.with_time_limit(t);
    }
    let query = Query::new(start.clone(), Goal::any_of(goals.clone())).with_limits(limits);
    let original_limit = request.time_limit.or(time_limit);

    let t0 = Instant::now();
    let plan =
        run_planner(&space, world, &query, request, world_key)?.map_err(|e| map_plan_error(e, original_limit))?;
    let planning_ms = ms(t0.elapsed());

    let t1 = Instant::now();
    let mut rng = ChaCha8Rng::seed_from_u64(request.seed);
    let smoothing = smooth_path(&space, &plan.path, world, &request.settings.smoothing, &mut rng)
        .map_err(PipelineError::Smoothing)?;
    let smoothing_ms = ms(t1.elapsed());
    let path = smoothing.path.clone();
    let displacement_bound_mm = crate::sampling::path_length(&space, &path);

    let t2 = Instant::now();
    let timed = time_scale_path(scene, world, &space, &path, displacement_bound_mm, request)?;
    let timing_ms = ms(t2.elapsed());

    let t3 = Instant::now();
    let (min_clearance, verified_segments) = certify_trajectory(world, &path, &timed.trajectory)?;
    let verify_ms = ms(t3.elapsed());
    let tip_travel_mm =
        tip_travel_mm(scene, world.swab(), &timed.trajectory.configs).map_err(PipelineError::TipTravel)?;

    Ok(MotionPlan {
        planner: request.planner.name(),
        seed: request.seed,
        start,
        goals,
        goal_index: plan.goal_index,
        raw_path: plan.path,
        planner_stats: plan.stats,
        smoothing,
        path,
        displacement_bound_mm,
        tip_travel_mm,
        timed,
        min_clearance,
        verified_segments,
        checks: world.counts(),
        times: StageTimes { resolve_ms: 0.0, planning_ms, smoothing_ms, timing_ms, verify_ms },
    })
}

fn map_plan_error(e: PlanError, limit: Option<Duration>) -> PlanFailure {
    match e {
        // The pipeline checks start and goals itself, so these only arise if a planner
        // disagrees: an internal failure that keeps the planner's reason when it gave one.
        e @ (PlanError::StartInvalid { reason: Some(_) } | PlanError::GoalInvalid { reason: Some(_) }) => {
            PipelineError::Endpoint(e).into()
        }
        PlanError::StartInvalid { reason: None } => PlanFailure::StartInCollision { pair: None, clearance: f64::NAN },
        PlanError::GoalInvalid { reason: None } => {
            PlanFailure::GoalInCollision { candidates: 0, pair: None, clearance: f64::NAN }
        }
        PlanError::NoPath { iterations, closest } => PlanFailure::NoPath { iterations, closest },
        PlanError::TimeLimit { iterations, closest } => {
            PlanFailure::TimeLimit { iterations, closest, limit_ms: limit.map_or(0, |d| d.as_millis()) }
        }
        e @ PlanError::BadQuery(_) => RequestError::Query(e).into(),
    }
}

/// Runs the chosen planner; the outer error is a roadmap file problem.
fn run_planner(
    space: &PlanningSpace,
    world: &CollisionValidity<'_>,
    query: &Query,
    request: &MotionRequest,
    world_key: &str,
) -> Result<Result<Plan, PlanError>, PlanFailure> {
    Ok(match &request.planner {
        PlannerChoice::RrtConnect => {
            rrt_connect(space, world, query, &RrtConnectOptions { seed: request.seed, ..Default::default() })
        }
        PlannerChoice::RrtStar => {
            rrt_star(space, world, query, &RrtStarOptions { seed: request.seed, ..Default::default() })
        }
        PlannerChoice::Prm { roadmap } => {
            let mut prm = match roadmap {
                Some(path) if path.exists() => LazyPrm::load_file(path, space, world_key)
                    .map_err(|source| RequestError::Roadmap { path: path.clone(), source })?,
                _ => {
                    let mut p = LazyPrm::new(space.clone(), PrmOptions { seed: request.seed, ..Default::default() });
                    p.set_world(world_key);
                    p
                }
            };
            let result = prm.query(world, query);
            if let Some(path) = roadmap {
                save_roadmap(&prm, path)?;
            }
            result
        }
    })
}

/// Saves through a temporary file and a rename, so a crash never leaves half a roadmap.
fn save_roadmap(prm: &LazyPrm, path: &std::path::Path) -> Result<(), PlanFailure> {
    Ok(prm.save_file(path).map_err(|source| PipelineError::RoadmapSave { path: path.to_path_buf(), source })?)
}

/// The time scaling's limits for this scene and swab, and its settings for this path.
fn time_scale_path(
    scene: &Scene,
    world: &CollisionValidity<'_>,
    space: &PlanningSpace,
    path: &[Config],
    length: f64,
    request: &MotionRequest,
) -> Result<TimedTrajectory, PlanFailure> {
    let robot: &Robot = &scene.robot;
    let mut limits = TimingLimits::from_robot(robot).map_err(PipelineError::TimeScaling)?;
    if let Some(stage) = &scene.stage {
        limits = limits.with_stage(StageLimits {
            index: robot.dof(),
            limit: DriveLimit { max_speed: stage.max_speed, max_accel: stage.max_accel },
            axis: scene.world_from_base.rotation * stage.direction.into_inner(),
        });
    }
    let tip_from_tool = robot.tip_from_tool().copied().unwrap_or_else(Isometry3::identity);
    // The swab's far end when it is held, else the tool's origin.
    let tip_from_point = match world.swab() {
        Some(swab) => tip_from_tool * swab.tool_from_swab() * Isometry3::translation(0.0, 0.0, swab.length()),
        None => tip_from_tool,
    };
    let zone = MouthZone::from_landmarks(&scene.head.landmarks);
    let cap = request.settings.tip_speed_cap;
    let zone_cap = move |p: &Point3<f64>, _: &[f64]| zone.contains(p).then_some(cap);
    let mut limits =
        limits.with_tip(TipSpeedLimit { tip_from_point, world_from_base: scene.world_from_base, zone_cap: &zone_cap });
    let near_face = request.settings.near_face.map(|rule| NearFaceLimit::new(rule, world, scene.world_from_base));
    if let Some(n) = &near_face {
        limits = limits.with_body(n.limit());
    }
    let s = &request.settings;
    // A short path needs no fine grid: its cost grows with the node count, and the corner
    // refinement keeps the corners exact whatever the base step.
    let max_step = (length / s.grid_steps).clamp(s.min_grid_step, s.max_grid_step);
    let settings = TimingSettings { period: s.period, max_step, safety: s.timing_safety, ..TimingSettings::default() };
    Ok(time_scale(space, path, &limits, &settings).map_err(PipelineError::TimeScaling)?)
}

/// How far (metric, mm: a bound on any body point's travel) a trajectory sample may lie from the
/// path piece it is taken on and still count as a state of that piece. The samples are
/// interpolations (time scaling) of interpolations (its grid) of the path's vertices, off the
/// exact line by rounding only (about 1e-12 mm here); 1e-9 mm is far below the f32 rounding the
/// margin already absorbs (`collision` module documentation).
const ON_PIECE: f64 = 1e-9;

/// Proves the trajectory the controller executes, `trajectory` sampled along `path` (as
/// [`plan_between`] makes it). The controller interpolates linearly between samples, so
/// a sample segment within one straight piece of `path` is a stretch of that piece's motion, and
/// a segment whose samples straddle a vertex cuts the corner. Each piece of `path` is proven
/// once (a chain: each vertex's clearance computed once), then every corner-cutting segment
/// alone; a sample that lies on no piece (which the time scaling never produces) is an error,
/// never a guess. Returns the smallest clearance over the checks and the sample segments proven.
pub fn certify_trajectory(
    world: &CollisionValidity<'_>,
    path: &[Config],
    trajectory: &Trajectory,
) -> Result<(f64, usize), PlanFailure> {
    let configs = &trajectory.configs;
    if configs.len() == 1 {
        let c = world.clearance(&configs[0]).ok_or(PipelineError::SampleOutOfLimits)?;
        return Ok((c.distance, 0));
    }
    let space = world.space();
    // The pieces with positive length, as the time scaling's grid takes them.
    let vertices = space.distinct_vertices(path);
    if vertices.len() < 2 {
        return Err(PipelineError::Invariant("a moving trajectory on a path of zero length").into());
    }
    let mut min_clearance = f64::INFINITY;
    let mut chain = world.motion_chain();
    for (k, w) in vertices.windows(2).enumerate() {
        let check =
            world.check_motion_in(&mut chain, w[0], w[1]).ok_or(PipelineError::PieceOutOfLimits { piece: k })?;
        if !check.free {
            return Err(PipelineError::PieceNotCertified { piece: k }.into());
        }
        min_clearance = min_clearance.min(check.min_clearance);
    }
    // Each sample's piece: the first at or after the previous sample's that holds it (the
    // samples advance along the path).
    let mut pieces = Vec::with_capacity(configs.len());
    let mut piece = 0;
    for (k, q) in configs.iter().enumerate() {
        while piece + 1 < vertices.len() && !on_piece(space, vertices[piece], vertices[piece + 1], q) {
            piece += 1;
        }
        if piece + 1 >= vertices.len() {
            return Err(PipelineError::SampleOffPath { sample: k }.into());
        }
        pieces.push(piece);
    }
    let mut corner_chain = world.motion_chain();
    for (k, w) in configs.windows(2).enumerate() {
        let (i, j) = (pieces[k], pieces[k + 1]);
        // Both samples on piece i, or the first at vertex i + 1 and both on piece i + 1: inside
        // that piece's proof.
        if i == j || (j == i + 1 && on_piece(space, vertices[j], vertices[j + 1], &w[0])) {
            continue;
        }
        let check = world
            .check_motion_in(&mut corner_chain, &w[0], &w[1])
            .ok_or(PipelineError::SegmentOutOfLimits { segment: k })?;
        if !check.free {
            return Err(PipelineError::NotCertified { segment: k, t: trajectory.times[k] }.into());
        }
        min_clearance = min_clearance.min(check.min_clearance);
    }
    Ok((min_clearance, configs.len() - 1))
}

/// Whether `q` is a state of the straight motion `a → b` (within [`ON_PIECE`]).
fn on_piece(space: &PlanningSpace, a: &[f64], b: &[f64], q: &[f64]) -> bool {
    // The fraction along the piece, by least squares over the coordinates; the metric distance
    // to the state there bounds how far any body point is from a proven state.
    let (num, den) = a.iter().zip(b).zip(q).fold((0.0, 0.0), |(n, d), ((x, y), z)| {
        let (dir, off) = (y - x, z - x);
        (n + dir * off, d + dir * dir)
    });
    let u = if den > 0.0 { (num / den).clamp(0.0, 1.0) } else { 0.0 };
    space.distance(&space.interpolate(a, b, u), q) <= ON_PIECE
}
