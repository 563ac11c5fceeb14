//! `swabplan workspace`: exact reachable bounds of the tip and the cable-length ranges, with an
//! optional point cloud and plot.
//!
//! - [`points`]: the point cloud's CSV;
//! - [`plot`]: its SVG plot (three projections with the bounds).
//!
//! The analysis is `kinematics::workspace`; the files are the program's, since only it writes
//! them.

pub mod plot;
pub mod points;

use std::path::PathBuf;

use anyhow::Result;
use kinematics::workspace;
use serde::Serialize;
use serde_json::{Map, Value};

use crate::output::print_json;

#[derive(clap::Args)]
pub struct Args {
    /// Robot description file (YAML).
    #[arg(long)]
    robot: PathBuf,
    /// Write a grid of reachable tip positions as CSV (x,y,z,alpha1..alphaN).
    #[arg(long)]
    points: Option<PathBuf>,
    /// Write an SVG plot of the point cloud (x-z, y-z, x-y views) with the bounds.
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Grid angles per section for the point cloud (default: about 20,000 points in all).
    #[arg(long)]
    per_axis: Option<usize>,
}

#[derive(Serialize)]
struct WorkspaceJson {
    x: [f64; 2],
    y: [f64; 2],
    z: [f64; 2],
    cables: Map<String, Value>,
}

pub fn run(args: &Args) -> Result<()> {
    let robot = super::load_robot(&args.robot)?;
    let bounds = workspace::tip_bounds(&robot);
    if let Some(path) = &args.points {
        crate::output::location::output_file("--points", path)?;
    }
    if let Some(path) = &args.plot {
        crate::output::location::output_file("--plot", path)?;
    }
    if args.points.is_some() || args.plot.is_some() {
        let per_axis = args.per_axis.unwrap_or_else(|| default_per_axis(robot.dof()));
        let points = workspace::sample_points(&robot, per_axis)?;
        if let Some(path) = &args.points {
            points::write_points_csv(path, &points)?;
        }
        if let Some(path) = &args.plot {
            plot::write_svg(path, &points, &bounds)?;
        }
    }
    let cables = bounds.cables.iter().map(|c| (c.name.clone(), serde_json::json!(c.range))).collect();
    print_json(&WorkspaceJson { x: bounds.x, y: bounds.y, z: bounds.z, cables })
}

/// Angles per section that give about 20,000 grid points (at least 3, limits included).
fn default_per_axis(dof: usize) -> usize {
    let per = 20_000f64.powf(1.0 / dof.max(1) as f64).round() as usize;
    per.clamp(3, 201)
}

#[cfg(test)]
pub(crate) mod tests {
    use std::path::{Path, PathBuf};

    use kinematics::Robot;

    pub fn robot(file: &str) -> Robot {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/robots").join(file);
        kinematics::load_robot(&path).unwrap_or_else(|e| panic!("{e}"))
    }

    pub fn series_unit() -> Robot {
        robot("series-unit.yaml")
    }

    /// A fresh directory under the system's temporary directory.
    pub fn scratch_dir(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("swabplan-workspace-files-{}", std::process::id())).join(name);
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
        dir
    }

    pub fn names_in(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap_or_else(|e| panic!("{e}"))
            .map(|e| e.unwrap_or_else(|e| panic!("{e}")).file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }
}
