//! Scene geometry as the scene loader produces it and the collision model consumes it: named
//! solids in the world frame, described with nalgebra types (parry's glam types stay inside the
//! collision module).

use std::sync::Arc;

use nalgebra::{Isometry3, Point3, Vector3};

/// A solid shape in its own frame. Every shape is a solid: a body wholly inside it collides.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// Axis-aligned box centred on the origin.
    Cuboid {
        half_extents: Vector3<f64>,
    },
    Ball {
        radius: f64,
    },
    /// Cylinder along z, centred on the origin.
    Cylinder {
        radius: f64,
        half_height: f64,
    },
    /// Capsule along z, centred on the origin: segment from −half_length to +half_length.
    Capsule {
        radius: f64,
        half_length: f64,
    },
    /// Convex hull of the points.
    ConvexHull {
        points: Vec<Point3<f64>>,
    },
    /// A closed triangle mesh, treated as the solid it encloses.
    TriMesh {
        vertices: Vec<Point3<f64>>,
        triangles: Vec<[u32; 3]>,
    },
    /// One labelled region of the solid a closed triangle mesh encloses (a scanned head split by
    /// region): the triangles `part` (indices into `mesh.triangles`) of the shared `mesh`. Its
    /// distance is that to its own triangles less `grown` mm (the mesh's error: the region
    /// counts as grown by it, except for an allowed contact). A body whose segment reaches its
    /// triangles has entered the solid by a depth the surface does not tell, and counts as in
    /// as deep as anything can be. The inside is [`Shape::MeshInterior`]'s.
    MeshRegion {
        mesh: Arc<ClosedMesh>,
        part: Vec<u32>,
        grown: f64,
    },
    /// The inside of a closed mesh split into [`Shape::MeshRegion`]s: a body whose segment
    /// starts inside collides with it (as deep as anything can be); it has no surface of its
    /// own, so any other body is infinitely far from it (its regions measure the surface).
    MeshInterior {
        mesh: Arc<ClosedMesh>,
    },
}

/// A closed, consistently oriented triangle mesh shared by the [`Shape::MeshRegion`]s that
/// split it.
#[derive(Debug, Clone, PartialEq)]
pub struct ClosedMesh {
    pub vertices: Vec<Point3<f64>>,
    pub triangles: Vec<[u32; 3]>,
}

/// One of the platform's five adjustments (scenes/README.md, `platform`): floor `x`, `y`
/// (world axes), column `height` (world z), `yaw` about the vertical through the base origin,
/// mount `tilt` about the base's y axis through the base origin.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Adjustment {
    X,
    Y,
    Height,
    Yaw,
    Tilt,
}

impl Adjustment {
    pub const ALL: [Adjustment; 5] =
        [Adjustment::X, Adjustment::Y, Adjustment::Height, Adjustment::Yaw, Adjustment::Tilt];

    /// The name in scene files (`x`, `y`, `height`, `yaw`, `tilt`).
    pub fn name(self) -> &'static str {
        match self {
            Adjustment::X => "x",
            Adjustment::Y => "y",
            Adjustment::Height => "height",
            Adjustment::Yaw => "yaw",
            Adjustment::Tilt => "tilt",
        }
    }

    /// Whether the adjustment is a rotation: degrees in files, radians inside.
    pub fn is_angle(self) -> bool {
        matches!(self, Adjustment::Yaw | Adjustment::Tilt)
    }

    /// The unit of its values in files and outputs: `deg` or `mm`.
    pub fn file_unit(self) -> &'static str {
        if self.is_angle() {
            "deg"
        } else {
            "mm"
        }
    }

    /// A value in the file's unit (mm or degrees) as used inside (mm or radians).
    pub fn from_file_units(self, v: f64) -> f64 {
        if self.is_angle() {
            v.to_radians()
        } else {
            v
        }
    }

    /// A value used inside (mm or radians) in the file's unit (mm or degrees).
    pub fn to_file_units(self, v: f64) -> f64 {
        if self.is_angle() {
            v.to_degrees()
        } else {
            v
        }
    }

    fn bit(self) -> u8 {
        1 << (self as u8)
    }
}

