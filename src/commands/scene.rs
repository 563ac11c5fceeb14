//! Scene loading shared by the scene commands.

use std::path::Path;

use anyhow::{Context, Result};
use tasks::{Planner, PlannerError};

/// Loads a scene file and builds its planner (the scene and its collision model).
pub fn load(path: &Path) -> Result<Planner> {
    let scene = planner::scene::load_scene(path)?;
    Planner::from_scene(scene)
        .map_err(|e| match e {
            PlannerError::Collision(e) => crate::exit::InvalidInput(format!("{}: {e}", path.display())),
            other => crate::exit::InvalidInput(format!("{}: {other}", path.display())),
        })
        .context("building the collision model")
}
