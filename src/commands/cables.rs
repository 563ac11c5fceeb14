//! `swabplan cables`: the angles that measured cable lengths put the robot in.

use std::path::PathBuf;

use anyhow::Result;
use kinematics::cable_map;
use serde::Serialize;

use crate::exit::InvalidInput;
use crate::input;
use crate::output::print_json;

#[derive(clap::Args)]
pub struct Args {
    /// Robot description file (YAML).
    #[arg(long)]
    robot: PathBuf,
    /// Absolute cable lengths in the robot file's cable order, comma-separated (mm).
    #[arg(long, allow_hyphen_values = true)]
    lengths: String,
    /// Largest disagreement between a cable and the fitted shape (mm).
    #[arg(long, default_value_t = 0.05, allow_negative_numbers = true)]
    tolerance: f64,
}

#[derive(Serialize)]
struct CablesJson {
    angles: Vec<f64>,
    residual: f64,
}

pub fn run(args: &Args) -> Result<()> {
    if !(args.tolerance.is_finite() && args.tolerance >= 0.0) {
        return Err(InvalidInput(format!("--tolerance must be a number ≥ 0 mm, got {}", args.tolerance)).into());
    }
    let robot = super::load_robot(&args.robot)?;
    let lengths = input::numbers(&args.lengths, "lengths")?;
    let fit = cable_map::angles_from_lengths(&robot, &lengths, args.tolerance)?;
    print_json(&CablesJson { angles: fit.angles, residual: fit.residual })
}
