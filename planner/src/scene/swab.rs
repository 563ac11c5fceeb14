//! The swab: its dimensions, where the tool grips it, and the frame it is described in.
//!
//! Swab frame: origin at the handle end, z along the shaft toward the tip (the collision model's
//! `Swab` uses the same frame). The tip occupies z ∈ [length − tip_length, length]; the break
//! point is `break_point` from the tip end, at z = length − break_point.

use nalgebra::{Isometry3, Point3};
use schemars::JsonSchema;
use serde::Deserialize;

use files::values::{NonNegative, Positive};

/// The `swab` section. Defaults: the commercial throat swab of domain.md (153 mm long, tip
/// Ø3 × 20.5 mm, break point 80 mm from the tip) with a Ø2 mm shaft (design range Ø1-2 mm).
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct SwabFile {
    /// Overall length, handle end to tip end (mm).
    pub length: Positive,
    /// Radius of the shaft and handle (mm).
    pub shaft_radius: Positive,
    /// Radius of the foam tip (mm), at least the shaft radius.
    pub tip_radius: Positive,
    /// Length of the foam tip (mm).
    pub tip_length: Positive,
    /// Distance of the break point from the tip end (mm): what ends up in the tube.
    pub break_point: Positive,
    /// Distance from the handle end to where the tool's gripping face holds it (mm). 0: the
    /// suction cup holds the handle's end face, the swab continuing along the tool axis.
    pub grip_offset: NonNegative,
}

impl Default for SwabFile {
    fn default() -> Self {
        Self {
            length: Positive(153.0),
            shaft_radius: Positive(1.0),
            tip_radius: Positive(1.5),
            tip_length: Positive(20.5),
            break_point: Positive(80.0),
            grip_offset: NonNegative(0.0),
        }
    }
}

/// The swab as the planner uses it.
#[derive(Debug, Clone, PartialEq)]
pub struct SwabGeometry {
    pub length: f64,
    pub shaft_radius: f64,
    pub tip_radius: f64,
    pub tip_length: f64,
    /// From the tip end (mm).
    pub break_point: f64,
    pub grip_offset: f64,
    /// The swab frame in the tool frame once gripped: the swab runs along the tool's z axis,
    /// its handle end `grip_offset` behind the tool's gripping face.
    pub tool_from_swab: Isometry3<f64>,
}

impl SwabGeometry {
    /// Builds the geometry; `Err((field, message))` names the offending `swab` field.
    pub fn from_file(f: &SwabFile) -> Result<Self, (String, String)> {
        let (length, tip_length, break_point) = (f.length.0, f.tip_length.0, f.break_point.0);
        let bad = |field: &str, m: String| Err((format!("swab.{field}"), m));
        if f.tip_radius.0 < f.shaft_radius.0 {
            return bad(
                "tip_radius",
                format!("the tip radius {} is less than the shaft radius {}", f.tip_radius, f.shaft_radius),
            );
        }
        if tip_length >= length {
            return bad("tip_length", format!("the tip ({tip_length} mm) must be shorter than the swab ({length} mm)"));
        }
        // The break point lies on the bare shaft between the tip and the handle.
        if break_point <= tip_length || break_point >= length {
            return bad(
                "break_point",
                format!(
                    "expected a distance from the tip between the tip length {tip_length} and the length {length} mm"
                ),
            );
        }
        // The tool must hold the handle part, which stays with the robot after the break.
        if f.grip_offset.0 >= length - break_point {
            return bad(
                "grip_offset",
                format!(
                    "the grip must be on the handle above the break point: less than {} mm from the handle end",
                    length - break_point
                ),
            );
        }
        Ok(Self {
            length,
            shaft_radius: f.shaft_radius.0,
            tip_radius: f.tip_radius.0,
            tip_length,
            break_point,
            grip_offset: f.grip_offset.0,
            tool_from_swab: Isometry3::translation(0.0, 0.0, -f.grip_offset.0),
        })
    }

    /// The tip end in the swab frame.
    pub fn tip_end(&self) -> Point3<f64> {
        Point3::new(0.0, 0.0, self.length)
    }

    /// The break point in the swab frame.
    pub fn break_point_in_swab(&self) -> Point3<f64> {
        Point3::new(0.0, 0.0, self.length - self.break_point)
    }
}
