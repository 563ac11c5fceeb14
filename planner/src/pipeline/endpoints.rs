//! Start and goal resolution: configurations as given, the scene's start, measured cable lengths
//! (inverse cable map), and tool or held-swab-tip regions (inverse kinematics at a few stage
//! positions).

use kinematics::cable_map::angles_from_lengths;
use kinematics::forward::base_from_tool;
use kinematics::inverse::{solve_all, IkFrame, IkOptions, IkTarget};
use kinematics::{KinematicsError, Robot};
use nalgebra::{Point3, Translation3, Vector3};

use super::failure::{PlanFailure, RequestError};
use crate::collision::pair_names;
use crate::scene::Scene;
use crate::space::Config;
use crate::validity::CollisionValidity;

/// Where the motion starts.
#[derive(Debug, Clone, PartialEq)]
pub enum StartSpec {
    /// Angles (rad), then optionally the stage (mm; the scene's start stage when left out).
    Config(Config),
    /// The scene's start (park) configuration.
    SceneStart,
    /// Measured absolute cable lengths (robot cable order, mm), matched within `tolerance` mm;
    /// the stage (mm) when the scene has one (the scene's start stage when `None`).
    Cables { lengths: Vec<f64>, tolerance: f64, stage: Option<f64> },
}

/// A tool pose region in the world frame: the tool origin within `position_tolerance` mm of
/// `position`, and its z axis within `axis_tolerance` rad of `axis` when given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToolRegion {
    pub position: Point3<f64>,
    pub axis: Option<Vector3<f64>>,
    pub position_tolerance: f64,
    pub axis_tolerance: f64,
}

/// Where the motion ends.
#[derive(Debug, Clone, PartialEq)]
pub enum GoalSpec {
    /// Angles (rad), then optionally the stage (mm; the start's stage when left out).
    Config(Config),
    /// Any configuration that puts the tool in the region.
    Tool(ToolRegion),
    /// Any configuration that puts the held swab's tip end in the region (the axis being the
    /// swab's axis, from handle to tip).
    SwabTip(ToolRegion),
}

/// Settings of the goal resolution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GoalSettings {
    /// Stage positions spread evenly over the travel, besides the ones aimed at the target.
    pub stage_samples: usize,
    /// Most goal configurations handed to the planner.
    pub max_goals: usize,
    /// Inverse-kinematics starts per stage position.
    pub ik_starts: usize,
}

impl Default for GoalSettings {
    fn default() -> Self {
        Self { stage_samples: 5, max_goals: 16, ik_starts: 24 }
    }
}

/// Splits a configuration given by the user into a full one: `dof` angles, then the stage
/// (`default_stage` when the scene has a stage and it is left out).
pub(crate) fn full_config(
    world: &CollisionValidity<'_>,
    values: &[f64],
    default_stage: f64,
    what: &'static str,
) -> Result<Config, PlanFailure> {
    let dof = world.model().dof();
    let q = match (values.len(), world.has_stage()) {
        (n, _) if n == dof => world.config(values, default_stage),
        (n, true) if n == dof + 1 => values.to_vec(),
        (found, with_stage) => {
            return Err(RequestError::AngleCount { what, dof, with_stage, found }.into());
        }
    };
    let stage = if world.has_stage() { q[dof] } else { world.model().config().stage.range().0 };
    world.model().state(&q[..dof], stage).map_err(|source| RequestError::State { what, source })?;
    Ok(q)
}

/// The start configuration, checked to keep the margin.
pub fn resolve_start(scene: &Scene, world: &CollisionValidity<'_>, start: &StartSpec) -> Result<Config, PlanFailure> {
    let q = match start {
        StartSpec::Config(v) => full_config(world, v, scene.start_stage, "start")?,
        StartSpec::SceneStart => world.config(&scene.start, scene.start_stage),
        StartSpec::Cables { lengths, tolerance, stage } => {
            let inverse = angles_from_lengths(&scene.robot, lengths, *tolerance).map_err(|e| match e {
                KinematicsError::InconsistentCables { excess, .. } => {
                    PlanFailure::Unreachable { what: format!("start: {e}"), distance: excess.abs() }
                }
                KinematicsError::CablesBeyondLimit { .. } => {
                    PlanFailure::Unreachable { what: format!("start: {e}"), distance: 0.0 }
                }
                other => RequestError::StartCables(other).into(),
            })?;
            let mut v = inverse.angles;
            if let (true, Some(s)) = (world.has_stage(), stage) {
                v.push(*s);
            }
            full_config(world, &v, scene.start_stage, "start")?
        }
    };
    let c = world.clearance(&q).ok_or(RequestError::StartOutsideLimits)?;
    if !c.margin_ok {
        let pair = c.allowed_closest.as_ref().filter(|_| c.allowed_slack < 0.0).or(c.closest.as_ref());
        return Err(PlanFailure::StartInCollision { pair: pair.map(pair_names), clearance: c.distance });
    }
    Ok(q)
}

