//! Scene solids, the robot body and the swab as Foxglove scene entities, all in the `world`
//! frame (so they need no transform lookup to be drawn).
//!
//! - static: one entity per solid group (`scene/<group>`: a head region, `holder`, `tube`,
//!   `rack`, `table`, `discard_bin` or an obstacle), coloured by group, so that a panel can
//!   toggle a region;
//! - `robot`: the collision envelope's capsule chains as thick lines (the backbone, the tool),
//!   which is what the planner checks, not a cosmetic model, at a few points a frame;
//! - `swab` (whole, or the handle once broken) and `swab_piece` (what broke off).

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3 as NVector3};
use planner::collision::{BodyCapsule, PartId};
use planner::geometry::{Shape, Solid};
use planner::scene::{Region, SwabGeometry, HEAD_MESH_GROUP, HEAD_REGIONS};

use super::messages::{
    round_geometry, Color, CubePrimitive, CylinderPrimitive, LinePrimitive, Pose, SceneEntity, SceneEntityDeletion,
    SpherePrimitive, Time, TriangleListPrimitive, Vector3, M_PER_MM,
};
use super::swab_timeline::SwabPhase;
use super::transforms::WORLD;
use super::McapError;

pub const ROBOT_ID: &str = "robot";
pub const SWAB_ID: &str = "swab";
pub const SWAB_PIECE_ID: &str = "swab_piece";

/// The id of a static group's entity.
pub fn static_id(group: &str) -> String {
    format!("scene/{group}")
}

/// The colour a solid group is drawn in: tissue tones for the head (the sampling targets
/// brighter, the face see-through so the mouth stays visible), plain ones for the rest.
pub fn group_color(group: &str) -> Color {
    if let Some(region) = Region::parse(group) {
        return match region {
            Region::TonsilLeft | Region::TonsilRight => Color::rgba(0.95, 0.75, 0.20, 1.0),
            Region::PosteriorWall => Color::rgba(0.98, 0.85, 0.30, 1.0),
        };
    }
    match group {
        "lip_upper" | "lip_lower" => Color::rgba(0.80, 0.33, 0.38, 1.0),
        "teeth_upper" | "teeth_lower" => Color::rgba(0.96, 0.95, 0.88, 1.0),
        "tongue" => Color::rgba(0.88, 0.42, 0.48, 1.0),
        "hard_palate" => Color::rgba(0.93, 0.68, 0.68, 1.0),
        "soft_palate" => Color::rgba(0.90, 0.58, 0.60, 1.0),
        "uvula" => Color::rgba(0.85, 0.45, 0.50, 1.0),
        "cheek_left" | "cheek_right" => Color::rgba(0.93, 0.74, 0.64, 0.5),
        "palatoglossal_arch_left" | "palatoglossal_arch_right" => Color::rgba(0.82, 0.48, 0.50, 1.0),
        "face" | HEAD_MESH_GROUP => Color::rgba(0.96, 0.80, 0.69, 0.3),
        "holder" => Color::rgba(0.20, 0.45, 0.85, 1.0),
        "tube" => Color::rgba(0.80, 0.90, 1.00, 0.45),
        "rack" => Color::rgba(0.50, 0.50, 0.55, 1.0),
        "table" => Color::rgba(0.55, 0.45, 0.35, 1.0),
        "discard_bin" => Color::rgba(0.30, 0.30, 0.30, 1.0),
        _ => Color::rgba(0.60, 0.60, 0.60, 0.6),
    }
}

fn part_color(part: PartId) -> Color {
    match part {
        PartId::Section(_) => Color::rgba(0.75, 0.78, 0.82, 1.0),
        PartId::Connector(_) => Color::rgba(0.35, 0.38, 0.42, 1.0),
        PartId::Tool => Color::rgba(1.00, 0.55, 0.10, 1.0),
        PartId::SwabShaft => SHAFT_COLOR,
        PartId::SwabTip => TIP_COLOR,
    }
}

const SHAFT_COLOR: Color = Color::rgba(0.95, 0.95, 0.90, 1.0);
const TIP_COLOR: Color = Color::rgba(0.55, 0.75, 1.00, 1.0);

