//! One module per command.

pub mod abort;
pub mod bench;
pub mod cables;
pub mod check;
pub mod clearance;
pub mod completions;
pub mod dry_run;
pub mod fk;
pub mod ik;
pub mod place;
pub mod plan;
pub mod replan;
pub mod run;
pub mod scene;
pub mod schema;
pub mod serve;
pub mod suite;
pub mod sweep;
pub mod sweep_merge;
pub mod validate;
pub mod workspace;

use std::path::Path;

use anyhow::Result;
use kinematics::Robot;

/// Loads the robot file named by `--robot`.
/// A scene file given instead is named as such, with the robot file it uses.
pub fn load_robot(path: &Path) -> Result<Robot> {
    kinematics::load_robot(path).map_err(|e| match scene_instead(path) {
        Some(robot) => crate::exit::InvalidInput(format!(
            "{}: this is a scene file; --robot wants a robot file (sections, cables, drive){robot}",
            path.display()
        ))
        .into(),
        None => e.into(),
    })
}

/// When `path` reads as a scene file (top-level `robot:` beside `head:`, `task:` or `base:`),
/// how to name its robot: ", such as this scene's robot FILE" or "".
fn scene_instead(path: &Path) -> Option<String> {
    let text = std::fs::read_to_string(path).ok()?;
    // Top-level keys: unindented `key:` lines (a scene's are never in flow style at the top).
    let top: Vec<(&str, &str)> = text
        .lines()
        .filter(|l| !l.starts_with([' ', '\t', '#', '-']))
        .filter_map(|l| l.split_once(':'))
        .map(|(k, v)| (k.trim(), v.split('#').next().unwrap_or_default().trim()))
        .collect();
    let has = |key: &str| top.iter().any(|(k, _)| *k == key);
    if !(has("robot") && (has("head") || has("task") || has("base"))) {
        return None;
    }
    let robot = top.iter().find(|(k, _)| *k == "robot").map(|(_, v)| *v).unwrap_or_default();
    Some(if robot.is_empty() {
        String::new()
    } else {
        // A robot file named relative to the scene's directory, as the scene loader reads it.
        let file = path.parent().unwrap_or(Path::new("")).join(robot.trim_matches(['"', '\'']));
        format!(", such as this scene's robot {}", file.display())
    })
}
