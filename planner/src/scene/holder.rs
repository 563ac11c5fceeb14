//! The swab holder: a block on the table with a vertical hole, the swab standing in it tip
//! down, handle up, waiting to be picked up from above.

use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use schemars::JsonSchema;
use serde::Deserialize;

use files::values::Positive;
use files::PoseFile;

use super::shapes::{block_with_hole, place_on_platform, triple};
use super::swab::SwabGeometry;
use crate::geometry::Solid;

/// The `holder` section.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct HolderFile {
    /// `world_from_holder`: the centre of the block's bottom face, z up along the hole.
    pub pose: PoseFile,
    /// Block size `[x, y, z]` (mm); default [40, 40, 80].
    #[serde(default = "default_holder_size")]
    pub size: [Positive; 3],
    /// Half the side of the square hole (mm); default 4. It must leave the swab tip the margin.
    #[serde(default = "default_hole_radius")]
    pub hole_radius: Positive,
    /// Depth of the hole from the top face (mm); the swab's tip end rests on its floor. Default 35.
    #[serde(default = "default_hole_depth")]
    pub hole_depth: Positive,
}

fn default_holder_size() -> [Positive; 3] {
    [Positive(40.0), Positive(40.0), Positive(80.0)]
}
fn default_hole_radius() -> Positive {
    Positive(4.0)
}
fn default_hole_depth() -> Positive {
    Positive(35.0)
}

/// Where the holder is and where the swab stands in it.
#[derive(Debug, Clone, PartialEq)]
pub struct HolderGeometry {
    pub world_from_holder: Isometry3<f64>,
    pub size: [f64; 3],
    pub hole_radius: f64,
    pub hole_depth: f64,
    /// The waiting swab in the holder's frame.
    pub holder_from_swab: Isometry3<f64>,
    /// The waiting swab's frame (origin at its handle end, z toward its tip, i.e. down the hole).
    pub world_from_swab: Isometry3<f64>,
    /// The hole's axis point on the top face.
    pub hole_top: Point3<f64>,
}

/// What is wrong with the swab holder's parameters; [`HolderError::field`] names the field.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum HolderError {
    #[error("{0}")]
    Pose(#[source] files::PoseError),
    #[error("the hole (side {side}) must be narrower than the block")]
    HoleWiderThanBlock { side: f64 },
    #[error("the hole must be shallower than the block ({height} mm)")]
    HoleDeeperThanBlock { height: f64 },
    /// Lifting the swab out needs the swab tip radius plus the margin (`needed`).
    #[error("expected at least the swab tip radius plus the margin, {needed} mm")]
    HoleTooNarrow { needed: f64 },
    #[error("the hole must be shallower than the swab's break point ({break_point} mm from the tip)")]
    HoleBelowBreakPoint { break_point: f64 },
}

impl HolderError {
    /// The offending field (`holder.hole_radius`, ...).
    pub fn field(&self) -> String {
        let name = match self {
            HolderError::Pose(_) => "pose",
            HolderError::HoleWiderThanBlock { .. } | HolderError::HoleTooNarrow { .. } => "hole_radius",
            HolderError::HoleDeeperThanBlock { .. } | HolderError::HoleBelowBreakPoint { .. } => "hole_depth",
        };
        format!("holder.{name}")
    }
}

impl HolderGeometry {
    /// The geometry and its solids (group `holder`); [`HolderError::field`] names the field.
    pub fn build(f: &HolderFile, swab: &SwabGeometry, margin: f64) -> Result<(Self, Vec<Solid>), HolderError> {
        let world_from_holder = f.pose.to_isometry().map_err(HolderError::Pose)?;
        let size = triple(&f.size);
        let (half, depth) = (f.hole_radius.0, f.hole_depth.0);
        if 2.0 * half >= size[0].min(size[1]) {
            return Err(HolderError::HoleWiderThanBlock { side: 2.0 * half });
        }
        if depth >= size[2] {
            return Err(HolderError::HoleDeeperThanBlock { height: size[2] });
        }
        // Lifting the swab out must be possible without touching the hole's walls.
        if half < swab.tip_radius + margin {
            return Err(HolderError::HoleTooNarrow { needed: swab.tip_radius + margin });
        }
        // The handle must stand out of the hole far enough to be gripped above the break point.
        if depth >= swab.break_point {
            return Err(HolderError::HoleBelowBreakPoint { break_point: swab.break_point });
        }
        let floor = size[2] - depth;
        let down = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
        let holder_from_swab = Isometry3::from_parts(Vector3::new(0.0, 0.0, floor + swab.length).into(), down);
        let solids = block_with_hole(size, half, depth)
            .into_iter()
            .map(|(n, p)| place_on_platform(format!("holder/{n}"), "holder", &world_from_holder, p))
            .collect();
        let geometry = Self::at(world_from_holder, size, half, depth, holder_from_swab);
        Ok((geometry, solids))
    }

    /// The derived points of a holder at `world_from_holder` (one formula for loading and moving).
    fn at(
        world_from_holder: Isometry3<f64>,
        size: [f64; 3],
        hole_radius: f64,
        hole_depth: f64,
        holder_from_swab: Isometry3<f64>,
    ) -> Self {
        Self {
            world_from_holder,
            size,
            hole_radius,
            hole_depth,
            holder_from_swab,
            world_from_swab: world_from_holder * holder_from_swab,
            hole_top: world_from_holder * Point3::new(0.0, 0.0, size[2]),
        }
    }

    /// The holder moved by `world_from_old_world` (the platform's pose when `self` is in the
    /// file's layout): its pose is `world_from_old_world · world_from_holder`, its points follow.
    pub fn transformed(&self, world_from_old_world: &Isometry3<f64>) -> Self {
        Self::at(
            world_from_old_world * self.world_from_holder,
            self.size,
            self.hole_radius,
            self.hole_depth,
            self.holder_from_swab,
        )
    }
}
