//! Scene geometry as the scene loader produces it and the collision model consumes it: named
//! solids in the world frame, described with nalgebra types (parry's glam types stay inside the
//! collision module).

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
}

/// The movable group a solid belongs to. Each rig has a frame; its solids are fixed in that
/// frame, and re-posing the rig (`world_from_rig`) moves them all without rebuilding anything.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Rig {
    /// Fixed in the world (the scene's `obstacles`); its frame is the world frame.
    Room,
    /// The robot's mobile platform and its tray: the robot base, the swab holder, the tube and
    /// rack, the table and the discard bin. Its frame is the scene file's layout: the identity
    /// pose puts everything where the file writes it.
    Platform,
    /// The patient's head: its regions or mesh. Its frame is the head frame, its pose the
    /// absolute `world_from_head`.
    Head,
}

impl Rig {
    pub const ALL: [Rig; 3] = [Rig::Room, Rig::Platform, Rig::Head];

    /// Index in [`Rig::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }
}

impl std::fmt::Display for Rig {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Rig::Room => "room",
            Rig::Platform => "platform",
            Rig::Head => "head",
        })
    }
}

/// Where the movable rigs are: `world_from_platform` (identity = the scene file's layout) and
/// the absolute `world_from_head`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigPoses {
    pub world_from_platform: Isometry3<f64>,
    pub world_from_head: Isometry3<f64>,
}

impl Default for RigPoses {
    fn default() -> Self {
        Self { world_from_platform: Isometry3::identity(), world_from_head: Isometry3::identity() }
    }
}

impl RigPoses {
    /// A 64-bit FNV-1a hash of the poses' exact bits (stable across runs and platforms): a key
    /// that tells re-posed worlds apart.
    pub fn fingerprint(&self) -> u64 {
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for iso in [&self.world_from_platform, &self.world_from_head] {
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
            Rig::Platform => self.world_from_platform,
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