/// Which of the platform's adjustments a solid rides with: a set of [`Adjustment`]s.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub struct Rides(u8);

impl Rides {
    /// Rides nothing: fixed in the room.
    pub const NONE: Rides = Rides(0);
    /// All five: the robot's base (and, without a `platform` block, everything on the platform).
    pub const ALL: Rides = Rides(0b1_1111);
    /// Number of distinct sets (the index range of [`Rides::index`]).
    pub const COUNT: usize = 32;

    pub fn of(adjustments: &[Adjustment]) -> Self {
        Rides(adjustments.iter().fold(0, |b, a| b | a.bit()))
    }

    pub fn contains(self, a: Adjustment) -> bool {
        self.0 & a.bit() != 0
    }

    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// 0..[`Rides::COUNT`].
    pub fn index(self) -> usize {
        usize::from(self.0)
    }

    fn from_index(i: usize) -> Self {
        Rides((i & 0b1_1111) as u8)
    }

    /// Every non-empty set, in index order.
    pub fn sets() -> impl Iterator<Item = Rides> {
        (1..Self::COUNT).map(Self::from_index)
    }

    /// The adjustments in the set, in [`Adjustment::ALL`]'s order.
    pub fn adjustments(self) -> impl Iterator<Item = Adjustment> {
        Adjustment::ALL.into_iter().filter(move |a| self.contains(*a))
    }
}

impl std::fmt::Display for Rides {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let names: Vec<&str> = self.adjustments().map(Adjustment::name).collect();
        write!(f, "[{}]", names.join(", "))
    }
}

/// The movable group a solid belongs to. Each rig has a frame; its solids are fixed in that
/// frame, and re-posing the rig (`world_from_rig`) moves them all without rebuilding anything.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Rig {
    /// Fixed in the world (the scene's `obstacles` that ride nothing); its frame is the world
    /// frame.
    Room,
    /// Riding the robot's mobile platform with the adjustments of the set (never empty): the
    /// robot base rides all five; the tray (holder, tube and rack, table, discard bin) all five
    /// unless the scene's `platform.rides` says otherwise; a riding obstacle what it says. Its
    /// frame is the scene file's layout: the identity pose puts everything where the file
    /// writes it.
    Platform(Rides),
    /// The patient's head: its regions or mesh. Its frame is the head frame, its pose the
    /// absolute `world_from_head`.
    Head,
}

impl Rig {
    /// The whole platform (the rig of the robot's base).
    pub const PLATFORM: Rig = Rig::Platform(Rides::ALL);

    /// The rig of a solid riding `rides`: the room when it rides nothing.
    pub fn riding(rides: Rides) -> Rig {
        if rides.is_empty() {
            Rig::Room
        } else {
            Rig::Platform(rides)
        }
    }
}

impl std::fmt::Display for Rig {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Rig::Room => f.write_str("room"),
            Rig::Platform(Rides::ALL) => f.write_str("platform"),
            Rig::Platform(r) => write!(f, "platform {r}"),
            Rig::Head => f.write_str("head"),
        }
    }
}

/// Where the movable rigs are: one `world_from_rig` per platform rig (each set of
/// adjustments; identity = the scene file's layout) and the absolute `world_from_head`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigPoses {
    /// Indexed by [`Rides::index`]; entry 0 (riding nothing) stays the identity.
    platform: [Isometry3<f64>; Rides::COUNT],
    pub world_from_head: Isometry3<f64>,
}

impl Default for RigPoses {
    fn default() -> Self {
        Self { platform: [Isometry3::identity(); Rides::COUNT], world_from_head: Isometry3::identity() }
    }
}

impl RigPoses {
    /// The platform in the file's layout and the head at `world_from_head`.
    pub fn with_head(world_from_head: Isometry3<f64>) -> Self {
        Self { world_from_head, ..Self::default() }
    }

