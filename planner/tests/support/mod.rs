//! Shared helpers of the scene tests: shipped scene paths and exact point-to-solid distances.
#![allow(dead_code)]

use std::path::PathBuf;

use nalgebra::{Point3, Vector3};
use planner::geometry::{Shape, Solid};

pub fn scenes_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenes")
}

pub fn clinic_path() -> PathBuf {
    scenes_dir().join("clinic.yaml")
}

/// Every shipped scene file: scenes/*.yaml and scenes/variants/*.yaml.
pub fn shipped_scenes() -> Vec<PathBuf> {
    let mut out = Vec::new();
    for dir in [scenes_dir(), scenes_dir().join("variants")] {
        for e in std::fs::read_dir(&dir).expect("scenes folder") {
            let p = e.expect("entry").path();
            if p.extension().is_some_and(|x| x == "yaml") {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// Distance from `p` (world) to the solid, 0 inside. Triangle meshes are not handled (the head
/// and fixtures have none).
pub fn distance(solid: &Solid, p: &Point3<f64>) -> f64 {
    let q = solid.world_from_shape.inverse_transform_point(p);
    match &solid.shape {
        Shape::Cuboid { half_extents } => {
            let d = q.coords.abs() - half_extents;
            d.map(|c| c.max(0.0)).norm()
        }
        Shape::Ball { radius } => (q.coords.norm() - radius).max(0.0),
        Shape::Capsule { radius, half_length } => {
            let z = q.z.clamp(-half_length, *half_length);
            ((q.coords - Vector3::new(0.0, 0.0, z)).norm() - radius).max(0.0)
        }
        Shape::Cylinder { radius, half_height } => {
            let radial = (q.x.hypot(q.y) - radius).max(0.0);
            let axial = (q.z.abs() - half_height).max(0.0);
            radial.hypot(axial)
        }
        Shape::ConvexHull { points } => {
            use parry3d::query::PointQuery;
            let pts: Vec<parry3d::math::Vector> =
                points.iter().map(|v| parry3d::math::Vector::new(v.x as f32, v.y as f32, v.z as f32)).collect();
            let hull = parry3d::shape::ConvexPolyhedron::from_convex_hull(&pts).expect("solid hull");
            let pt = parry3d::math::Vector::new(q.x as f32, q.y as f32, q.z as f32);
            f64::from(hull.distance_to_point(&parry3d::math::Pose::IDENTITY, pt, true))
        }
        Shape::TriMesh { .. } | Shape::MeshRegion { .. } | Shape::MeshInterior { .. } => {
            panic!("no meshes expected here")
        }
    }
}

pub fn contains(solid: &Solid, p: &Point3<f64>) -> bool {
    distance(solid, p) <= 0.0
}

/// The nearest solid and its distance, over `solids`.
pub fn nearest<'a>(solids: impl IntoIterator<Item = &'a Solid>, p: &Point3<f64>) -> (f64, Option<&'a Solid>) {
    solids.into_iter().fold((f64::INFINITY, None), |(best, bs), s| {
        let d = distance(s, p);
        if d < best {
            (d, Some(s))
        } else {
            (best, bs)
        }
    })
}
