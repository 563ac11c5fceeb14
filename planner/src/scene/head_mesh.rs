//! A head given as a closed triangle mesh (a scan), and the parametric head triangulated.
//!
//! A scanned head arrives as a closed mesh in the head frame with the parameters of the head
//! file (its pose and anatomy). The loader makes it the solid the mesh encloses, split by
//! region so that the procedure's allowed contacts (the swab tip on a tonsil, on the posterior
//! wall) name the same regions as on the parametric head:
//! - **Labels.** Each triangle takes the region of the parametric solid nearest to its centroid:
//!   the smallest signed distance (negative inside), ties to the region listed first in
//!   [`HEAD_REGIONS`](super::HEAD_REGIONS). Each labelled region becomes one solid
//!   (`head/mesh/<region>`, group `<region>`) of shape
//!   [`Shape::MeshRegion`], and one more solid is its
//!   inside (`head/mesh/inside`, group `head_mesh`), so a body wholly inside collides.
//! - **Error.** The file's `mesh_error_mm` (the scan's or the triangulation's error) grows every
//!   region by that much for every pair but a planned contact, so every such pair keeps the
//!   margin from the mesh plus its error.
//! - **Landmarks.** The parameters place the corridor and the sampling targets; they must fit
//!   the mesh (`check_landmarks`): the corridor keeps the swab tip with the margin and the
//!   error from it, and each sampling target lies within that distance of it.
//!
//! [`HeadModel::triangulate`](super::HeadModel::triangulate) turns the parametric head into such a mesh (for tests and benchmarks, which
//! generate their meshes; none is committed): marching tetrahedra over a grid of the union's
//! signed distance, with its error measured both ways.

use std::collections::HashMap;
use std::io::Write;

use nalgebra::{Isometry3, Point3};
use parry3d::math::Vector;
use parry3d::query::PointQuery;
use parry3d::shape::TriMesh;

use super::mesh::MeshData;
use super::shapes::{place_on_head, Part};
use crate::collision::world::{self, Aabb};
use crate::collision::World;
use crate::geometry::{ClosedMesh, Shape, Solid};

