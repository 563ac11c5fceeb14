//! The `/tf` frame tree of one row: `world → base` (the platform and the stage position),
//! `base → section{i}_end` for every section, `base → tip`, and `tip → tool` (identity when
//! the robot defines no tool, so that the `tool` frame always exists). Every frame hangs from `base` rather than from the previous section so that a
//! panel showing one section's end does not depend on the whole chain's transforms.

use kinematics::{forward, Robot};
use nalgebra::Isometry3;

use super::messages::{FrameTransform, FrameTransforms, Quaternion, Time, Vector3};

pub const WORLD: &str = "world";
pub const BASE: &str = "base";
pub const TIP: &str = "tip";
pub const TOOL: &str = "tool";

/// The frame at the distal face of section `i`'s connector (1-based, as in the robot file).
pub fn section_end_frame(i: usize) -> String {
    format!("section{i}_end")
}

/// One transform; `parent_from_child` in millimetres.
pub fn transform(time: Time, parent: &str, child: &str, parent_from_child: &Isometry3<f64>) -> FrameTransform {
    FrameTransform {
        timestamp: time,
        parent_frame_id: parent.to_string(),
        child_frame_id: child.to_string(),
        translation: Vector3::from_mm(&parent_from_child.translation.vector),
        rotation: Quaternion::from_unit(&parent_from_child.rotation),
    }
}

/// The transforms of the robot at `angles`, its base at `world_from_base`.
pub fn row_transforms(robot: &Robot, world_from_base: &Isometry3<f64>, angles: &[f64], time: Time) -> FrameTransforms {
    let mut transforms = vec![transform(time, WORLD, BASE, world_from_base)];
    for (i, f) in forward::section_frames(robot, angles).expect("one angle per section").iter().enumerate() {
        transforms.push(transform(time, BASE, &section_end_frame(i + 1), &f.base_from_end));
    }
    transforms.push(transform(time, BASE, TIP, &forward::base_from_tip(robot, angles).expect("one angle per section")));
    let tip_from_tool = robot.tip_from_tool().copied().unwrap_or_else(Isometry3::identity);
    transforms.push(transform(time, TIP, TOOL, &tip_from_tool));
    FrameTransforms { transforms }
}

/// The tool frame in the base frame: the tip when the robot defines no tool.
pub fn base_from_tool(robot: &Robot, angles: &[f64]) -> Isometry3<f64> {
    forward::base_from_tip(robot, angles).expect("one angle per section")
        * robot.tip_from_tool().copied().unwrap_or_default()
}
