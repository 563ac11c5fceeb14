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

/// One solid of the scene. `group` names the obstacle or head region it belongs to (several
/// solids may form one region, such as the face around the mouth opening); `name` is unique.
#[derive(Debug, Clone, PartialEq)]
pub struct Solid {
    pub name: String,
    pub group: String,
    pub world_from_shape: Isometry3<f64>,
    pub shape: Shape,
}
