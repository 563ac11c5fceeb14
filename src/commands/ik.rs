//! `swabplan ik`: angles that put the tip (or the tool) at a position, optionally with its axis
//! inside a cone around a direction.

use std::path::PathBuf;

use anyhow::Result;
use kinematics::inverse::{self, IkFrame, IkOptions, IkTarget};
use nalgebra::Vector3;
use serde::Serialize;

use crate::exit::InvalidInput;
use crate::input;
use crate::output::print_json;

#[derive(clap::Args)]
pub struct Args {
    /// Robot description file (YAML).
    #[arg(long)]
    robot: PathBuf,
    /// Target position X,Y,Z in the base frame (mm).
    #[arg(long, allow_hyphen_values = true)]
    target: String,
    /// The target is for the tool frame (the robot file's tip_from_tool), not the tip.
    #[arg(long)]
    tool: bool,
    /// Wanted direction UX,UY,UZ of the frame's z axis (any length).
    #[arg(long, allow_hyphen_values = true, requires = "axis_tol_deg")]
    axis: Option<String>,
    /// Half-angle of the cone around --axis that the axis must lie in (degrees).
    #[arg(long, requires = "axis")]
    axis_tol_deg: Option<f64>,
}

#[derive(Serialize)]
struct IkJson {
    angles: Vec<f64>,
    position_error: f64,
    axis_error_deg: Option<f64>,
}

pub fn run(args: &Args) -> Result<()> {
    let robot = super::load_robot(&args.robot)?;
    let [x, y, z] = input::fixed::<3>(&args.target, "target")?;
    // Twice the straight robot (with its tool) is beyond any point it can reach by far: such a
    // target is a typing error, not a search that fails.
    let tool = if args.tool { robot.tip_from_tool().map_or(0.0, |t| t.translation.vector.norm()) } else { 0.0 };
    let reach = robot.straight_length() + tool;
    let distance = Vector3::new(x, y, z).norm();
    if distance > 2.0 * reach {
        return Err(InvalidInput(format!(
            "target: expected a point within {:.0} mm of the base (twice the robot's reach of {reach:.0} mm), got one \
             {distance:.0} mm away",
            2.0 * reach
        ))
        .into());
    }
    let frame = if args.tool { IkFrame::Tool } else { IkFrame::Tip };
    let mut target = IkTarget::position(Vector3::new(x, y, z), frame);
    if let (Some(axis), Some(tol)) = (&args.axis, args.axis_tol_deg) {
        let [ux, uy, uz] = input::fixed::<3>(axis, "axis")?;
        if !(tol.is_finite() && tol >= 0.0) {
            return Err(InvalidInput(format!("--axis-tol-deg must be an angle ≥ 0, got {tol}")).into());
        }
        target = target.with_axis(Vector3::new(ux, uy, uz), tol.to_radians());
    }
    let solution = inverse::solve(&robot, &target, &IkOptions::default())?;
    print_json(&IkJson {
        angles: solution.angles,
        position_error: solution.position_error,
        axis_error_deg: solution.axis_error.map(f64::to_degrees),
    })
}