    /// `world_from_platform` of the whole platform (the rig the robot's base rides).
    pub fn world_from_platform(&self) -> &Isometry3<f64> {
        &self.platform[Rides::ALL.index()]
    }

    /// `world_from_rig` of the platform rig riding `rides` (the identity for none).
    pub fn platform(&self, rides: Rides) -> Isometry3<f64> {
        self.platform[rides.index()]
    }

    /// Moves the platform rig riding `rides` (not the empty set, which is the room).
    pub fn set_platform(&mut self, rides: Rides, world_from_rig: Isometry3<f64>) {
        if !rides.is_empty() {
            self.platform[rides.index()] = world_from_rig;
        }
    }

    /// Every platform rig with its set (the empty set excluded).
    pub fn platform_rigs(&self) -> impl Iterator<Item = (Rides, &Isometry3<f64>)> {
        self.platform.iter().enumerate().skip(1).map(|(i, p)| (Rides::from_index(i), p))
    }

    /// Whether every pose is finite.
    pub fn is_finite(&self) -> bool {
        self.platform.iter().chain([&self.world_from_head]).all(|iso| {
            iso.translation.vector.iter().all(|v| v.is_finite()) && iso.rotation.coords.iter().all(|v| v.is_finite())
        })
    }

    /// A 64-bit FNV-1a hash of the poses' exact bits (stable across runs and platforms): a key
    /// that tells re-posed worlds apart.
    pub fn fingerprint(&self) -> u64 {
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for iso in self.platform.iter().chain([&self.world_from_head]) {
            for v in iso.translation.vector.iter().chain(iso.rotation.coords.iter()) {
                for b in v.to_bits().to_le_bytes() {
                    h ^= u64::from(b);
                    h = h.wrapping_mul(0x0000_0100_0000_01b3);
                }
            }
        }
        h
    }

    /// `world_from_rig` of `rig` (the identity for the room).
    pub fn get(&self, rig: Rig) -> Isometry3<f64> {
        match rig {
            Rig::Room => Isometry3::identity(),
            Rig::Platform(r) => self.platform(r),
            Rig::Head => self.world_from_head,
        }
    }
}

/// One solid of the scene. `group` names the obstacle or head region it belongs to (several
/// solids may form one region, such as the face around the mouth opening); `name` is unique.
/// `world_from_shape` is always `world_from_rig · rig_from_shape`, computed in that order.
#[derive(Debug, Clone, PartialEq)]
pub struct Solid {
    pub name: String,
    pub group: String,
    pub rig: Rig,
    /// The shape in its rig's frame.
    pub rig_from_shape: Isometry3<f64>,
    pub world_from_shape: Isometry3<f64>,
    pub shape: Shape,
}

impl Solid {
    /// A solid fixed in the room (its rig frame is the world frame).
    pub fn fixed(
        name: impl Into<String>,
        group: impl Into<String>,
        world_from_shape: Isometry3<f64>,
        shape: Shape,
    ) -> Self {
        Self {
            name: name.into(),
            group: group.into(),
            rig: Rig::Room,
            rig_from_shape: world_from_shape,
            world_from_shape,
            shape,
        }
    }

    /// A solid of `rig`, placed by the rig's pose.
    pub fn on_rig(
        name: impl Into<String>,
        group: impl Into<String>,
        rig: Rig,
        world_from_rig: &Isometry3<f64>,
        rig_from_shape: Isometry3<f64>,
        shape: Shape,
    ) -> Self {
        let world_from_shape = world_from_rig * rig_from_shape;
        Self { name: name.into(), group: group.into(), rig, rig_from_shape, world_from_shape, shape }
    }

    /// This solid with its rig at `world_from_rig`.
    pub fn posed(&self, world_from_rig: &Isometry3<f64>) -> Self {
        Self { world_from_shape: world_from_rig * self.rig_from_shape, ..self.clone() }
    }
}
