//! The platform's adjustments: the scene's `platform` block (the range of each adjustment,
//! which solids ride with which adjustments, the placement applied), the [`Placement`] type
//! and the composition that poses each platform rig from a placement.
//!
//! Composition (scenes/README.md, `platform`), with the file's `world_from_base`:
//! `world_from_base' = T(x, y, height) · Rz_about(base origin, yaw) · world_from_base · Ry(tilt)`.
//! A solid riding a subset of the adjustments moves by the same formula with the others at
//! zero; the robot's base rides all five.

use std::collections::BTreeMap;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use schemars::JsonSchema;
use serde::Deserialize;

use files::values::Finite;

use crate::geometry::{Adjustment, Rides, RigPoses};

/// Weight of a degree of yaw or tilt against a millimetre of translation in
/// [`Placement::weighted_travel`].
pub const MM_PER_DEG: f64 = 5.0;

/// The scene file's `platform` block.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PlatformFile {
    /// Floor x range `[min, max]` (mm, world x), relative to the file's layout; default [0, 0].
    #[serde(default)]
    pub x: Option<[Finite; 2]>,
    /// Floor y range (mm, world y); default [0, 0].
    #[serde(default)]
    pub y: Option<[Finite; 2]>,
    /// Column height range (mm, world z); default [0, 0].
    #[serde(default)]
    pub height: Option<[Finite; 2]>,
    /// Yaw range (degrees) about the vertical through the base origin; default [0, 0].
    #[serde(default)]
    pub yaw_deg: Option<[Finite; 2]>,
    /// Mount tilt range (degrees) about the base's y axis through the base origin; default [0, 0].
    #[serde(default)]
    pub tilt_deg: Option<[Finite; 2]>,
    /// Which solids ride the platform, with which adjustments: an obstacle's name or a
    /// furniture key (`holder`, `tube` with its rack, `table`, `discard_bin`) to a list of
    /// `x`, `y`, `height`, `yaw`, `tilt`. Furniture not named stays in the room; obstacles not
    /// named are fixed.
    #[serde(default)]
    pub rides: BTreeMap<String, Vec<AdjustmentName>>,
    /// The placement chosen (by `swabplan place`), applied when the scene is loaded.
    #[serde(default)]
    pub applied: Option<AppliedFile>,
}

/// An adjustment's name in `rides`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum AdjustmentName {
    X,
    Y,
    Height,
    Yaw,
    Tilt,
}

impl From<AdjustmentName> for Adjustment {
    fn from(a: AdjustmentName) -> Self {
        match a {
            AdjustmentName::X => Adjustment::X,
            AdjustmentName::Y => Adjustment::Y,
            AdjustmentName::Height => Adjustment::Height,
            AdjustmentName::Yaw => Adjustment::Yaw,
            AdjustmentName::Tilt => Adjustment::Tilt,
        }
    }
}

/// `platform.applied`: a placement (mm, degrees), each within its range.
#[derive(Debug, Clone, Default, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AppliedFile {
    #[serde(default)]
    pub x: Option<Finite>,
    #[serde(default)]
    pub y: Option<Finite>,
    #[serde(default)]
    pub height: Option<Finite>,
    #[serde(default)]
    pub yaw_deg: Option<Finite>,
    #[serde(default)]
    pub tilt_deg: Option<Finite>,
}

/// Where the platform's adjustments are, relative to the file's layout: mm and radians.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Placement {
    pub x: f64,
    pub y: f64,
    pub height: f64,
    pub yaw: f64,
    pub tilt: f64,
}

impl Placement {
    /// The file's layout.
    pub const NOMINAL: Placement = Placement { x: 0.0, y: 0.0, height: 0.0, yaw: 0.0, tilt: 0.0 };

    /// The value of one adjustment (mm or rad).
    pub fn get(&self, a: Adjustment) -> f64 {
        match a {
            Adjustment::X => self.x,
            Adjustment::Y => self.y,
            Adjustment::Height => self.height,
            Adjustment::Yaw => self.yaw,
            Adjustment::Tilt => self.tilt,
        }
    }

    pub fn set(&mut self, a: Adjustment, v: f64) {
        match a {
            Adjustment::X => self.x = v,
            Adjustment::Y => self.y = v,
            Adjustment::Height => self.height = v,
            Adjustment::Yaw => self.yaw = v,
            Adjustment::Tilt => self.tilt = v,
        }
    }

