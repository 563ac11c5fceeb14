//! `swabplan plan`: one motion from a start to a goal configuration or tool pose: sampling
//! planner, smoothing, time scaling, certified check, and the cable-length schedule.

use std::path::{Path, PathBuf};
use std::time::Duration;

use anyhow::Result;
use nalgebra::{Point3, Vector3};
use planner::pipeline::{
    plan_motion, GoalSpec, MotionPlan, MotionRequest, PlanFailure, PlannerChoice, StartSpec, ToolRegion,
};
use serde::Serialize;

use crate::exit::{InvalidInput, NoSolution};
use crate::input;
use crate::output::print_json;

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum PlannerName {
    RrtConnect,
    RrtStar,
    Prm,
}

impl PlannerName {
    /// The planner this names; `roadmap`: PRM's roadmap file, if any.
    pub fn choice(self, roadmap: Option<PathBuf>) -> PlannerChoice {
        match self {
            PlannerName::RrtConnect => PlannerChoice::RrtConnect,
            PlannerName::RrtStar => PlannerChoice::RrtStar,
            PlannerName::Prm => PlannerChoice::Prm { roadmap },
        }
    }
}

#[derive(clap::Args)]
#[command(group = clap::ArgGroup::new("from_group").required(true).args(["from", "from_start", "from_cables"]))]
#[command(group = clap::ArgGroup::new("to_group").required(true).args(["to", "to_tool", "to_swab_tip"]))]
pub struct Args {
    /// Scene file (YAML).
    scene: PathBuf,
    /// Start angles A1,... (radians, or degrees with --deg); with a stage, one more value may
    /// follow: the stage position (mm; the scene's start stage when left out).
    #[arg(long, allow_hyphen_values = true)]
    from: Option<String>,
    /// Start at the scene's start (park) configuration.
    #[arg(long)]
    from_start: bool,
    /// Start where measured absolute cable lengths L1,... (mm, robot cable order) put the robot
    /// (the stage at the scene's start stage).
    #[arg(long, allow_hyphen_values = true)]
    from_cables: Option<String>,
    /// Goal angles A1,... (radians, or degrees with --deg); with a stage, one more value may
    /// follow: the stage position (mm; the start's stage when left out).
    #[arg(long, allow_hyphen_values = true)]
    to: Option<String>,
    /// Goal tool pose `X,Y,Z[,UX,UY,UZ]` in world coordinates (mm): the tool origin, and
    /// optionally the direction of its axis.
    #[arg(long, allow_hyphen_values = true)]
    to_tool: Option<String>,
    /// Goal for the held swab's tip end `X,Y,Z[,UX,UY,UZ]` in world coordinates (mm), optionally
    /// with the swab's axis (handle to tip); implies --attached. Tolerances as for --to-tool.
    #[arg(long, allow_hyphen_values = true)]
    to_swab_tip: Option<String>,
    /// Position tolerance of --to-tool (mm).
    #[arg(long, default_value_t = 1.0)]
    tool_tol: f64,
    /// Axis tolerance of --to-tool (degrees).
    #[arg(long, default_value_t = 5.0)]
    axis_tol_deg: f64,
    /// The robot holds the swab.
    #[arg(long)]
    attached: bool,
    /// Seed of the planner and the shortcutting.
    #[arg(long, default_value_t = 0, allow_negative_numbers = true, value_parser = crate::input::parse_seed)]
    seed: u64,
    #[arg(long, value_enum, default_value_t = PlannerName::RrtConnect)]
    planner: PlannerName,
    /// Roadmap file of the prm planner: loaded if it exists (its checks redone lazily unless it
    /// was saved for this same scene file and swab), saved after the query.
    #[arg(long)]
    roadmap: Option<PathBuf>,
    /// Iteration limit of the planner.
    #[arg(long, default_value_t = 10_000)]
    iterations: usize,
    /// Wall-clock limit of the planner (ms; goal resolution included).
    #[arg(long)]
    time_limit_ms: Option<u64>,
    /// Write the cable-length schedule here (CSV, control period 0.01 s).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Angles in degrees (stage positions stay in mm).
    #[arg(long)]
    deg: bool,
    /// Tolerance of --from-cables (mm).
    #[arg(long, default_value_t = 0.05)]
    cable_tol: f64,
}

#[derive(Serialize)]
struct SuccessJson {
    success: bool,
    planner: &'static str,
    seed: u64,
    planning_ms: f64,
    smoothing_ms: f64,
    displacement_bound_mm: f64,
    tip_travel_mm: f64,
    duration_s: f64,
    min_clearance: f64,
    max_cable_speed: f64,
    goal: Vec<f64>,
    samples: usize,
    out: Option<String>,
}

#[derive(Serialize)]
struct FailureJson {
    success: bool,
    kind: &'static str,
    reason: String,
}

/// Angles (converted from degrees when asked) with a possible trailing stage value kept in mm.
fn config(text: &str, deg: bool, dof: usize, what: &str) -> Result<Vec<f64>> {
    let mut v = input::numbers(text, what)?;
    if deg {
        for a in v.iter_mut().take(dof) {
            *a = a.to_radians();
        }
    }
    Ok(v)
}