/// The goal configurations that keep the margin, in a deterministic order.
pub fn resolve_goal(
    scene: &Scene,
    world: &CollisionValidity<'_>,
    goal: &GoalSpec,
    start: &[f64],
    settings: &GoalSettings,
) -> Result<Vec<Config>, PlanFailure> {
    let dof = world.model().dof();
    let candidates = match goal {
        GoalSpec::Config(v) => {
            let stage = if world.has_stage() { start[dof] } else { 0.0 };
            vec![full_config(world, v, stage, "goal")?]
        }
        GoalSpec::Tool(region) => tool_goals(scene, &scene.robot, world, region, start, settings)?,
        GoalSpec::SwabTip(region) => {
            let robot = swab_tip_robot(scene)?;
            tool_goals(scene, &robot, world, region, start, settings)?
        }
    };
    let mut valid = Vec::new();
    let mut best: Option<(f64, crate::collision::Clearance)> = None;
    for q in &candidates {
        let Some(c) = world.clearance(q) else { continue };
        if c.margin_ok {
            valid.push(q.clone());
        } else {
            let r = world.radius_of(&c);
            if best.as_ref().is_none_or(|(b, _)| r > *b) {
                best = Some((r, c));
            }
        }
    }
    if valid.is_empty() {
        let (pair, clearance) = match &best {
            Some((_, c)) => {
                let p = c.allowed_closest.as_ref().filter(|_| c.allowed_slack < 0.0).or(c.closest.as_ref());
                (p.map(pair_names), c.distance)
            }
            None => (None, f64::NAN),
        };
        return Err(PlanFailure::GoalInCollision { candidates: candidates.len(), pair, clearance });
    }
    valid.truncate(settings.max_goals.max(1));
    Ok(valid)
}

/// The stage positions tried for a tool goal: the one that puts the straight robot's tool
/// nearest the target along the stage axis, a few just beyond it (a bent robot reaches less far),
/// then an even spread over the travel; duplicates within 1 mm dropped.
fn stage_positions(
    scene: &Scene,
    robot: &Robot,
    world: &CollisionValidity<'_>,
    target: &Point3<f64>,
    spread: usize,
) -> Vec<f64> {
    let Some(stage) = &scene.stage else { return vec![0.0] };
    let (min, max) = world.model().config().stage.range();
    let straight = vec![0.0; robot.dof()];
    let tool0 = base_from_tool(robot, &straight)
        .ok()
        .map(|t| scene.world_from_base * Point3::from(t.translation.vector))
        .unwrap_or_else(|| scene.world_from_base * Point3::origin());
    let d = scene.world_from_base.rotation * stage.direction.into_inner();
    let aimed = (target - tool0).dot(&d);
    let mut out: Vec<f64> = Vec::new();
    let mut push = |s: f64| {
        let s = s.clamp(min, max);
        if out.iter().all(|o| (o - s).abs() > 1.0) {
            out.push(s);
        }
    };
    for offset in [0.0, 5.0, 15.0, 30.0] {
        push(aimed + offset);
    }
    for i in 0..spread {
        let f = if spread > 1 { i as f64 / (spread - 1) as f64 } else { 0.5 };
        push(min + f * (max - min));
    }
    out
}

/// The scene's robot with its "tool" moved to the held swab's tip end, so that the inverse
/// kinematics of a tool target solves for the swab tip.
fn swab_tip_robot(scene: &Scene) -> Result<Robot, RequestError> {
    let tip_from_tool = scene.robot.tip_from_tool().copied().ok_or(RequestError::NoTool)?;
    let swab = &scene.swab;
    let tool_from_tip_end = swab.tool_from_swab * Translation3::new(0.0, 0.0, swab.length);
    Robot::new(
        scene.robot.name.clone(),
        scene.robot.sections().to_vec(),
        scene.robot.cables().to_vec(),
        Some(tip_from_tool * tool_from_tip_end),
    )
    .map_err(RequestError::SwabTipRobot)
}

fn tool_goals(
    scene: &Scene,
    robot: &Robot,
    world: &CollisionValidity<'_>,
    region: &ToolRegion,
    start: &[f64],
    settings: &GoalSettings,
) -> Result<Vec<Config>, PlanFailure> {
    if !(region.position_tolerance.is_finite() && region.position_tolerance > 0.0) {
        return Err(RequestError::PositionTolerance.into());
    }
    if !(region.axis_tolerance.is_finite() && region.axis_tolerance >= 0.0) {
        return Err(RequestError::AxisTolerance.into());
    }
    let options = IkOptions {
        position_tolerance: region.position_tolerance,
        starts: settings.ik_starts.max(1),
        ..Default::default()
    };
    let mut out: Vec<Config> = Vec::new();
    let mut closest: Option<(f64, String)> = None;
    for s in stage_positions(scene, robot, world, &region.position, settings.stage_samples) {
        let base_from_world = world.model().world_from_base_at(s).inverse();
        let mut target = IkTarget::position((base_from_world * region.position).coords, IkFrame::Tool);
        if let Some(axis) = region.axis {
            target = target.with_axis(base_from_world.rotation * axis, region.axis_tolerance);
        }
        match solve_all(robot, &target, &options) {
            Ok(solutions) => out.extend(solutions.into_iter().map(|sol| world.config(&sol.angles, s))),
            Err(KinematicsError::Unreachable { what, distance, .. }) => {
                if closest.as_ref().is_none_or(|(d, _)| distance < *d) {
                    closest = Some((distance, what));
                }
            }
            Err(e) => return Err(RequestError::ToolGoal(e).into()),
        }
    }
    if out.is_empty() {
        let (distance, what) = closest.unwrap_or((f64::INFINITY, "no stage position tried".into()));
        let stages = if scene.stage.is_some() { " at any stage position tried" } else { "" };
        return Err(PlanFailure::Unreachable {
            what: format!("the tool region is out of reach{stages} ({what})"),
            distance,
        });
    }
    // Nearest the start first (in the metric): the planners try goals in this order, and a
    // short approach is what the task wants. Ties keep the deterministic solving order.
    let space = world.space();
    let mut keyed: Vec<(f64, usize, Config)> =
        out.into_iter().enumerate().map(|(i, q)| (space.distance(start, &q), i, q)).collect();
    keyed.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    Ok(keyed.into_iter().map(|(_, _, q)| q).collect())
}