    /// The value as written in files and outputs: mm, or degrees for yaw and tilt.
    pub fn get_in_file_units(&self, a: Adjustment) -> f64 {
        a.to_file_units(self.get(a))
    }

    /// The travel from the file's layout, an L1 sum: |x| + |y| + |height| + 5 mm/deg ·
    /// (|yaw| + |tilt|) (mm).
    pub fn weighted_travel(&self) -> f64 {
        self.x.abs()
            + self.y.abs()
            + self.height.abs()
            + MM_PER_DEG * (self.yaw.abs().to_degrees() + self.tilt.abs().to_degrees())
    }

    pub fn is_finite(&self) -> bool {
        Adjustment::ALL.iter().all(|a| self.get(*a).is_finite())
    }

    /// `world_from_rig` of the platform rig riding `rides`: the composition
    /// `T(x, y, height) · Rz_about(o, yaw) · world_from_base · Ry(tilt) · world_from_base⁻¹`,
    /// `o` the base origin, `world_from_base` the file's (the layout's), each adjustment not in
    /// `rides` at zero. Factors at zero are left out, so the nominal placement is exactly the
    /// identity.
    pub fn world_from_rig(&self, rides: Rides, world_from_base: &Isometry3<f64>) -> Isometry3<f64> {
        let v = |a: Adjustment| if rides.contains(a) { self.get(a) } else { 0.0 };
        let mut pose = Isometry3::identity();
        let tilt = v(Adjustment::Tilt);
        if tilt != 0.0 {
            let ry = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), tilt);
            pose = world_from_base * Isometry3::from_parts(Translation3::identity(), ry) * world_from_base.inverse();
        }
        let yaw = v(Adjustment::Yaw);
        if yaw != 0.0 {
            let o = world_from_base.translation.vector;
            let rz = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw);
            let about =
                Translation3::from(o) * Isometry3::from_parts(Translation3::identity(), rz) * Translation3::from(-o);
            pose = about * pose;
        }
        let t = Vector3::new(v(Adjustment::X), v(Adjustment::Y), v(Adjustment::Height));
        if t != Vector3::zeros() {
            pose = Translation3::from(t) * pose;
        }
        pose
    }

    /// The rig poses of this placement (every platform rig posed by [`Placement::world_from_rig`]),
    /// the head at `world_from_head`.
    pub fn rig_poses(&self, world_from_base: &Isometry3<f64>, world_from_head: Isometry3<f64>) -> RigPoses {
        let mut rigs = RigPoses::with_head(world_from_head);
        for r in Rides::sets() {
            rigs.set_platform(r, self.world_from_rig(r, world_from_base));
        }
        rigs
    }
}

/// The loaded `platform` block.
#[derive(Debug, Clone, PartialEq)]
pub struct Platform {
    /// Whether the scene has a `platform` block (without one nothing may be adjusted).
    pub declared: bool,
    /// `[min, max]` of each adjustment, in [`Adjustment::ALL`]'s order (mm, rad); each contains 0.
    pub ranges: [[f64; 2]; 5],
    /// What the furniture rides (the whole platform without a `platform` block).
    pub furniture: FurnitureRides,
    /// The placement the file applies (`platform.applied`; nominal without one).
    pub applied: Placement,
}

impl Default for Platform {
    fn default() -> Self {
        Self {
            declared: false,
            ranges: [[0.0; 2]; 5],
            furniture: FurnitureRides::default(),
            applied: Placement::NOMINAL,
        }
    }
}

impl Platform {
    pub fn range(&self, a: Adjustment) -> [f64; 2] {
        self.ranges[a as usize]
    }
}

/// What each piece of the tray rides.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FurnitureRides {
    pub holder: Rides,
    /// The tube and its rack.
    pub tube: Rides,
    pub table: Rides,
    pub discard_bin: Rides,
}

impl Default for FurnitureRides {
    fn default() -> Self {
        Self { holder: Rides::ALL, tube: Rides::ALL, table: Rides::ALL, discard_bin: Rides::ALL }
    }
}

/// The furniture keys `rides` accepts.
pub const FURNITURE_KEYS: [&str; 4] = ["holder", "tube", "table", "discard_bin"];

