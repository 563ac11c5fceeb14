//! `swabplan clearance`: signed clearance of configurations against a scene.

use std::path::PathBuf;

use anyhow::Result;
use planner::collision::{pair_names, SceneCollision};
use planner::scene::Scene;
use serde::Serialize;

use crate::exit::InvalidInput;
use crate::input;
use crate::output::print_json;

#[derive(clap::Args)]
pub struct Args {
    /// Scene file (YAML).
    scene: PathBuf,
    /// Bending angles, one per section, comma-separated (radians, or degrees with --deg); with
    /// an insertion stage, one more value may follow: the stage position (mm).
    #[arg(long, allow_hyphen_values = true, required_unless_present = "stdin", conflicts_with = "stdin")]
    angles: Option<String>,
    /// Read one configuration per line from standard input.
    #[arg(long)]
    stdin: bool,
    /// The robot holds the swab.
    #[arg(long)]
    attached: bool,
    /// The angles are in degrees (a stage position stays in mm).
    #[arg(long)]
    deg: bool,
}

#[derive(Serialize)]
struct ClearanceJson {
    collision: bool,
    clearance: f64,
    margin_ok: bool,
    closest: Option<[String; 2]>,
}

pub fn run(args: &Args) -> Result<()> {
    let planner = super::scene::load(&args.scene)?;
    let (scene, collision) = (planner.scene(), planner.collision());
    match &args.angles {
        Some(text) => one(scene, collision, text, args),
        None => input::for_each_stdin_line(|line| one(scene, collision, line, args)),
    }
}

fn one(scene: &Scene, collision: &SceneCollision, text: &str, args: &Args) -> Result<()> {
    let values = input::numbers(text, "angles")?;
    let dof = scene.robot.dof();
    let (angles, stage) = match (values.len(), &scene.stage) {
        (n, _) if n == dof => (values, scene.start_stage),
        (n, Some(_)) if n == dof + 1 => (values[..dof].to_vec(), values[dof]),
        (n, stage) => {
            let also =
                if stage.is_some() { format!(" (or {} with the stage position)", dof + 1) } else { String::new() };
            return Err(InvalidInput(format!("expected {dof} angles{also}, got {n} values")).into());
        }
    };
    let angles: Vec<f64> = if args.deg { angles.into_iter().map(f64::to_radians).collect() } else { angles };
    let state = collision.model.state(&angles, stage).map_err(|e| InvalidInput(e.to_string()))?;
    let c = collision.model.clearance(&state, collision.held(args.attached), &collision.touch_nothing);
    print_json(&ClearanceJson {
        collision: c.collision,
        clearance: c.distance,
        margin_ok: c.margin_ok,
        closest: c.closest.as_ref().map(pair_names),
    })
}
