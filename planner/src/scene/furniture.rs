//! The table the holder and rack stand on, and the discard bin the broken handle is dropped in.

use nalgebra::{Isometry3, Point3};
use schemars::JsonSchema;
use serde::Deserialize;

use files::values::Positive;
use files::{PoseError, PoseFile};

use super::shapes::{aabb, place_on_platform, triple};
use crate::geometry::Solid;

/// The `table` section: a slab (legs are left out; nothing reaches under the table).
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TableFile {
    /// `world_from_table`: the centre of the top face, z up.
    pub pose: PoseFile,
    /// `[length, width, thickness]` (mm); default [800, 600, 30].
    #[serde(default = "d_table")]
    pub size: [Positive; 3],
}

fn d_table() -> [Positive; 3] {
    [Positive(800.0), Positive(600.0), Positive(30.0)]
}

#[derive(Debug, Clone, PartialEq)]
pub struct TableGeometry {
    pub world_from_table: Isometry3<f64>,
    pub size: [f64; 3],
}

impl TableGeometry {
    /// The table and its slab; the only error is its pose (field `table.pose`).
    pub fn build(f: &TableFile) -> Result<(Self, Vec<Solid>), PoseError> {
        let w = f.pose.to_isometry()?;
        let s = triple(&f.size);
        let slab = aabb([-0.5 * s[0], -0.5 * s[1], -s[2]], [0.5 * s[0], 0.5 * s[1], 0.0]);
        Ok((Self { world_from_table: w, size: s }, vec![place_on_platform("table", "table", &w, slab)]))
    }

    /// The table moved by `world_from_old_world` (the platform's pose when `self` is in the
    /// file's layout).
    pub fn transformed(&self, world_from_old_world: &Isometry3<f64>) -> Self {
        Self { world_from_table: world_from_old_world * self.world_from_table, size: self.size }
    }
}

/// The `discard_bin` section: an open box.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DiscardBinFile {
    /// `world_from_bin`: the centre of the bin's bottom, z up.
    pub pose: PoseFile,
    /// Outer size `[x, y, z]` (mm); default [100, 100, 80].
    #[serde(default = "d_bin")]
    pub size: [Positive; 3],
    /// Wall and bottom thickness (mm); default 3.
    #[serde(default = "d_wall")]
    pub wall: Positive,
}

fn d_bin() -> [Positive; 3] {
    [Positive(100.0), Positive(100.0), Positive(80.0)]
}
fn d_wall() -> Positive {
    Positive(3.0)
}

#[derive(Debug, Clone, PartialEq)]
pub struct DiscardBinGeometry {
    pub world_from_bin: Isometry3<f64>,
    pub size: [f64; 3],
    pub wall: f64,
    /// Centre of the open top, where a released handle should be dropped from above.
    pub opening_centre: Point3<f64>,
}

/// What is wrong with the discard bin's parameters; [`DiscardBinError::field`] names the field.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum DiscardBinError {
    #[error("{0}")]
    Pose(#[source] PoseError),
    #[error("the walls leave no room inside the bin")]
    Walls,
}

impl DiscardBinError {
    /// The offending field (`discard_bin.pose` or `discard_bin.wall`).
    pub fn field(&self) -> String {
        match self {
            DiscardBinError::Pose(_) => "discard_bin.pose",
            DiscardBinError::Walls => "discard_bin.wall",
        }
        .to_string()
    }
}

impl DiscardBinGeometry {
    /// The bin and its walls; [`DiscardBinError::field`] names the field.
    pub fn build(f: &DiscardBinFile) -> Result<(Self, Vec<Solid>), DiscardBinError> {
        let w = f.pose.to_isometry().map_err(DiscardBinError::Pose)?;
        let s = triple(&f.size);
        let t = f.wall.0;
        if 2.0 * t >= s[0].min(s[1]) || t >= s[2] {
            return Err(DiscardBinError::Walls);
        }
        let (hx, hy, h) = (0.5 * s[0], 0.5 * s[1], s[2]);
        let parts = [
            ("bottom", aabb([-hx, -hy, 0.0], [hx, hy, t])),
            ("wall_x_pos", aabb([hx - t, -hy, 0.0], [hx, hy, h])),
            ("wall_x_neg", aabb([-hx, -hy, 0.0], [-hx + t, hy, h])),
            ("wall_y_pos", aabb([-hx, hy - t, 0.0], [hx, hy, h])),
            ("wall_y_neg", aabb([-hx, -hy, 0.0], [hx, -hy + t, h])),
        ];
        let solids = parts
            .into_iter()
            .map(|(n, p)| place_on_platform(format!("discard_bin/{n}"), "discard_bin", &w, p))
            .collect();
        Ok((Self::at(w, s, t), solids))
    }

    fn at(world_from_bin: Isometry3<f64>, size: [f64; 3], wall: f64) -> Self {
        Self { world_from_bin, size, wall, opening_centre: world_from_bin * Point3::new(0.0, 0.0, size[2]) }
    }

    /// The bin moved by `world_from_old_world` (the platform's pose when `self` is in the
    /// file's layout).
    pub fn transformed(&self, world_from_old_world: &Isometry3<f64>) -> Self {
        Self::at(world_from_old_world * self.world_from_bin, self.size, self.wall)
    }
}
