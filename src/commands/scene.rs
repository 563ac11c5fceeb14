//! Scene loading shared by the scene commands.

use std::path::Path;

use anyhow::{Context, Result};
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
