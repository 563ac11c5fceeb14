//! Obstacle shapes as written in a scene, and the small builders every part of the scene uses
//! to make [`Solid`]s: boxes by their corners, hulls, capsules between two points and blocks
//! with a hole (made of convex pieces, since every solid must be convex or a closed mesh).

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use schemars::JsonSchema;
use serde::Deserialize;

use files::values::{Positive, Vec3};
use files::PoseFile;

use super::mesh::{MeshDefect, MeshFile};
use crate::geometry::{Rig, Shape, Solid};

/// One named obstacle: a shape at a pose in the world.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ObstacleFile {
    /// Unique among all the scene's solids; also the obstacle's group.
    pub name: String,
    /// `world_from_shape` (mm, degrees); the shape is centred on this frame's origin.
    #[serde(default)]
    pub pose: PoseFile,
    pub shape: ShapeFile,
}

/// An obstacle's shape, written as a one-key mapping such as `{ box: { size: [1, 2, 3] } }`:
/// exactly one of the fields below. (A struct of options rather than an enum: serde_yaml reads
/// enums from YAML tags only, and a plain mapping is what people write.)
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ShapeFile {
    /// A box centred on the frame.
    #[serde(default, rename = "box")]
    pub box_: Option<BoxFile>,
    #[serde(default)]
    pub sphere: Option<SphereFile>,
    /// A cylinder along z centred on the frame.
    #[serde(default)]
    pub cylinder: Option<CylinderFile>,
    /// A capsule along z centred on the frame.
    #[serde(default)]
    pub capsule: Option<CapsuleFile>,
    /// The convex hull of `points` or of a mesh file's vertices: at least 4 points not in a plane.
    #[serde(default)]
    pub convex_mesh: Option<ConvexMeshFile>,
    /// A closed triangle mesh (OBJ or STL), treated as the solid it encloses.
    #[serde(default)]
    pub mesh: Option<TriMeshFile>,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct BoxFile {
    /// `[x, y, z]` (mm).
    pub size: [Positive; 3],
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SphereFile {
    pub radius: Positive,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CylinderFile {
    pub radius: Positive,
    /// Full length along z (mm).
    pub height: Positive,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CapsuleFile {
    pub radius: Positive,
    /// Between the centres of the end caps, along z (mm).
    pub length: Positive,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ConvexMeshFile {
    #[serde(default)]
    pub points: Option<Vec<Vec3>>,
    #[serde(default)]
    pub file: Option<MeshFile>,
}

#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TriMeshFile {
    pub file: MeshFile,
}

/// What is wrong with an obstacle's shape; [`ShapeError::field`] says at which sub-field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ShapeError {
    #[error("expected exactly one of box, sphere, cylinder, capsule, convex_mesh or mesh")]
    NotExactlyOne,
    #[error("give exactly one of `points` or `file`")]
    HullSource,
    /// The hull's points (`from` is `points` or `file`) span no volume.
    #[error("{source}")]
    Hull {
        from: &'static str,
        #[source]
        source: HullError,
    },
    #[error("{0}")]
    OpenMesh(#[source] MeshDefect),
}

impl ShapeError {
    /// The offending field, relative to `shape` (empty for `shape` itself).
    pub fn field(&self) -> String {
        match self {
            ShapeError::NotExactlyOne => String::new(),
            ShapeError::HullSource => "convex_mesh".into(),
            ShapeError::Hull { from, .. } => format!("convex_mesh.{from}"),
            ShapeError::OpenMesh(_) => "mesh.file".into(),
        }
    }
}

impl ShapeFile {
    /// The shape, or what is wrong with it and at which sub-field ([`ShapeError::field`]).
    pub fn to_shape(&self) -> Result<Shape, ShapeError> {
        let given = [
            self.box_.is_some(),
            self.sphere.is_some(),
            self.cylinder.is_some(),
            self.capsule.is_some(),
            self.convex_mesh.is_some(),
            self.mesh.is_some(),
        ];
        if given.iter().filter(|&&g| g).count() != 1 {
            return Err(ShapeError::NotExactlyOne);
        }
        if let Some(b) = &self.box_ {
            let s = &b.size;
            return Ok(Shape::Cuboid { half_extents: Vector3::new(s[0].0, s[1].0, s[2].0) * 0.5 });
        }
        if let Some(b) = &self.sphere {
            return Ok(Shape::Ball { radius: b.radius.0 });
        }
        if let Some(c) = &self.cylinder {
            return Ok(Shape::Cylinder { radius: c.radius.0, half_height: 0.5 * c.height.0 });
        }
        if let Some(c) = &self.capsule {
            return Ok(Shape::Capsule { radius: c.radius.0, half_length: 0.5 * c.length.0 });
        }
        if let Some(c) = &self.convex_mesh {
            let (pts, from) = match (&c.points, &c.file) {
                (Some(p), None) => (p.iter().map(|v| Point3::from(v.to_vector())).collect::<Vec<_>>(), "points"),
                (None, Some(f)) => (f.mesh.vertices.clone(), "file"),
                _ => return Err(ShapeError::HullSource),
            };
            check_solid_hull(&pts).map_err(|source| ShapeError::Hull { from, source })?;
            return Ok(Shape::ConvexHull { points: pts });
        }
        // Exactly one was given and it was none of the above.
        let Some(m) = &self.mesh else { return Err(ShapeError::NotExactlyOne) };
        m.file.mesh.check_closed().map_err(ShapeError::OpenMesh)?;
        Ok(Shape::TriMesh { vertices: m.file.mesh.vertices.clone(), triangles: m.file.mesh.triangles.clone() })
    }
}

/// Why a set of points has no solid convex hull.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum HullError {
    #[error("expected at least 4 points for a convex solid, got {got}")]
    TooFewPoints { got: usize },
    #[error("the points all coincide")]
    Coincident,
    #[error("the points all lie on one line")]
    Collinear,
    #[error("the points all lie in one plane; a convex solid needs volume")]
    Coplanar,
}

/// `Ok` when the points span a volume: at least 4 points, not all on one plane (relative to
/// their extent), so that their hull is a solid and not a flat or degenerate shape.
pub fn check_solid_hull(points: &[Point3<f64>]) -> Result<(), HullError> {
    let too_few = HullError::TooFewPoints { got: points.len() };
    if points.len() < 4 {
        return Err(too_few);
    }
    let a = points[0];
    let extent = points.iter().map(|p| (p - a).norm()).fold(0.0, f64::max);
    let tol = 1e-6 * extent.max(1e-9);
    let Some(b) = points.iter().copied().max_by(|p, q| (p - a).norm().total_cmp(&(q - a).norm())) else {
        return Err(too_few);
    };
    let ab = b - a;
    if ab.norm() <= tol {
        return Err(HullError::Coincident);
    }
    let far_from_line = |p: &Point3<f64>| ab.cross(&(p - a)).norm() / ab.norm();
    let Some(c) = points.iter().copied().max_by(|p, q| far_from_line(p).total_cmp(&far_from_line(q))) else {
        return Err(too_few);
    };
    if far_from_line(&c) <= tol {
        return Err(HullError::Collinear);
    }
    let n = ab.cross(&(c - a)).normalize();
    if points.iter().all(|p| n.dot(&(p - a)).abs() <= tol) {
        return Err(HullError::Coplanar);
    }
    Ok(())
}

/// A shape with its pose in some local frame, before that frame is placed in the world.
pub(crate) type Part = (Isometry3<f64>, Shape);

/// An axis-aligned box from its two opposite corners (in any order).
pub(crate) fn aabb(a: [f64; 3], b: [f64; 3]) -> Part {
    let lo = Vector3::new(a[0].min(b[0]), a[1].min(b[1]), a[2].min(b[2]));
    let hi = Vector3::new(a[0].max(b[0]), a[1].max(b[1]), a[2].max(b[2]));
    (
        Isometry3::translation(0.5 * (lo.x + hi.x), 0.5 * (lo.y + hi.y), 0.5 * (lo.z + hi.z)),
        Shape::Cuboid { half_extents: (hi - lo) * 0.5 },
    )
}

/// The convex hull of points given in the local frame.
pub(crate) fn hull(points: &[[f64; 3]]) -> Part {
    (
        Isometry3::identity(),
        Shape::ConvexHull { points: points.iter().map(|p| Point3::new(p[0], p[1], p[2])).collect() },
    )
}

/// A capsule whose axis segment runs from `a` to `b`.
pub(crate) fn capsule(a: [f64; 3], b: [f64; 3], radius: f64) -> Part {
    let (a, b) = (Vector3::from(a), Vector3::from(b));
    let d = b - a;
    let rotation = UnitQuaternion::rotation_between(&Vector3::z(), &d)
        .unwrap_or_else(|| UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI));
    let pose = Isometry3::from_parts(Translation3::from(0.5 * (a + b)), rotation);
    (pose, Shape::Capsule { radius, half_length: 0.5 * d.norm() })
}

/// A cylinder along local z from `z0` to `z1`, on the z axis.
pub(crate) fn cylinder_z(radius: f64, z0: f64, z1: f64) -> Part {
    (Isometry3::translation(0.0, 0.0, 0.5 * (z0 + z1)), Shape::Cylinder { radius, half_height: 0.5 * (z1 - z0).abs() })
}

/// Places a part in the world as a named solid.
/// A part of a platform object placed by the object's pose in the file's layout (the platform
/// frame, which is the world frame while the platform is at the identity).
pub(crate) fn place_on_platform(
    name: impl Into<String>,
    group: &str,
    platform_from_frame: &Isometry3<f64>,
    part: Part,
) -> Solid {
    Solid::on_rig(name, group, Rig::PLATFORM, &Isometry3::identity(), platform_from_frame * part.0, part.1)
}

/// A part of the head, given in the head frame, placed by `world_from_head`.
pub(crate) fn place_on_head(
    name: impl Into<String>,
    group: &str,
    world_from_head: &Isometry3<f64>,
    part: Part,
) -> Solid {
    Solid::on_rig(name, group, Rig::Head, world_from_head, part.0, part.1)
}

/// A block standing on its frame's origin (bottom face centred there, z up) of `size`, with a
/// vertical square hole of half-side `hole_half` and depth `hole_depth` from the top, on the
/// frame's z axis: four walls around the hole and a floor under it, all boxes.
pub(crate) fn block_with_hole(size: [f64; 3], hole_half: f64, hole_depth: f64) -> Vec<(&'static str, Part)> {
    let [hx, hy, h] = [0.5 * size[0], 0.5 * size[1], size[2]];
    let floor = h - hole_depth;
    let mut out = vec![
        ("wall_x_pos", aabb([hole_half, -hy, floor], [hx, hy, h])),
        ("wall_x_neg", aabb([-hx, -hy, floor], [-hole_half, hy, h])),
        ("wall_y_pos", aabb([-hole_half, hole_half, floor], [hole_half, hy, h])),
        ("wall_y_neg", aabb([-hole_half, -hy, floor], [hole_half, -hole_half, h])),
    ];
    if floor > 0.0 {
        out.push(("floor", aabb([-hx, -hy, 0.0], [hx, hy, floor])));
    }
    out
}

/// Reads a checked triple.
pub(crate) fn triple(v: &[Positive; 3]) -> [f64; 3] {
    [v[0].0, v[1].0, v[2].0]
}