/// A short key naming the world a roadmap's cached checks belong to: the scene file's bytes
/// and the swab flag (FNV-1a; stable across runs and platforms).
fn world_key(scene: &Path, attached: bool) -> Result<String> {
    let bytes = std::fs::read(scene).map_err(|e| InvalidInput(format!("{}: {e}", scene.display())))?;
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes.iter().chain([u8::from(attached)].iter()) {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    Ok(format!("scene-{h:016x}-swab-{attached}"))
}

fn request(args: &Args, dof: usize) -> Result<MotionRequest> {
    let start = if let Some(t) = &args.from {
        StartSpec::Config(config(t, args.deg, dof, "from")?)
    } else if let Some(t) = &args.from_cables {
        if !(args.cable_tol.is_finite() && args.cable_tol > 0.0) {
            return Err(
                InvalidInput(format!("--cable-tol must be a positive number of mm, got {}", args.cable_tol)).into()
            );
        }
        StartSpec::Cables { lengths: input::numbers(t, "from-cables")?, tolerance: args.cable_tol, stage: None }
    } else {
        StartSpec::SceneStart
    };
    let goal = if let Some(t) = &args.to {
        GoalSpec::Config(config(t, args.deg, dof, "to")?)
    } else if let Some((t, what)) =
        args.to_tool.as_ref().map(|t| (t, "to-tool")).or(args.to_swab_tip.as_ref().map(|t| (t, "to-swab-tip")))
    {
        let v = input::numbers(t, what)?;
        let axis = match v.len() {
            3 => None,
            6 => Some(Vector3::new(v[3], v[4], v[5])),
            n => return Err(InvalidInput(format!("{what}: expected 3 or 6 comma-separated numbers, got {n}")).into()),
        };
        if axis.is_some_and(|a| a.norm().is_nan() || a.norm() <= 1e-12) {
            return Err(InvalidInput(format!("{what}: the axis must be a non-zero vector")).into());
        }
        if !(args.axis_tol_deg.is_finite() && args.axis_tol_deg >= 0.0) {
            return Err(InvalidInput(format!("--axis-tol-deg must be an angle ≥ 0, got {}", args.axis_tol_deg)).into());
        }
        let region = ToolRegion {
            position: Point3::new(v[0], v[1], v[2]),
            axis,
            position_tolerance: args.tool_tol,
            axis_tolerance: args.axis_tol_deg.to_radians(),
        };
        if args.to_tool.is_some() {
            GoalSpec::Tool(region)
        } else {
            GoalSpec::SwabTip(region)
        }
    } else {
        return Err(InvalidInput("one of --to, --to-tool and --to-swab-tip is required".into()).into());
    };
    if args.iterations == 0 {
        return Err(InvalidInput("--iterations must be at least 1".into()).into());
    }
    if args.roadmap.is_some() && args.planner != PlannerName::Prm {
        return Err(InvalidInput("--roadmap needs --planner prm".into()).into());
    }
    let planner = args.planner.choice(args.roadmap.clone());
    let mut r = MotionRequest::new(start, goal);
    r.attached = args.attached || args.to_swab_tip.is_some();
    r.planner = planner;
    r.seed = args.seed;
    r.iterations = args.iterations;
    r.time_limit = args.time_limit_ms.map(Duration::from_millis);
    r.world_key = Some(world_key(&args.scene, r.attached)?);
    Ok(r)
}

pub fn run(args: &Args) -> Result<()> {
    let planner = super::scene::load(&args.scene)?;
    let (scene, collision) = (planner.scene(), planner.collision());
    let request = request(args, scene.robot.dof())?;
    if let Some(out) = &args.out {
        crate::output::location::output_file("--out", out)?;
    }
    match plan_motion(scene, collision, &request) {
        Ok(plan) => success(scene, &plan, args),
        Err(PlanFailure::InvalidRequest(what)) => Err(InvalidInput(what.to_string()).into()),
        Err(f @ PlanFailure::Internal(_)) => Err(anyhow::anyhow!("{f}")),
        Err(f) => {
            print_json(&FailureJson { success: false, kind: f.kind(), reason: f.to_string() })?;
            Err(NoSolution(format!("{}: {f}", f.kind())).into())
        }
    }
}

fn success(scene: &planner::scene::Scene, plan: &MotionPlan, args: &Args) -> Result<()> {
    let has_stage = scene.stage.is_some();
    let period = tasks::schedule::DEFAULT_PERIOD;
    let schedule = tasks::schedule::Schedule::from_trajectory(&scene.robot, plan.trajectory(), has_stage, period)?;
    if let Some(out) = &args.out {
        schedule.write_csv(out)?;
    }
    print_json(&SuccessJson {
        success: true,
        planner: plan.planner,
        seed: plan.seed,
        planning_ms: plan.times.resolve_ms + plan.times.planning_ms,
        smoothing_ms: plan.times.smoothing_ms,
        displacement_bound_mm: plan.displacement_bound_mm,
        tip_travel_mm: plan.tip_travel_mm,
        duration_s: plan.duration(),
        min_clearance: plan.min_clearance,
        max_cable_speed: plan.max_cable_speed(),
        goal: plan.goals[plan.goal_index].clone(),
        samples: schedule.rows.len(),
        out: args.out.as_ref().map(|p| p.display().to_string()),
    })
}
