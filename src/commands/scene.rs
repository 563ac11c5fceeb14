//! Scene loading shared by the scene commands.

use std::path::Path;

use anyhow::{Context, Result};
use tasks::schedule::{ReadOptions, Schedule, ScheduleFile};
use tasks::sequencer::{Procedure, SequenceOptions};
use tasks::{Planner, PlannerError};

/// Loads a scene file and builds its planner (the scene and its collision model).
pub fn load(path: &Path) -> Result<Planner> {
    load_with_head(path, None)
}

/// As [`load`], the scene's head replaced by a measured head file when `head` is given.
pub fn load_with_head(path: &Path, head: Option<&Path>) -> Result<Planner> {
    let scene = match head {
        Some(h) => planner::scene::load_scene_with_head(path, h)?,
        None => planner::scene::load_scene(path)?,
    };
    Planner::from_scene(scene)
        .map_err(|e| match e {
            PlannerError::Collision(e) => crate::exit::InvalidInput(format!("{}: {e}", path.display())),
            other => crate::exit::InvalidInput(format!("{}: {other}", path.display())),
        })
        .context("building the collision model")
}

/// What the output says about a measured head: the file and the anatomy it left at the defaults
/// (`--head FILE`; absent for the scene's own head).
#[derive(serde::Serialize)]
pub struct HeadJson {
    pub file: String,
    pub assumed: Vec<String>,
}

impl HeadJson {
    pub fn of(scene: &planner::scene::Scene) -> Option<Self> {
        let s = &scene.head_source;
        Some(Self { file: s.file()?.display().to_string(), assumed: s.assumed()?.to_vec() })
    }
}

/// Reads a procedure's schedule file and plans the scene's task with `options` (what is held at
/// any time comes from that plan), checking that the file is that plan's, phases and rows (else
/// status 2 at the first row that is not). For `abort` and `replan`.
pub fn planned_schedule(
    planner: &Planner,
    path: &Path,
    options: &SequenceOptions,
) -> Result<(Procedure, ScheduleFile)> {
    let scene = planner.scene();
    let file = Schedule::read_csv(path, &scene.robot, ReadOptions { stage: Some(scene.stage.is_some()), period: None })
        .map_err(|e| anyhow::Error::new(crate::exit::InvalidInput(e.to_string())))
        .context("reading the schedule")?;
    let procedure = planner
        .plan(options)
        .map_err(|f| crate::exit::NoSolution(format!("planning the scene's task to know what is held: {}", f.error)))?;
    procedure
        .check_phases(&file, path)
        .and_then(|()| procedure.check_rows(&file, path))
        .map_err(|e| anyhow::Error::new(crate::exit::InvalidInput(e.to_string())))
        .context("reading the schedule")?;
    Ok((procedure, file))
}
