//! Scene loading shared by the scene commands.

use std::path::Path;

use anyhow::{Context, Result};
use planner::collision::SceneCollision;
use planner::scene::Scene;

/// Loads a scene file and builds its collision model.
pub fn load(path: &Path) -> Result<(Scene, SceneCollision)> {
    let scene = planner::scene::load_scene(path)?;
    let collision = SceneCollision::new(&scene)
        .map_err(|e| crate::exit::InvalidInput(format!("{}: {e}", path.display())))
        .context("building the collision model")?;
    Ok((scene, collision))
}