/// Why a head mesh does not fit its head file, or could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HeadMeshError {
    /// A corridor point keeps less than the swab tip with the margin and the mesh's error from
    /// the mesh (or lies inside it).
    #[error(
        "the corridor does not fit the mesh: {depth:.1} mm into the mouth it is {distance:.2} mm from the mesh \
         ({inside}); the swab tip with the margin and the mesh error needs {needed:.2} mm"
    )]
    Corridor { depth: f64, distance: f64, needed: f64, inside: &'static str },
    /// A sampling target is farther from the mesh than the margin and the mesh's error.
    #[error("the {region} target is {distance:.2} mm from the mesh; the parameters and the mesh must agree within {allowed:.2} mm")]
    Target { region: &'static str, distance: f64, allowed: f64 },
    #[error("the mesh could not be queried: {0}")]
    Mesh(String),
    #[error("the grid spacing must be a positive number of mm, at least 0.2")]
    Spacing,
}

/// The parametric head's solids in the head frame, for signed distances to them.
pub(crate) struct Parametric {
    world: World,
    /// Index in [`HEAD_REGIONS`](super::HEAD_REGIONS) of each solid's region.
    region: Vec<usize>,
}

impl Parametric {
    pub(crate) fn new(parts: Vec<(&'static str, &'static str, Part)>) -> Result<Self, HeadMeshError> {
        let at = Isometry3::identity();
        let solids: Vec<Solid> = parts
            .into_iter()
            .map(|(group, name, part)| place_on_head(format!("{group}/{name}"), group, &at, part))
            .collect();
        let region = solids
            .iter()
            .map(|s| super::HEAD_REGIONS.iter().position(|r| *r == s.group).unwrap_or(super::HEAD_REGIONS.len()))
            .collect();
        let world = World::new(&solids).map_err(|e| HeadMeshError::Mesh(e.to_string()))?;
        Ok(Self { world, region })
    }

    /// The union's signed distance at `p` (exact outside; inside, minus the depth in the solid
    /// it is deepest in) and the solid that gives it.
    pub(crate) fn signed_distance(&self, p: Vector) -> (f32, usize) {
        let at = Aabb::of_capsule(p, p, 0.0);
        let mut best = (f32::INFINITY, usize::MAX);
        for i in 0..self.world.len() {
            if at.signed_lower_bound(self.world.aabb(i)) >= best.0 {
                continue;
            }
            if let Some((q, inside)) = self.world.boundary_projection(i, p) {
                let d = (p - q).length();
                let d = if inside { -d } else { d };
                if d < best.0 {
                    best = (d, i);
                }
            }
        }
        best
    }

    /// The region (index in `HEAD_REGIONS`) of the solid nearest to `p`.
    pub(crate) fn region_at(&self, p: Vector) -> usize {
        let (_, i) = self.signed_distance(p);
        self.region.get(i).copied().unwrap_or(0)
    }
}

/// The region (index in [`HEAD_REGIONS`](super::HEAD_REGIONS)) of each triangle: that of the
/// parametric solid nearest to its centroid.
pub(crate) fn label(parametric: &Parametric, mesh: &MeshData) -> Vec<usize> {
    mesh.triangles
        .iter()
        .map(|t| {
            let c = t.iter().map(|&i| mesh.vertices[i as usize].coords).sum::<nalgebra::Vector3<f64>>() / 3.0;
            parametric.region_at(to_vec(&Point3::from(c)))
        })
        .collect()
}

/// The mesh's solids, placed by `world_from_head`: one per labelled region, grown by `error`
/// mm, and its inside (`head/mesh/inside`, group [`HEAD_MESH_GROUP`](super::HEAD_MESH_GROUP)).
pub(crate) fn region_solids(
    mesh: &MeshData,
    labels: &[usize],
    error: f64,
    world_from_head: &Isometry3<f64>,
) -> Vec<Solid> {
    let shared = std::sync::Arc::new(ClosedMesh { vertices: mesh.vertices.clone(), triangles: mesh.triangles.clone() });
    let mut parts: Vec<Vec<u32>> = vec![Vec::new(); super::HEAD_REGIONS.len()];
    for (t, &r) in labels.iter().enumerate() {
        if let Some(p) = parts.get_mut(r) {
            p.push(t as u32);
        }
    }
    let place = |name: String, group: &str, shape: Shape| {
        place_on_head(name, group, world_from_head, (Isometry3::identity(), shape))
    };
    let mut solids: Vec<Solid> = parts
        .into_iter()
        .enumerate()
        .filter(|(_, p)| !p.is_empty())
        .map(|(r, part)| {
            let region = super::HEAD_REGIONS[r];
            place(format!("head/mesh/{region}"), region, Shape::MeshRegion { mesh: shared.clone(), part, grown: error })
        })
        .collect();
    solids.push(place("head/mesh/inside".into(), super::HEAD_MESH_GROUP, Shape::MeshInterior { mesh: shared }));
    solids
}

/// The head-frame landmarks a mesh must fit.
pub(crate) struct LandmarksInHead {
    /// The corridor from the mouth centre (the origin) to the posterior wall target.
    pub target: Point3<f64>,
    /// The sampling targets: region name and point.
    pub targets: Vec<(&'static str, Point3<f64>)>,
}

/// Checks the landmarks against the mesh (head frame, `labels` per triangle): every corridor
/// point from the mouth centre to `clearance + error` short of the posterior wall target lies
/// outside the mesh and at least `clearance + error` from every triangle not labelled
/// posterior wall (the swab tip with the margin, on the mesh grown by its error; the wall is
/// where the corridor ends and the swab presses), sampled every 0.25 mm; every sampling target
/// lies within `clearance + error` of the mesh (the parameters and the scan describe the same
/// head).
pub(crate) fn check_landmarks(
    mesh: &MeshData,
    labels: &[usize],
    landmarks: &LandmarksInHead,
    clearance: f64,
    error: f64,
) -> Result<(), HeadMeshError> {
    let rejected = |e: String| HeadMeshError::Mesh(e);
    let verts: Vec<Vector> = mesh.vertices.iter().map(to_vec).collect();
    let mut whole = TriMesh::new(verts.clone(), mesh.triangles.clone()).map_err(|e| rejected(format!("{e:?}")))?;
    whole.set_flags(parry3d::shape::TriMeshFlags::ORIENTED).map_err(|e| rejected(format!("{e:?}")))?;
    let wall = super::HEAD_REGIONS.iter().position(|r| *r == "posterior_wall");
    let sides: Vec<[u32; 3]> =
        mesh.triangles.iter().zip(labels).filter(|(_, &l)| Some(l) != wall).map(|(t, _)| *t).collect();
    let sides = TriMesh::new(verts, sides).map_err(|e| rejected(format!("{e:?}")))?;
    let length = landmarks.target.coords.norm();
    let dir = landmarks.target.coords / length;
    let needed = clearance + error;
    let end = length - needed;
    let steps = (end / 0.25).ceil().max(1.0) as usize;
    for k in 0..=steps {
        let depth = end * k as f64 / steps as f64;
        let p = to_vec(&Point3::from(dir * depth));
        let inside = whole.contains_local_point(p);
        let distance = f64::from(sides.distance_to_local_point(p, false));
        if inside || distance < needed - 1e-6 {
            let inside = if inside { "inside it" } else { "outside it" };
            return Err(HeadMeshError::Corridor { depth, distance, needed, inside });
        }
    }
    let allowed = clearance + error;
    for &(region, point) in &landmarks.targets {
        let distance = f64::from(whole.distance_to_local_point(to_vec(&point), false));
        if distance > allowed + 1e-6 {
            return Err(HeadMeshError::Target { region, distance, allowed });
        }
    }
    Ok(())
}

/// The parametric head triangulated by [`HeadModel::triangulate`](super::HeadModel::triangulate).
#[derive(Debug, Clone)]
pub struct Triangulated {
    pub mesh: MeshData,
    /// How far the parametric solid reaches beyond the mesh (mm): the largest distance to the
    /// mesh of a point of the parametric surface outside it (grid points within a cell of the
    /// surface, projected onto it), rounded up to 0.01 mm. This is the error a planner must
    /// add to the margin (`head.mesh_error_mm`): every point of the true solid is within it of
    /// the mesh's solid. Measured at samples, not proven between them.
    pub error_mm: f64,
    /// How far the mesh reaches beyond the parametric solid (mm; at vertices and centroids):
    /// room lost, not a risk (thin gaps of air closed by the grid count here).
    pub excess_mm: f64,
    /// Points measured, both ways.
    pub samples: usize,
}

/// Triangulates the union of `parts` (the parametric head's solids, head frame) by marching
/// tetrahedra: a grid of `spacing` mm over the union's box (offset by a fraction of a cell so
/// that no box face lies on a grid plane), each cube split into six tetrahedra along its main
/// diagonal (a triangulation consistent between neighbouring cubes, so the surface is closed),
/// the surface crossing each edge where the signed distance interpolates to zero. Triangles
/// are oriented outward (from the inside corner to the outside one).
pub(crate) fn triangulate_parts(
    parts: Vec<(&'static str, &'static str, Part)>,
    spacing: f64,
) -> Result<Triangulated, HeadMeshError> {
    if !(spacing.is_finite() && spacing >= 0.2) {
        return Err(HeadMeshError::Spacing);
    }
    let parametric = Parametric::new(parts)?;
    let w = &parametric.world;
    let mut bounds = Aabb::EMPTY;
    for i in 0..w.len() {
        bounds = bounds.union(w.aabb(i));
    }
    let h = spacing as f32;
    let origin = bounds.min - Vector::splat(2.0 * h) + Vector::new(0.37, 0.41, 0.29) * h;
    let n = ((bounds.max - origin) / h).ceil() + Vector::splat(3.0);
    let (nx, ny, nz) = (n.x as usize, n.y as usize, n.z as usize);
    let at = |x: usize, y: usize, z: usize| origin + Vector::new(x as f32, y as f32, z as f32) * h;
    let idx = |x: usize, y: usize, z: usize| (z * ny + y) * nx + x;
    let mut f = vec![0f32; nx * ny * nz];
    for z in 0..nz {
        for y in 0..ny {
            for x in 0..nx {
                f[idx(x, y, z)] = parametric.signed_distance(at(x, y, z)).0;
            }
        }
    }
    // Kuhn's six tetrahedra: corner bits (1 = +x, 2 = +y, 4 = +z), each a path 0 → 7.
    const TETS: [[usize; 4]; 6] = [[0, 1, 3, 7], [0, 1, 5, 7], [0, 2, 3, 7], [0, 2, 6, 7], [0, 4, 5, 7], [0, 4, 6, 7]];
    let mut vertices: Vec<Vector> = Vec::new();
    let mut on_edge: HashMap<(usize, usize), u32> = HashMap::new();
    let mut triangles: Vec<[u32; 3]> = Vec::new();
    for z in 0..nz - 1 {
        for y in 0..ny - 1 {
            for x in 0..nx - 1 {
                let corner = |c: usize| (x + (c & 1), y + ((c >> 1) & 1), z + ((c >> 2) & 1));
                let ids: [usize; 8] = std::array::from_fn(|c| {
                    let (a, b, d) = corner(c);
                    idx(a, b, d)
                });
                if ids.iter().all(|&i| f[i] < 0.0) || ids.iter().all(|&i| f[i] >= 0.0) {
                    continue;
                }
                let pos: [Vector; 8] = std::array::from_fn(|c| {
                    let (a, b, d) = corner(c);
                    at(a, b, d)
                });
                for tet in TETS {
                    let (inside, outside): (Vec<usize>, Vec<usize>) = tet.iter().partition(|&&c| f[ids[c]] < 0.0);
                    if inside.is_empty() || outside.is_empty() {
                        continue;
                    }
                    // Where the surface crosses the edge from inside corner i to outside corner o.
                    let crossing = |i: usize, o: usize| {
                        let (fi, fo) = (f[ids[i]], f[ids[o]]);
                        let t = (fi / (fi - fo)).clamp(0.0, 1.0);
                        ((ids[i], ids[o]), pos[i] + (pos[o] - pos[i]) * t)
                    };
                    let mut faces: Vec<[((usize, usize), Vector); 3]> = Vec::new();
                    if inside.len() == 1 || outside.len() == 1 {
                        let (one, others, one_inside) =
                            if inside.len() == 1 { (inside[0], &outside, true) } else { (outside[0], &inside, false) };
                        let e = |k: usize| if one_inside { crossing(one, others[k]) } else { crossing(others[k], one) };
                        faces.push([e(0), e(1), e(2)]);
                    } else {
                        let (a, b, c, d) = (inside[0], inside[1], outside[0], outside[1]);
                        let (ac, ad, bd, bc) = (crossing(a, c), crossing(a, d), crossing(b, d), crossing(b, c));
                        faces.push([ac, ad, bd]);
                        faces.push([ac, bd, bc]);
                    }
                    let centre = |cs: &[usize]| cs.iter().map(|&c| pos[c]).sum::<Vector>() / cs.len() as f32;
                    let outward = centre(&outside) - centre(&inside);
                    for face in faces {
                        let [p, q, r] = face.map(|(_, p)| p);
                        let mut t = face.map(|(key, p)| {
                            let key = (key.0.min(key.1), key.0.max(key.1));
                            *on_edge.entry(key).or_insert_with(|| {
                                vertices.push(p);
                                (vertices.len() - 1) as u32
                            })
                        });
                        if (q - p).cross(r - p).dot(outward) < 0.0 {
                            t.swap(1, 2);
                        }
                        triangles.push(t);
                    }
                }
            }
        }
    }
    let mesh = MeshData {
        vertices: vertices.iter().map(|v| Point3::new(f64::from(v.x), f64::from(v.y), f64::from(v.z))).collect(),
        triangles,
    };
    let (error_mm, excess_mm, samples) = measure_error(
        &parametric,
        &mesh,
        &f,
        |i| {
            let (x, y, z) = (i % nx, (i / nx) % ny, i / (nx * ny));
            at(x, y, z)
        },
        h,
    )?;
    Ok(Triangulated { mesh, error_mm, excess_mm, samples })
}

/// How far the parametric solid reaches beyond `mesh`, and the mesh beyond it (see
/// [`Triangulated`]); `f` holds the signed distance at the grid points `at(i)`.
fn measure_error(
    parametric: &Parametric,
    mesh: &MeshData,
    f: &[f32],
    at: impl Fn(usize) -> Vector,
    h: f32,
) -> Result<(f64, f64, usize), HeadMeshError> {
    let verts: Vec<Vector> = mesh.vertices.iter().map(to_vec).collect();
    let rejected = |e: String| HeadMeshError::Mesh(e);
    let mut tri = TriMesh::new(verts.clone(), mesh.triangles.clone()).map_err(|e| rejected(format!("{e:?}")))?;
    tri.set_flags(parry3d::shape::TriMeshFlags::ORIENTED).map_err(|e| rejected(format!("{e:?}")))?;
    let (mut beyond, mut excess, mut samples) = (0f32, 0f32, 0usize);
    // Points of the parametric surface: grid points within a cell of it, projected onto the
    // nearest solid's boundary, kept where that point is on the union's surface (inside no
    // other solid). Those outside the mesh measure how far the true solid reaches beyond it.
    for (i, &d) in f.iter().enumerate() {
        if d.abs() > h {
            continue;
        }
        let p = at(i);
        let (_, s) = parametric.signed_distance(p);
        let Some((q, _)) = parametric.world.boundary_projection(s, p) else { continue };
        if parametric.signed_distance(q).0 < -1e-3 {
            continue;
        }
        let proj = tri.project_local_point(q, false);
        if !proj.is_inside {
            beyond = beyond.max((q - proj.point).length());
        }
        samples += 1;
    }
    // The mesh outside the parametric solid: its vertices and centroids.
    let centroids =
        mesh.triangles.iter().map(|t| (verts[t[0] as usize] + verts[t[1] as usize] + verts[t[2] as usize]) / 3.0);
    for p in verts.iter().copied().chain(centroids) {
        excess = excess.max(parametric.signed_distance(p).0);
        samples += 1;
    }
    let up = |v: f32| (f64::from(v) * 100.0).ceil() / 100.0;
    Ok((up(beyond), up(excess), samples))
}

fn to_vec(p: &Point3<f64>) -> Vector {
    world::to_vec(&p.coords)
}

/// Writes `mesh` as a Wavefront OBJ (what `head.mesh` reads back).
pub fn write_obj(mesh: &MeshData, mut out: impl Write) -> std::io::Result<()> {
    for v in &mesh.vertices {
        writeln!(out, "v {} {} {}", v.x, v.y, v.z)?;
    }
    for t in &mesh.triangles {
        writeln!(out, "f {} {} {}", t[0] + 1, t[1] + 1, t[2] + 1)?;
    }
    Ok(())
}
