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

/// What is wrong with a swab's dimensions; [`SwabError::field`] names the `swab` field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SwabError {
    #[error("the tip radius {tip} is less than the shaft radius {shaft}")]
    TipThinnerThanShaft { tip: f64, shaft: f64 },
    #[error("the tip ({tip_length} mm) must be shorter than the swab ({length} mm)")]
    TipTooLong { tip_length: f64, length: f64 },
    #[error("expected a distance from the tip between the tip length {tip_length} and the length {length} mm")]
    BreakPointOffShaft { tip_length: f64, length: f64 },
    #[error("the grip must be on the handle above the break point: less than {handle} mm from the handle end")]
    GripBelowBreak { handle: f64 },
}

impl SwabError {
    /// The offending field (`swab.tip_radius`, ...).
    pub fn field(&self) -> String {
        let name = match self {
            SwabError::TipThinnerThanShaft { .. } => "tip_radius",
            SwabError::TipTooLong { .. } => "tip_length",
            SwabError::BreakPointOffShaft { .. } => "break_point",
            SwabError::GripBelowBreak { .. } => "grip_offset",
        };
        format!("swab.{name}")
    }
}

impl SwabGeometry {
    /// Builds the geometry, or says which dimension is wrong.
    pub fn from_file(f: &SwabFile) -> Result<Self, SwabError> {
        let (length, tip_length, break_point) = (f.length.0, f.tip_length.0, f.break_point.0);
        if f.tip_radius.0 < f.shaft_radius.0 {
            return Err(SwabError::TipThinnerThanShaft { tip: f.tip_radius.0, shaft: f.shaft_radius.0 });
        }
        if tip_length >= length {
            return Err(SwabError::TipTooLong { tip_length, length });
        }
        // The break point lies on the bare shaft between the tip and the handle.
        if break_point <= tip_length || break_point >= length {
            return Err(SwabError::BreakPointOffShaft { tip_length, length });
        }
        // The tool must hold the handle part, which stays with the robot after the break.
        if f.grip_offset.0 >= length - break_point {
            return Err(SwabError::GripBelowBreak { handle: length - break_point });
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