/// The static scene: one entity per solid group, in the order the groups first appear.
pub fn static_entities(solids: &[Solid], time: Time) -> Result<Vec<SceneEntity>, McapError> {
    let mut out: Vec<SceneEntity> = Vec::new();
    for solid in solids {
        let id = static_id(&solid.group);
        let index = match out.iter().position(|e| e.id == id) {
            Some(i) => i,
            None => {
                let kind = if HEAD_REGIONS.contains(&solid.group.as_str()) || solid.group == HEAD_MESH_GROUP {
                    "head_region"
                } else {
                    "obstacle"
                };
                let e =
                    SceneEntity::new(time, WORLD, &id).with_metadata("group", &solid.group).with_metadata("kind", kind);
                out.push(e);
                out.len() - 1
            }
        };
        add_solid(&mut out[index], solid)?;
    }
    Ok(out)
}

/// Appends the primitives of one solid.
fn add_solid(e: &mut SceneEntity, solid: &Solid) -> Result<(), McapError> {
    let color = group_color(&solid.group);
    let w = &solid.world_from_shape;
    let pose = Pose::from_mm(w);
    match &solid.shape {
        Shape::Cuboid { half_extents } => {
            e.cubes.push(CubePrimitive { pose, size: Vector3::from_mm(&(half_extents * 2.0)), color })
        }
        Shape::Ball { radius } => e.spheres.push(sphere(pose, *radius, color)),
        Shape::Cylinder { radius, half_height } => {
            e.cylinders.push(cylinder(pose, *radius, 2.0 * half_height, color));
        }
        Shape::Capsule { radius, half_length } => {
            let a = w * Point3::new(0.0, 0.0, -half_length);
            let b = w * Point3::new(0.0, 0.0, *half_length);
            add_capsule(e, &a, &b, *radius, color);
        }
        Shape::ConvexHull { points } => {
            // Display only: parry's hull in f32 is far finer than a pixel at these sizes.
            let pts: Vec<parry3d::math::Vector3> =
                points.iter().map(|p| parry3d::math::Vector3::new(p.x as f32, p.y as f32, p.z as f32)).collect();
            let (vertices, faces) = parry3d::transformation::try_convex_hull(&pts).map_err(|err| {
                McapError::BadSolid { name: solid.name.clone(), what: format!("no convex hull of its points: {err:?}") }
            })?;
            let points = vertices
                .iter()
                .map(|v| Vector3::new(f64::from(v.x) * M_PER_MM, f64::from(v.y) * M_PER_MM, f64::from(v.z) * M_PER_MM))
                .collect();
            e.triangles.push(triangles(pose, points, faces.iter().flatten().copied().collect(), color));
        }
        Shape::TriMesh { vertices, triangles: faces } => {
            let points = vertices.iter().map(Vector3::point_from_mm).collect();
            e.triangles.push(triangles(pose, points, faces.iter().flatten().copied().collect(), color));
        }
        Shape::MeshRegion { mesh, part, .. } => {
            // The region's own triangles over its own vertices (a scan's vertex list is shared
            // by every region: each region writing all of it would repeat it per region).
            let mut index = std::collections::HashMap::new();
            let mut points = Vec::new();
            let mut indices = Vec::with_capacity(3 * part.len());
            for t in part.iter().filter_map(|&t| mesh.triangles.get(t as usize)) {
                for &v in t {
                    let i = *index.entry(v).or_insert_with(|| {
                        points.push(Vector3::point_from_mm(&mesh.vertices[v as usize]));
                        points.len() as u32 - 1
                    });
                    indices.push(i);
                }
            }
            e.triangles.push(triangles(pose, points, indices, color));
        }
        // The inside of a mesh split into regions: the regions draw its surface.
        Shape::MeshInterior { .. } => {}
    }
    Ok(())
}

fn triangles(pose: Pose, points: Vec<Vector3>, indices: Vec<u32>, color: Color) -> TriangleListPrimitive {
    TriangleListPrimitive { pose, points, color, colors: Vec::new(), indices }
}

