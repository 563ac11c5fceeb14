//! `swabplan fk`: forward kinematics of one configuration, or of one per standard-input line.

use std::path::PathBuf;

use anyhow::Result;
use kinematics::{cable_map, forward, Robot};
use serde::Serialize;

use crate::input;
use crate::output::{print_json, FrameJson};

#[derive(clap::Args)]
pub struct Args {
    /// Robot description file (YAML).
    #[arg(long)]
    robot: PathBuf,
    /// Bending angles, one per section, comma-separated (radians, or degrees with --deg).
    #[arg(long, allow_hyphen_values = true, required_unless_present = "stdin", conflicts_with = "stdin")]
    angles: Option<String>,
    /// Read one comma-separated configuration per line from standard input.
    #[arg(long)]
    stdin: bool,
    /// The angles are in degrees.
    #[arg(long)]
    deg: bool,
}

#[derive(Serialize)]
struct SectionJson {
    arc_length: f64,
    connector: f64,
    plane: f64,
    limit: f64,
    spans: u32,
    end_position: [f64; 3],
}

#[derive(Serialize)]
struct CableJson<'a> {
    name: &'a str,
    section: usize,
    angle: f64,
    radius: f64,
    length: f64,
    delta: f64,
}

#[derive(Serialize)]
struct FkJson<'a> {
    angles: &'a [f64],
    tip: FrameJson,
    #[serde(skip_serializing_if = "Option::is_none")]
    tool: Option<FrameJson>,
    sections: Vec<SectionJson>,
    cables: Vec<CableJson<'a>>,
}

pub fn run(args: &Args) -> Result<()> {
    let robot = super::load_robot(&args.robot)?;
    match &args.angles {
        Some(text) => one(&robot, text, args.deg),
        None => input::for_each_stdin_line(|line| one(&robot, line, args.deg)),
    }
}

fn one(robot: &Robot, text: &str, deg: bool) -> Result<()> {
    let angles = input::angles(text, deg, "angles")?;
    robot.check_angles(&angles)?;
    let frames = forward::section_frames(robot, &angles)?;
    let base_from_tip = frames.last().map(|f| f.base_from_end).unwrap_or_default();
    let lengths = cable_map::cable_lengths(robot, &angles)?;
    let straight = cable_map::straight_lengths(robot);
    let json = FkJson {
        angles: &angles,
        tip: FrameJson::from(&base_from_tip),
        tool: robot.tip_from_tool().map(|t| FrameJson::from(&(base_from_tip * t))),
        sections: robot
            .sections()
            .iter()
            .zip(&frames)
            .map(|(s, f)| {
                let p = f.base_from_end.translation.vector;
                SectionJson {
                    arc_length: s.arc_length,
                    connector: s.connector,
                    plane: s.plane,
                    limit: s.limit,
                    spans: s.spans,
                    end_position: [p.x, p.y, p.z],
                }
            })
            .collect(),
        cables: robot
            .cables()
            .iter()
            .enumerate()
            .map(|(i, c)| CableJson {
                name: &c.name,
                section: c.section + 1,
                angle: c.angle,
                radius: c.radius,
                length: lengths[i],
                delta: lengths[i] - straight[i],
            })
            .collect(),
    };
    print_json(&json)
}
