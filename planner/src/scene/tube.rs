//! The transport tube standing in its rack. The tube's wall is a ring of convex pieces (a hollow
//! tube is not convex) and its bottom a disk; the rack is a block with a hole around the tube.
//!
//! Fit rule: with the swab's break point levered against the rim, the tip end is `break_point`
//! below the rim; it must stay at least `bottom_clearance` above the tube's inner bottom:
//! `break_point + bottom_clearance ≤ height − bottom_thickness`.

use std::f64::consts::PI;

use nalgebra::{Isometry3, Point3, Unit, Vector3};
use schemars::JsonSchema;
use serde::Deserialize;

use files::values::{NonNegative, Positive};
use files::PoseFile;

use super::shapes::{block_with_hole, cylinder_z, hull, place_on_platform, triple};
use super::swab::SwabGeometry;
use crate::geometry::Solid;

/// Pieces of the tube's wall. The inner face of each piece is a chord of the inner circle, so
/// the modelled bore is the inner radius times cos(π/N) (0.13 mm less for N = 16, r = 7 mm);
/// the outer faces touch a circle of the outer radius / cos(π/N), so the model never
/// under-states the tube's outside.
pub const TUBE_WALL_PIECES: usize = 16;

/// The `tube` section. Defaults: a standard 16 × 100 mm tube (domain.md: a 10 mL tube of
/// 80 mm is too short for an 80 mm tip-to-break length) with 25 mm of medium (about 3 mL).
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TubeFile {
    /// `world_from_tube`: the centre of the tube's bottom, z along its axis toward the rim. A
    /// tilted pose tilts tube and rack together.
    pub pose: PoseFile,
    #[serde(default = "d_inner")]
    pub inner_radius: Positive,
    #[serde(default = "d_outer")]
    pub outer_radius: Positive,
    #[serde(default = "d_height")]
    pub height: Positive,
    #[serde(default = "d_bottom")]
    pub bottom_thickness: Positive,
    /// Height of the transport medium above the inner bottom (mm); liquid, not an obstacle.
    #[serde(default = "d_medium")]
    pub medium_height: NonNegative,
    /// Least gap between the swab's tip end and the inner bottom when the break point is at
    /// the rim (mm).
    #[serde(default = "d_clearance")]
    pub bottom_clearance: NonNegative,
    #[serde(default)]
    pub rack: RackFile,
}

fn d_inner() -> Positive {
    Positive(7.0)
}
fn d_outer() -> Positive {
    Positive(8.0)
}
fn d_height() -> Positive {
    Positive(100.0)
}
fn d_bottom() -> Positive {
    Positive(1.0)
}
fn d_medium() -> NonNegative {
    NonNegative(25.0)
}
fn d_clearance() -> NonNegative {
    NonNegative(5.0)
}

/// The rack the tube stands in: a block whose bottom face is level with the tube's bottom,
/// with a hole `clearance` wider than the tube.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct RackFile {
    /// Block size `[x, y, z]` (mm); its height must leave the top of the tube free.
    pub size: [Positive; 3],
    pub clearance: NonNegative,
}

impl Default for RackFile {
    fn default() -> Self {
        Self { size: [Positive(60.0), Positive(60.0), Positive(50.0)], clearance: NonNegative(0.5) }
    }
}

/// The tube as later steps use it (world frame).
#[derive(Debug, Clone, PartialEq)]
pub struct TubeGeometry {
    pub world_from_tube: Isometry3<f64>,
    pub inner_radius: f64,
    /// The bore as modelled: `inner_radius · cos(π / TUBE_WALL_PIECES)`.
    pub modelled_inner_radius: f64,
    pub outer_radius: f64,
    pub height: f64,
    pub bottom_thickness: f64,
    /// Rim to inner bottom (mm).
    pub inner_depth: f64,
    pub medium_height: f64,
    pub bottom_clearance: f64,
    /// Centre of the rim opening.
    pub rim_centre: Point3<f64>,
    /// Unit axis from the bottom toward the rim.
    pub axis: Unit<Vector3<f64>>,
    pub inner_bottom_centre: Point3<f64>,
    pub medium_surface_centre: Point3<f64>,
    pub rack_size: [f64; 3],
}

/// What is wrong with the tube's or its rack's parameters; [`TubeError::field`] names the field.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum TubeError {
    #[error("{0}")]
    Pose(#[source] files::PoseError),
    #[error("expected less than the outer radius {outer} mm")]
    InnerRadius { outer: f64 },
    #[error("expected less than the height {height} mm")]
    BottomThickness { height: f64 },
    #[error("expected at most the inner depth {inner_depth} mm")]
    MediumHeight { inner_depth: f64 },
    #[error(
        "the swab's tip-to-break length {break_point} mm plus the bottom clearance {bottom_clearance} mm does not fit \
         the tube's inner depth {inner_depth} mm"
    )]
    TooShallow { break_point: f64, bottom_clearance: f64, inner_depth: f64 },
    /// The polygonal bore (`modelled` mm) is narrower than the swab tip with the margin.
    #[error("the bore {modelled:.2} mm (as modelled) must take the swab tip radius plus the margin, {needed} mm")]
    BoreTooNarrow { modelled: f64, needed: f64 },
    #[error("the rack must be lower than the tube ({height} mm)")]
    RackTooHigh { height: f64 },
    #[error("the rack must be wider than its hole ({hole:.1} mm)")]
    RackTooNarrow { hole: f64 },
}