/// A sphere of `radius` mm.
fn sphere(pose: Pose, radius: f64, color: Color) -> SpherePrimitive {
    let d = 2.0 * radius * M_PER_MM;
    SpherePrimitive { pose, size: Vector3::new(d, d, d), color }
}

/// A cylinder along the pose's z, `radius` and `length` in mm.
fn cylinder(pose: Pose, radius: f64, length: f64, color: Color) -> CylinderPrimitive {
    let d = 2.0 * radius * M_PER_MM;
    CylinderPrimitive { pose, size: Vector3::new(d, d, length * M_PER_MM), bottom_scale: 1.0, top_scale: 1.0, color }
}

/// The rotation taking z onto `d` (identity for a zero `d`).
fn z_onto(d: &NVector3<f64>) -> UnitQuaternion<f64> {
    if d.norm() < 1e-12 {
        return UnitQuaternion::identity();
    }
    UnitQuaternion::rotation_between(&NVector3::z(), d)
        // Only `d` opposite z has no unique rotation: turn half about x.
        .unwrap_or_else(|| UnitQuaternion::from_axis_angle(&NVector3::x_axis(), std::f64::consts::PI))
}

/// A capsule from `a` to `b` (world, mm): a cylinder and a sphere at each end.
fn add_capsule(e: &mut SceneEntity, a: &Point3<f64>, b: &Point3<f64>, radius: f64, color: Color) {
    add_cylinder_between(e, a, b, radius, color);
    for p in [a, b] {
        add_ball(e, p, radius, color);
    }
}

fn add_cylinder_between(e: &mut SceneEntity, a: &Point3<f64>, b: &Point3<f64>, radius: f64, color: Color) {
    let d = b - a;
    if d.norm() > 0.0 {
        let centre = Isometry3::from_parts(Translation3::from(nalgebra::center(a, b).coords), z_onto(&d));
        e.cylinders.push(cylinder(Pose::from_mm(&centre), radius, d.norm(), color));
    }
}

fn add_ball(e: &mut SceneEntity, p: &Point3<f64>, radius: f64, color: Color) {
    e.spheres.push(sphere(Pose::from_mm(&Isometry3::translation(p.x, p.y, p.z)), radius, color));
}

/// How a run of capsules is drawn as one thick line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Strip {
    /// The sections' sheets and the connectors: the backbone.
    Body,
    Tool,
    Swab(PartId),
}

/// Foxglove's `LinePrimitive.type` of a strip and of a list of separate segments.
const LINE_STRIP: u8 = 0;
const LINE_LIST: u8 = 2;

/// How much thicker the connectors are drawn than the body, so that the sections' ends show.
const CONNECTOR_WIDENING: f64 = 1.15;

fn thick_line(kind: u8, points: &[Point3<f64>], radius: f64, color: Color) -> LinePrimitive {
    LinePrimitive {
        kind,
        pose: Pose::from_mm(&Isometry3::identity()),
        thickness: round_geometry(2.0 * radius * M_PER_MM),
        scale_invariant: false,
        points: points.iter().map(Vector3::point_from_mm).collect(),
        color,
        colors: Vec::new(),
        indices: Vec::new(),
    }
}