/// What is wrong with the `platform` block; [`PlatformError::field`] names the field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlatformError {
    #[error("expected [min, max] with min ≤ max, got [{min}, {max}]")]
    RangeReversed { adjustment: Adjustment, min: f64, max: f64 },
    #[error("expected a range containing 0 (the file's layout)")]
    RangeWithoutZero { adjustment: Adjustment },
    #[error("no solid `{name}`: expected a furniture key ({}) or an obstacle's name ({obstacles})", FURNITURE_KEYS.join(", "))]
    UnknownRider { name: String, obstacles: String },
    /// `min`, `max` in the file's units (mm or degrees).
    #[error("expected a value within the range [{min}, {max}]")]
    AppliedOutOfRange { adjustment: Adjustment, min: f64, max: f64 },
}

impl PlatformError {
    /// The offending field (`platform.x`, `platform.rides.shelf`, `platform.applied.yaw_deg`...).
    pub fn field(&self) -> String {
        match self {
            PlatformError::RangeReversed { adjustment, .. } | PlatformError::RangeWithoutZero { adjustment } => {
                format!("platform.{}", file_key(*adjustment))
            }
            PlatformError::UnknownRider { name, .. } => format!("platform.rides.{name}"),
            PlatformError::AppliedOutOfRange { adjustment, .. } => {
                format!("platform.applied.{}", file_key(*adjustment))
            }
        }
    }
}

/// A checked `platform` block and what its obstacles ride. `obstacles` are the scene's
/// obstacle names.
pub fn build_platform(
    f: &PlatformFile,
    obstacles: &[&str],
) -> Result<(Platform, BTreeMap<String, Rides>), PlatformError> {
    let mut ranges = [[0.0; 2]; 5];
    let fields = [&f.x, &f.y, &f.height, &f.yaw_deg, &f.tilt_deg];
    for (a, field) in Adjustment::ALL.iter().zip(fields) {
        let Some([lo, hi]) = field else { continue };
        if lo.0 > hi.0 {
            return Err(PlatformError::RangeReversed { adjustment: *a, min: lo.0, max: hi.0 });
        }
        if !(lo.0 <= 0.0 && 0.0 <= hi.0) {
            return Err(PlatformError::RangeWithoutZero { adjustment: *a });
        }
        ranges[*a as usize] = [a.from_file_units(lo.0), a.from_file_units(hi.0)];
    }
    let mut furniture =
        FurnitureRides { holder: Rides::NONE, tube: Rides::NONE, table: Rides::NONE, discard_bin: Rides::NONE };
    let mut riding_obstacles = BTreeMap::new();
    for (name, list) in &f.rides {
        let rides = Rides::of(&list.iter().map(|a| Adjustment::from(*a)).collect::<Vec<_>>());
        match name.as_str() {
            "holder" => furniture.holder = rides,
            "tube" => furniture.tube = rides,
            "table" => furniture.table = rides,
            "discard_bin" => furniture.discard_bin = rides,
            n if obstacles.contains(&n) => {
                riding_obstacles.insert(n.to_string(), rides);
            }
            n => {
                return Err(PlatformError::UnknownRider {
                    name: n.to_string(),
                    obstacles: if obstacles.is_empty() {
                        "none in this scene".to_string()
                    } else {
                        obstacles.join(", ")
                    },
                })
            }
        }
    }
    let mut applied = Placement::NOMINAL;
    if let Some(a) = &f.applied {
        let values = [&a.x, &a.y, &a.height, &a.yaw_deg, &a.tilt_deg];
        for (adj, v) in Adjustment::ALL.iter().zip(values) {
            let Some(v) = v else { continue };
            let [lo, hi] = ranges[*adj as usize];
            let value = adj.from_file_units(v.0);
            // A recorded value may sit on its limit up to the printing's rounding.
            let slack = 1e-9 * (1.0 + lo.abs().max(hi.abs()));
            if value < lo - slack || value > hi + slack {
                let (min, max) = (adj.to_file_units(lo), adj.to_file_units(hi));
                return Err(PlatformError::AppliedOutOfRange { adjustment: *adj, min, max });
            }
            applied.set(*adj, value.clamp(lo, hi));
        }
    }
    Ok((Platform { declared: true, ranges, furniture, applied }, riding_obstacles))
}

/// An adjustment's key in the `platform` block (`yaw_deg` for yaw).
pub fn file_key(a: Adjustment) -> &'static str {
    match a {
        Adjustment::X => "x",
        Adjustment::Y => "y",
        Adjustment::Height => "height",
        Adjustment::Yaw => "yaw_deg",
        Adjustment::Tilt => "tilt_deg",
    }
}