impl TubeError {
    /// The offending field (`tube.inner_radius`, ...).
    pub fn field(&self) -> String {
        let name = match self {
            TubeError::Pose(_) => "pose",
            TubeError::InnerRadius { .. } | TubeError::BoreTooNarrow { .. } => "inner_radius",
            TubeError::BottomThickness { .. } => "bottom_thickness",
            TubeError::MediumHeight { .. } => "medium_height",
            TubeError::TooShallow { .. } => "height",
            TubeError::RackTooHigh { .. } | TubeError::RackTooNarrow { .. } => "rack.size",
        };
        format!("tube.{name}")
    }
}

impl TubeGeometry {
    /// The geometry and its solids (groups `tube` and `rack`).
    /// The geometry and its solids; [`TubeError::field`] names the field.
    pub fn build(f: &TubeFile, swab: &SwabGeometry, margin: f64) -> Result<(Self, Vec<Solid>), TubeError> {
        let world_from_tube = f.pose.to_isometry().map_err(TubeError::Pose)?;
        let (ri, ro, h, b) = (f.inner_radius.0, f.outer_radius.0, f.height.0, f.bottom_thickness.0);
        if ri >= ro {
            return Err(TubeError::InnerRadius { outer: ro });
        }
        if b >= h {
            return Err(TubeError::BottomThickness { height: h });
        }
        let inner_depth = h - b;
        if f.medium_height.0 > inner_depth {
            return Err(TubeError::MediumHeight { inner_depth });
        }
        if swab.break_point + f.bottom_clearance.0 > inner_depth {
            return Err(TubeError::TooShallow {
                break_point: swab.break_point,
                bottom_clearance: f.bottom_clearance.0,
                inner_depth,
            });
        }
        let cos = (PI / TUBE_WALL_PIECES as f64).cos();
        let modelled = ri * cos;
        if swab.tip_radius + margin > modelled {
            return Err(TubeError::BoreTooNarrow { modelled, needed: swab.tip_radius + margin });
        }
        let rack = triple(&f.rack.size);
        let hole = ro / cos + f.rack.clearance.0;
        if rack[2] >= h {
            return Err(TubeError::RackTooHigh { height: h });
        }
        if 2.0 * hole >= rack[0].min(rack[1]) {
            return Err(TubeError::RackTooNarrow { hole: 2.0 * hole });
        }

        let mut solids = Vec::new();
        let ro_out = ro / cos;
        for k in 0..TUBE_WALL_PIECES {
            let (a0, a1) =
                (2.0 * PI * k as f64 / TUBE_WALL_PIECES as f64, 2.0 * PI * (k + 1) as f64 / TUBE_WALL_PIECES as f64);
            let mut pts = Vec::with_capacity(8);
            for z in [b, h] {
                for (r, a) in [(ri, a0), (ri, a1), (ro_out, a0), (ro_out, a1)] {
                    pts.push([r * a.cos(), r * a.sin(), z]);
                }
            }
            solids.push(place_on_platform(format!("tube/wall_{k:02}"), "tube", &world_from_tube, hull(&pts)));
        }
        solids.push(place_on_platform("tube/bottom", "tube", &world_from_tube, cylinder_z(ro, 0.0, b)));
        for (n, p) in block_with_hole(rack, hole, rack[2]) {
            solids.push(place_on_platform(format!("rack/{n}"), "rack", &world_from_tube, p));
        }

        let geometry = Self {
            world_from_tube,
            inner_radius: ri,
            modelled_inner_radius: modelled,
            outer_radius: ro,
            height: h,
            bottom_thickness: b,
            inner_depth,
            medium_height: f.medium_height.0,
            bottom_clearance: f.bottom_clearance.0,
            rim_centre: Point3::origin(),
            axis: Vector3::z_axis(),
            inner_bottom_centre: Point3::origin(),
            medium_surface_centre: Point3::origin(),
            rack_size: rack,
        }
        .placed(world_from_tube);
        Ok((geometry, solids))
    }

    /// This tube with its pose set to `world_from_tube` and its points recomputed from it.
    fn placed(mut self, world_from_tube: Isometry3<f64>) -> Self {
        let at = |z: f64| world_from_tube * Point3::new(0.0, 0.0, z);
        self.world_from_tube = world_from_tube;
        self.rim_centre = at(self.height);
        self.axis = Unit::new_normalize(world_from_tube.rotation * Vector3::z());
        self.inner_bottom_centre = at(self.bottom_thickness);
        self.medium_surface_centre = at(self.bottom_thickness + self.medium_height);
        self
    }

    /// The tube (and its rack) moved by `world_from_old_world` (the platform's pose when `self`
    /// is in the file's layout).
    pub fn transformed(&self, world_from_old_world: &Isometry3<f64>) -> Self {
        self.clone().placed(world_from_old_world * self.world_from_tube)
    }
}