/// The robot body from its envelope capsules (world frame, mm), drawn cheaply: one thick line
/// along each chain of capsules of one kind (the backbone through every section and connector,
/// the tool), as thick as the chain's largest capsule, so the drawing is the envelope the
/// planner checks up to the rounded caps; the connectors again over it, a little thicker and
/// darker. About 40 points a frame instead of 75 spheres and cylinders.
pub fn robot_entity(capsules: &[BodyCapsule], time: Time) -> SceneEntity {
    let mut e = SceneEntity::new(time, WORLD, ROBOT_ID);
    let mut strips: Vec<(Strip, f64, Vec<Point3<f64>>)> = Vec::new();
    for c in capsules {
        let kind = match c.part {
            PartId::Section(_) | PartId::Connector(_) => Strip::Body,
            PartId::Tool => Strip::Tool,
            part => Strip::Swab(part),
        };
        match strips.last_mut() {
            Some((k, r, points)) if *k == kind && points.last().is_some_and(|p| (p - c.a).norm() < 1e-9) => {
                *r = r.max(c.radius);
                points.push(c.b);
            }
            _ => strips.push((kind, c.radius, vec![c.a, c.b])),
        }
    }
    for (kind, radius, points) in &strips {
        let color = match kind {
            Strip::Body => part_color(PartId::Section(1)),
            Strip::Tool => part_color(PartId::Tool),
            Strip::Swab(part) => part_color(*part),
        };
        e.lines.push(thick_line(LINE_STRIP, points, *radius, color));
    }
    let connectors: Vec<&BodyCapsule> = capsules.iter().filter(|c| matches!(c.part, PartId::Connector(_))).collect();
    if let Some(radius) = connectors.iter().map(|c| c.radius).reduce(f64::max) {
        let points: Vec<Point3<f64>> = connectors.iter().flat_map(|c| [c.a, c.b]).collect();
        let color = part_color(PartId::Connector(1));
        e.lines.push(thick_line(LINE_LIST, &points, radius * CONNECTOR_WIDENING, color));
    }
    e
}

/// Which part of the swab to draw, as a range of its frame's z (mm).
#[derive(Debug, Clone, Copy)]
enum SwabPart {
    Whole,
    /// From the handle end to the break point.
    Handle,
    /// From the break point to the tip end.
    Piece,
}

/// Cylinders of a swab part posed at `world_from_swab`.
fn swab_part(e: &mut SceneEntity, swab: &SwabGeometry, world_from_swab: &Isometry3<f64>, part: SwabPart) {
    let (l, tip_start, brk) = (swab.length, swab.length - swab.tip_length, swab.length - swab.break_point);
    let (z0, z1) = match part {
        SwabPart::Whole => (0.0, l),
        SwabPart::Handle => (0.0, brk),
        SwabPart::Piece => (brk, l),
    };
    let pieces =
        [(z0, z1.min(tip_start), swab.shaft_radius, SHAFT_COLOR), (z0.max(tip_start), z1, swab.tip_radius, TIP_COLOR)];
    for (a, b, r, color) in pieces {
        if b > a {
            let pose = world_from_swab * Isometry3::translation(0.0, 0.0, 0.5 * (a + b));
            e.cylinders.push(cylinder(Pose::from_mm(&pose), r, b - a, color));
        }
    }
}

/// The swab's entities (and deletions) at one row: `held` is where the swab frame is if it is
/// on the tool at this row, `in_holder` where it waits.
pub fn swab_entities(
    swab: &SwabGeometry,
    phase: &SwabPhase,
    held: &Isometry3<f64>,
    in_holder: &Isometry3<f64>,
    hide_released: bool,
    time: Time,
) -> (Vec<SceneEntity>, Vec<SceneEntityDeletion>) {
    let mut entities = Vec::new();
    let mut deletions = Vec::new();
    let broken = phase.broken();
    let main_part = if broken.is_some() { SwabPart::Handle } else { SwabPart::Whole };
    let (label, pose) = match phase {
        SwabPhase::InHolder => ("in_holder", Some(in_holder)),
        SwabPhase::Held { .. } => ("held", Some(held)),
        SwabPhase::Released { world_from_swab, .. } => ("released", (!hide_released).then_some(world_from_swab)),
    };
    match pose {
        Some(pose) => {
            let mut e = SceneEntity::new(time, WORLD, SWAB_ID).with_metadata("phase", label);
            swab_part(&mut e, swab, pose, main_part);
            entities.push(e);
        }
        None => deletions.push(SceneEntityDeletion::matching_id(time, SWAB_ID)),
    }
    if let Some(at) = broken {
        let mut e = SceneEntity::new(time, WORLD, SWAB_PIECE_ID).with_metadata("phase", "broken_off");
        swab_part(&mut e, swab, at, SwabPart::Piece);
        entities.push(e);
    }
    (entities, deletions)
}
