//! `swabplan check`: validates a scene and summarises it.

use std::path::PathBuf;

use anyhow::Result;
use planner::collision::pair_names;
use planner::scene::HEAD_REGIONS;
use serde::Serialize;

use crate::output::print_json;

#[derive(clap::Args)]
pub struct Args {
    /// Scene file (YAML).
    scene: PathBuf,
}

#[derive(Serialize)]
struct StageJson {
    direction: [f64; 3],
    travel: [f64; 2],
    max_speed: f64,
    max_accel: f64,
}

#[derive(Serialize)]
struct StartJson {
    angles: Vec<f64>,
    stage: f64,
    free: bool,
    clearance: f64,
    margin_ok: bool,
    closest: Option<[String; 2]>,
}

#[derive(Serialize)]
struct ObjectJson {
    name: String,
    solids: usize,
}

#[derive(Serialize)]
struct CheckJson {
    valid: bool,
    scene: String,
    robot: String,
    sections: usize,
    cables: usize,
    margin: f64,
    stage: Option<StageJson>,
    /// Obstacle groups that are not head regions, with their solid counts.
    objects: Vec<ObjectJson>,
    head_regions: Vec<String>,
    solids: usize,
    task_steps: Vec<String>,
    start: StartJson,
}

pub fn run(args: &Args) -> Result<()> {
    let planner = super::scene::load(&args.scene)?;
    let (scene, collision) = (planner.scene(), planner.collision());
    let start = collision.start_state(scene).map_err(|e| crate::exit::InvalidInput(format!("start_deg: {e}")))?;
    let c = collision.model.clearance(&start, None, &collision.touch_nothing);
    let mut objects: Vec<ObjectJson> = Vec::new();
    let mut head_regions = Vec::new();
    for solid in &scene.solids {
        if HEAD_REGIONS.contains(&solid.group.as_str()) {
            if !head_regions.contains(&solid.group) {
                head_regions.push(solid.group.clone());
            }
        } else if let Some(entry) = objects.iter_mut().find(|o| o.name == solid.group) {
            entry.solids += 1;
        } else {
            objects.push(ObjectJson { name: solid.group.clone(), solids: 1 });
        }
    }
    print_json(&CheckJson {
        valid: true,
        scene: args.scene.display().to_string(),
        robot: scene.robot.name.clone(),
        sections: scene.robot.dof(),
        cables: scene.robot.cables().len(),
        margin: scene.margin,
        stage: scene.stage.as_ref().map(|s| StageJson {
            direction: [s.direction.x, s.direction.y, s.direction.z],
            travel: s.travel,
            max_speed: s.max_speed,
            max_accel: s.max_accel,
        }),
        objects,
        head_regions,
        solids: scene.solids.len(),
        task_steps: scene.task.iter().map(|t| t.kind().name().to_string()).collect(),
        start: StartJson {
            angles: scene.start.clone(),
            stage: scene.start_stage,
            free: !c.collision,
            clearance: c.distance,
            margin_ok: c.margin_ok,
            closest: c.closest.as_ref().map(pair_names),
        },
    })
}
