//! The obstacle set: scene solids converted to parry3d shapes (f32), with their bounding boxes.
//!
//! This is the only place scene geometry meets parry. Every solid is solid: a convex solid's
//! signed distance to a robot capsule is negative when they overlap (EPA penetration depth); a
//! closed triangle mesh, hollow in parry, gets a containment test so that a capsule wholly
//! inside it collides.
//!
//! Robot parts arrive as capsules `(segment, radius)`; each distance is computed between the
//! segment and the obstacle's *core* (a ball's centre, a capsule's segment, the polytope or
//! cylinder itself), minus the radii. For convex shapes this is exact, penetration included,
//! because a capsule is its segment swept by a ball (signed distance of `A ⊕ B(r)` to `O` is
//! that of `A` minus `r`).

use std::collections::HashMap;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

use nalgebra::Isometry3;
use parry3d::math::{Pose, Vector};
use parry3d::query::details::{
    contact_support_map_support_map, distance_segment_segment, distance_support_map_support_map,
};
use parry3d::query::PointQuery;
use parry3d::shape::{ConvexPolyhedron, Cuboid, Cylinder, Segment, Shape as _, TriMesh, TriMeshFlags};

use crate::geometry::{Rides, Rig, RigPoses, Shape, Solid};

use super::segment_triangle::segment_triangle_distance;
use super::{CollisionError, MeshSolidError};

/// An axis-aligned box in f32 (world frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Aabb {
    pub min: Vector,
    pub max: Vector,
}

impl Aabb {
    pub const EMPTY: Self = Self { min: Vector::splat(f32::INFINITY), max: Vector::splat(f32::NEG_INFINITY) };

    #[inline]
    pub fn of_capsule(a: Vector, b: Vector, r: f32) -> Self {
        Self { min: a.min(b) - Vector::splat(r), max: a.max(b) + Vector::splat(r) }
    }

    #[inline]
    pub fn union(&self, o: &Self) -> Self {
        Self { min: self.min.min(o.min), max: self.max.max(o.max) }
    }

    /// Whether the boxes come within `gap` of each other (overlap when `gap` = 0).
    #[inline]
    pub fn within(&self, o: &Self, gap: f32) -> bool {
        let g = Vector::splat(gap);
        (self.min - g).cmple(o.max).all() && (o.min - g).cmple(self.max).all()
    }

    /// A lower bound of the signed distance between any convex sets inside the two boxes: the
    /// gap between separated boxes, or minus the smallest overlap width (separating the boxes
    /// separates the sets, so no penetration depth exceeds it).
    #[inline]
    pub fn signed_lower_bound(&self, o: &Self) -> f32 {
        let gap = (self.min - o.max).max(o.min - self.max);
        if gap.cmpgt(Vector::ZERO).any() {
            gap.max(Vector::ZERO).length()
        } else {
            gap.max_element()
        }
    }
}

/// The parry form of one solid.
#[derive(Debug, Clone)]
enum Core {
    /// A ball: centre and radius.
    Point { centre: Vector, radius: f32 },
    /// A capsule: segment in the world frame, radius and half-length.
    Segment { segment: Segment, radius: f32, half: f32 },
    /// A convex polytope or cylinder, queried in its own frame.
    Convex { local_from_world: Pose, shape: Convex },
    /// A closed triangle mesh (outward-oriented), queried in its own frame.
    Mesh { local_from_world: Pose, mesh: Box<TriMesh> },
    /// One region of a closed mesh (`Shape::MeshRegion`): its triangles and `grown` mm. `depth`
    /// bounds any penetration into the mesh's solid (half its box's diagonal).
    Region { local_from_world: Pose, surface: Arc<TriMesh>, grown: f32, depth: f32 },
    /// The inside of a closed mesh (`Shape::MeshInterior`), with its voxel classification.
    Interior { local_from_world: Pose, inside: Arc<Inside>, depth: f32 },
}

#[derive(Debug, Clone)]
enum Convex {
    Cuboid(Cuboid),
    Cylinder(Cylinder),
    Hull(Box<ConvexPolyhedron>),
}

#[derive(Debug, Clone)]
struct Entry {
    name: Arc<str>,
    group: usize,
    rig: Rig,
    /// The shape in its rig's frame; the world-frame core is `world_from_rig · rig_from_shape`.
    rig_from_shape: Isometry3<f64>,
    aabb: Aabb,
    core: Core,
}

/// The obstacles of a scene, ready for queries. Every solid belongs to a [`Rig`]; re-posing a
/// rig ([`World::set_rig_pose`]) moves its solids' world-frame cores and boxes and nothing else
/// (polytopes, cylinders and meshes are queried in their own frames, so their hulls and mesh
/// trees are kept as built).
#[derive(Debug, Clone)]
pub struct World {
    solids: Vec<Entry>,
    groups: Vec<Arc<str>>,
    /// Which solids and groups: kept across re-poses (allowed-contact tables stay valid).
    id: u64,
    /// Where the rigs are; bumps `revision` on every change.
    rigs: RigPoses,
    /// Changes with every re-pose: anything that caches results of this world keys on
    /// `(id, revision)`.
    revision: u64,
}

static NEXT_WORLD_ID: AtomicU64 = AtomicU64::new(1);

impl World {
    /// Converts the scene's solids (world frame, mm). Names must be unique; every shape must
    /// have positive finite dimensions; a mesh must be closed (each edge shared by exactly two
    /// triangles, in opposite directions).
    /// Every solid is placed by its `world_from_shape`; the rig poses are recorded as the
    /// default [`RigPoses`] (use [`World::posed`] for the solids of a loaded scene).
    pub fn new(solids: &[Solid]) -> Result<Self, CollisionError> {
        Self::posed(solids, RigPoses::default())
    }

    /// As [`World::new`], recording that the solids were placed with the rigs at `rigs` (each
    /// solid's `world_from_shape` is `rigs.get(rig) · rig_from_shape`, as the scene loader
    /// and [`Scene::posed`](crate::scene::Scene::posed) compute it).
    pub fn posed(solids: &[Solid], rigs: RigPoses) -> Result<Self, CollisionError> {
        let mut groups: Vec<Arc<str>> = Vec::new();
        let mut entries = Vec::with_capacity(solids.len());
        let mut names = std::collections::HashSet::new();
        for s in solids {
            if !names.insert(s.name.as_str()) {
                return Err(CollisionError::DuplicateSolid(s.name.clone()));
            }
            let group = match groups.iter().position(|g| **g == *s.group) {
                Some(g) => g,
                None => {
                    groups.push(s.group.as_str().into());
                    groups.len() - 1
                }
            };
            let (core, aabb) = convert(s)?;
            entries.push(Entry {
                name: s.name.as_str().into(),
                group,
                rig: s.rig,
                rig_from_shape: s.rig_from_shape,
                aabb,
                core,
            });
        }
        Ok(Self { solids: entries, groups, id: NEXT_WORLD_ID.fetch_add(1, Ordering::Relaxed), rigs, revision: 0 })
    }

    /// A world without obstacles (self-collision only).
    pub fn empty() -> Self {
        Self {
            solids: Vec::new(),
            groups: Vec::new(),
            id: NEXT_WORLD_ID.fetch_add(1, Ordering::Relaxed),
            rigs: RigPoses::default(),
            revision: 0,
        }
    }

    /// Moves `rig` (a platform rig or the head) to `world_from_rig`: recomputes the world-frame
    /// core and box of each of its solids from `world_from_rig · rig_from_shape`, the formula
    /// the scene loader places them with, so a re-posed world answers as one built at that
    /// pose. The room cannot move.
    pub fn set_rig_pose(&mut self, rig: Rig, world_from_rig: &Isometry3<f64>) -> Result<(), CollisionError> {
        let mut rigs = self.rigs;
        match rig {
            Rig::Room | Rig::Platform(Rides::NONE) => {
                return Err(CollisionError::BadParameter(
                    "the room is fixed; only the platform and the head move".into(),
                ))
            }
            Rig::Platform(r) => rigs.set_platform(r, *world_from_rig),
            Rig::Head => rigs.world_from_head = *world_from_rig,
        }
        self.set_rig_poses(&rigs)
    }

    /// Moves every rig to `rigs` at once (one revision, none when nothing moves): the solids of each rig whose pose
    /// changed are re-placed as in [`World::set_rig_pose`]. A non-finite pose changes nothing.
    pub fn set_rig_poses(&mut self, rigs: &RigPoses) -> Result<(), CollisionError> {
        if !rigs.is_finite() {
            return Err(CollisionError::BadParameter("the rigs' poses must be finite".into()));
        }
        let old = self.rigs;
        for e in self.solids.iter_mut().filter(|e| e.rig != Rig::Room && old.get(e.rig) != rigs.get(e.rig)) {
            place(&mut e.core, &to_pose(&(rigs.get(e.rig) * e.rig_from_shape)));
            e.aabb = aabb_of(&e.core);
        }
        if old != *rigs {
            self.rigs = *rigs;
            self.revision += 1;
        }
        Ok(())
    }

    /// Gives the solids of `rig` new shapes (a head rebuilt with another mouth opening):
    /// `solids` must hold exactly that rig's solids, with the same names and groups in the same
    /// order, placed at the world's current rig poses (`world_from_shape` =
    /// `rigs.get(rig) · rig_from_shape`, as [`Scene::posed`](crate::scene::Scene::posed) places
    /// them). The world keeps its identity, so allowed-contact tables resolved against it stay
    /// valid (they index solids and groups, which are the same); its revision changes, so
    /// nothing cached of the old shapes is reused. On an error nothing changes.
    pub fn reshape_rig(&mut self, rig: Rig, solids: &[Solid]) -> Result<(), CollisionError> {
        let mine: Vec<usize> = (0..self.solids.len()).filter(|&i| self.solids[i].rig == rig).collect();
        let differs = |what: String| CollisionError::BadParameter(format!("reshaping the {rig}: {what}"));
        if mine.len() != solids.len() {
            return Err(differs(format!("{} solids given for {}", solids.len(), mine.len())));
        }
        let mut built = Vec::with_capacity(solids.len());
        for (&i, s) in mine.iter().zip(solids) {
            let e = &self.solids[i];
            if s.rig != rig || *e.name != *s.name || *self.groups[e.group] != *s.group {
                return Err(differs(format!("`{}` given where `{}` was", s.name, e.name)));
            }
            let at = self.rigs.get(rig) * s.rig_from_shape;
            let off = (at.translation.vector - s.world_from_shape.translation.vector).norm();
            if !(off <= 1e-9 && at.rotation.angle_to(&s.world_from_shape.rotation) <= 1e-9) {
                return Err(differs(format!("`{}` is not placed at the rig's pose", s.name)));
            }
            built.push(convert(s)?);
        }
        for ((&i, s), (core, aabb)) in mine.iter().zip(solids).zip(built) {
            let e = &mut self.solids[i];
            e.rig_from_shape = s.rig_from_shape;
            e.core = core;
            e.aabb = aabb;
        }
        self.revision += 1;
        Ok(())
    }

    /// Where the rigs are.
    pub fn rig_poses(&self) -> &RigPoses {
        &self.rigs
    }

    /// Counts the re-poses of this world: 0 as built, +1 for each [`World::set_rig_pose`].
    pub fn revision(&self) -> u64 {
        self.revision
    }

    /// Rig of solid `i`.
    pub fn solid_rig(&self, i: usize) -> Option<Rig> {
        self.solids.get(i).map(|e| e.rig)
    }

    /// The heap addresses of the built parry shapes (hulls and meshes, with their trees), one
    /// per such solid: the same after a re-pose, since nothing is rebuilt. For tests.
    #[doc(hidden)]
    pub fn shape_addresses(&self) -> Vec<usize> {
        self.solids
            .iter()
            .filter_map(|e| match &e.core {
                Core::Convex { shape: Convex::Hull(h), .. } => Some(&**h as *const ConvexPolyhedron as usize),
                Core::Mesh { mesh, .. } => Some(&**mesh as *const TriMesh as usize),
                Core::Region { surface, .. } => Some(&**surface as *const TriMesh as usize),
                Core::Interior { inside, .. } => Some(&**inside as *const Inside as usize),
                _ => None,
            })
            .collect()
    }

    /// Number of solids.
    pub fn len(&self) -> usize {
        self.solids.len()
    }

    pub fn is_empty(&self) -> bool {
        self.solids.is_empty()
    }

    /// The obstacle groups, in order of first appearance.
    pub fn groups(&self) -> impl Iterator<Item = &str> {
        self.groups.iter().map(|g| &**g)
    }

    /// Index of a group by name.
    pub fn group_index(&self, group: &str) -> Option<usize> {
        self.groups.iter().position(|g| **g == *group)
    }

    /// Name of solid `i`.
    pub fn solid_name(&self, i: usize) -> Option<&str> {
        self.solids.get(i).map(|e| &*e.name)
    }

    /// Group of solid `i`.
    pub fn solid_group(&self, i: usize) -> Option<&str> {
        self.solids.get(i).map(|e| &*self.groups[e.group])
    }

    pub(crate) fn id(&self) -> u64 {
        self.id
    }

    pub(crate) fn group_count(&self) -> usize {
        self.groups.len()
    }

    #[inline]
    pub(crate) fn aabb(&self, i: usize) -> &Aabb {
        &self.solids[i].aabb
    }

    #[inline]
    pub(crate) fn group_of(&self, i: usize) -> usize {
        self.solids[i].group
    }

    pub(crate) fn names(&self, i: usize) -> (Arc<str>, Arc<str>) {
        let e = &self.solids[i];
        (e.name.clone(), self.groups[e.group].clone())
    }

    /// Whether the capsule `(segment, r)` comes within `gap` ≥ 0 of solid `i`: signed distance
    /// ≤ `gap`, or < `gap` when `strict`. Needs no penetration depth: with `gap` ≥ 0 the
    /// answer follows from the distance between the segment and the core.
    #[inline]
    pub(crate) fn within(&self, i: usize, segment: &Segment, r: f32, gap: f32, strict: bool) -> bool {
        let hit = |d: f32, t: f32| if strict { d < t } else { d <= t };
        match &self.solids[i].core {
            Core::Point { centre, radius } => hit(segment.distance_to_local_point(*centre, true), r + radius + gap),
            Core::Segment { segment: s, radius, .. } => {
                hit(distance_segment_segment(&Pose::IDENTITY, segment, s), r + radius + gap)
            }
            Core::Convex { local_from_world, shape } => {
                let local = transform(local_from_world, segment);
                hit(convex_distance(&local, shape), r + gap)
            }
            Core::Mesh { local_from_world, mesh } => {
                let local = transform(local_from_world, segment);
                mesh.contains_local_point(local.a) || hit(mesh_distance(&local, mesh), r + gap)
            }
            Core::Region { local_from_world, surface, grown, .. } => {
                let local = transform(local_from_world, segment);
                let t = r + grown + gap;
                // Only whether some triangle comes within t: the search stops above it.
                segment_mesh_distance(&local, surface, t * (1.0 + 1e-5) + 1e-5).is_some_and(|d| hit(d, t))
            }
            Core::Interior { local_from_world, inside, .. } => {
                inside.contains(local_from_world.transform_point(segment.a))
            }
        }
    }

    /// Signed distance (mm, f32) between the capsule `(segment, r)` and solid `i`: negative when
    /// they overlap. Exact for convex solids up to parry's tolerances; for a mesh, the distance
    /// to its surface minus `r`, and when the segment's start lies inside, `−(r + distance of
    /// the segment to the surface)` (a penetration no deeper than the true one).
    pub(crate) fn signed_distance(&self, i: usize, segment: &Segment, r: f32) -> f32 {
        self.signed_distance_grown(i, segment, r, true, f32::INFINITY)
    }

    /// A lower bound of [`World::signed_distance`] for a mesh's region or inside, tighter than
    /// the boxes' (the segment's exact distance to the region's box; for the inside, whether
    /// the segment starts in the mesh's box); −∞ for other solids (their boxes bound them).
    pub(crate) fn lower_bound(&self, i: usize, segment: &Segment, r: f32) -> f32 {
        match &self.solids[i].core {
            Core::Region { local_from_world, surface, grown, depth } => {
                let local = transform(local_from_world, segment);
                let a = surface.local_aabb();
                let d = segment_box_distance(&local, a.mins, a.maxs) - 1e-4;
                // A segment that may reach the triangles may get the deepest report.
                if d > 0.0 {
                    d - r - grown
                } else {
                    -(r + grown + depth)
                }
            }
            Core::Interior { local_from_world, inside, depth } => {
                let a = local_from_world.transform_point(segment.a);
                let b = inside.mesh.local_aabb();
                if a.cmplt(b.mins).any() || a.cmpgt(b.maxs).any() {
                    f32::INFINITY
                } else {
                    -(r + depth)
                }
            }
            _ => f32::NEG_INFINITY,
        }
    }

    /// [`World::signed_distance`] when it is below `limit`, else some value at or above it (a
    /// mesh region's search stops there: the best-first searches need nothing farther).
    pub(crate) fn signed_distance_below(&self, i: usize, segment: &Segment, r: f32, limit: f32) -> f32 {
        self.signed_distance_grown(i, segment, r, true, limit)
    }

    /// [`World::signed_distance_below`] for an allowed contact: against the solid as it is, a
    /// mesh region's growth (its error) left out, as a planned contact is bounded by its force
    /// limit, not by where the surface is thought to be (`AllowedContacts::grown` treats the
    /// widening the same way).
    pub(crate) fn contact_distance_below(&self, i: usize, segment: &Segment, r: f32, limit: f32) -> f32 {
        self.signed_distance_grown(i, segment, r, false, limit)
    }

    fn signed_distance_grown(&self, i: usize, segment: &Segment, r: f32, with_growth: bool, limit: f32) -> f32 {
        match &self.solids[i].core {
            Core::Point { centre, radius } => segment.distance_to_local_point(*centre, true) - r - radius,
            Core::Segment { segment: s, radius, .. } => {
                distance_segment_segment(&Pose::IDENTITY, segment, s) - r - radius
            }
            Core::Convex { local_from_world, shape } => {
                let local = transform(local_from_world, segment);
                let d = convex_distance(&local, shape);
                if d > 0.0 {
                    d - r
                } else {
                    convex_depth(&local, shape) - r
                }
            }
            Core::Mesh { local_from_world, mesh } => {
                let local = transform(local_from_world, segment);
                let d = mesh_distance(&local, mesh);
                if mesh.contains_local_point(local.a) {
                    -(r + d)
                } else {
                    d - r
                }
            }
            Core::Region { local_from_world, surface, grown, depth } => {
                let grown = if with_growth { *grown } else { 0.0 };
                // A segment that reaches the surface (d = 0) has entered the solid by a depth
                // the surface distance does not tell: report the deepest any body can be, so
                // that no allowance accepts it.
                let local = transform(local_from_world, segment);
                // At least a hair above 0, so that a segment reaching the surface (d = 0, the
                // deepest report) is always found, whatever the limit.
                match segment_mesh_distance(&local, surface, (limit + r + grown).max(1e-6)) {
                    Some(d) if d <= 0.0 => -(r + grown + depth),
                    Some(d) => d - r - grown,
                    None => limit,
                }
            }
            Core::Interior { local_from_world, inside, depth } => {
                if inside.contains(local_from_world.transform_point(segment.a)) {
                    -(r + depth)
                } else {
                    f32::INFINITY
                }
            }
        }
    }
}

impl World {
    /// The point of solid `i`'s boundary closest to `p` and whether `p` lies inside the solid,
    /// for balls, capsules and convex solids (`None` for meshes and unknown solids).
    pub(crate) fn boundary_projection(&self, i: usize, p: Vector) -> Option<(Vector, bool)> {
        let around = |c: Vector, r: f32| {
            let d = p - c;
            let len = d.length();
            let dir = if len > 0.0 { d / len } else { Vector::X };
            (c + dir * r, len < r)
        };
        match &self.solids.get(i)?.core {
            Core::Point { centre, radius } => Some(around(*centre, *radius)),
            Core::Segment { segment, radius, .. } => {
                let c = segment.project_local_point(p, true).point;
                Some(around(c, *radius))
            }
            Core::Convex { local_from_world, shape } => {
                let local = local_from_world.transform_point(p);
                let proj = match shape {
                    Convex::Cuboid(c) => c.project_local_point(local, false),
                    Convex::Cylinder(c) => c.project_local_point(local, false),
                    Convex::Hull(c) => c.project_local_point(local, false),
                };
                Some((local_from_world.inverse().transform_point(proj.point), proj.is_inside))
            }
            Core::Mesh { .. } | Core::Region { .. } | Core::Interior { .. } => None,
        }
    }
}

/// A solid riding the platform within the checked gap of a room or head solid: why a
/// placement is refused ([`World::riding_contact`]).
#[derive(Debug, Clone, PartialEq)]
pub struct RidingContact {
    /// The riding solid's name and group.
    pub riding: (String, String),
    /// The room or head solid's name and group.
    pub other: (String, String),
    /// Their distance (mm; 0 when they meet).
    pub distance: f64,
}

impl World {
    /// The closest pair of a platform solid and a room or head solid that comes within `gap`
    /// mm (or meets), or `None` when every such pair is farther apart; platform solids among
    /// themselves are not checked. Solid against solid: parry's distance (0 when they
    /// overlap), and a solid wholly inside a mesh counts as meeting it. A pair parry cannot
    /// measure is an error, never taken as clear.
    pub fn riding_contact(&self, gap: f64) -> Result<Option<RidingContact>, CollisionError> {
        let mut best: Option<(f32, usize, usize)> = None;
        let g = gap as f32;
        for (i, a) in self.solids.iter().enumerate().filter(|(_, e)| matches!(e.rig, Rig::Platform(_))) {
            for (j, b) in self.solids.iter().enumerate().filter(|(_, e)| !matches!(e.rig, Rig::Platform(_))) {
                if !a.aabb.within(&b.aabb, g) {
                    continue;
                }
                let d = solid_distance(&a.core, &b.core).ok_or_else(|| {
                    CollisionError::BadParameter(format!(
                        "cannot measure the distance between `{}` and `{}`",
                        a.name, b.name
                    ))
                })?;
                if d <= g && best.is_none_or(|(bd, _, _)| d < bd) {
                    best = Some((d, i, j));
                }
            }
        }
        Ok(best.map(|(d, i, j)| {
            let (a, b) = (&self.solids[i], &self.solids[j]);
            RidingContact {
                riding: (a.name.to_string(), self.groups[a.group].to_string()),
                other: (b.name.to_string(), self.groups[b.group].to_string()),
                distance: f64::from(d.max(0.0)),
            }
        }))
    }
}

/// A core as a parry shape at its world pose, and a point inside it (for the containment test
/// against meshes).
fn as_shape(core: &Core) -> (Pose, Box<dyn parry3d::shape::Shape>, Vector) {
    use parry3d::shape::{Ball, Capsule};
    match core {
        Core::Point { centre, radius } => (Pose::from_translation(*centre), Box::new(Ball::new(*radius)), *centre),
        Core::Segment { segment, radius, .. } => {
            (Pose::IDENTITY, Box::new(Capsule::new(segment.a, segment.b, *radius)), segment.a)
        }
        Core::Convex { local_from_world, shape } => {
            let w = local_from_world.inverse();
            match shape {
                Convex::Cuboid(c) => (w, Box::new(*c), w.translation),
                Convex::Cylinder(c) => (w, Box::new(*c), w.translation),
                Convex::Hull(c) => (w, Box::new((**c).clone()), w.transform_point(c.points()[0])),
            }
        }
        Core::Mesh { local_from_world, mesh } => {
            let w = local_from_world.inverse();
            let inside = w.transform_point(mesh.vertices()[0]);
            (w, Box::new((**mesh).clone()), inside)
        }
        Core::Region { local_from_world, surface, .. } => {
            let w = local_from_world.inverse();
            let inside = w.transform_point(surface.vertices()[0]);
            (w, Box::new((**surface).clone()), inside)
        }
        Core::Interior { local_from_world, inside, .. } => {
            let w = local_from_world.inverse();
            let point = w.transform_point(inside.mesh.vertices()[0]);
            (w, Box::new(inside.mesh.clone()), point)
        }
    }
}

/// Distance between two solids (0 when they overlap or one lies inside a mesh), `None` when
/// parry cannot measure the pair.
fn solid_distance(a: &Core, b: &Core) -> Option<f32> {
    let (pa, sa, ia) = as_shape(a);
    let (pb, sb, ib) = as_shape(b);
    for (mesh, point) in [(a, ib), (b, ia)] {
        let closed = match mesh {
            Core::Mesh { local_from_world, mesh } => Some((local_from_world, &**mesh)),
            Core::Interior { local_from_world, inside, .. } => Some((local_from_world, &inside.mesh)),
            _ => None,
        };
        if let Some((local_from_world, mesh)) = closed {
            if mesh.contains_local_point(local_from_world.transform_point(point)) {
                return Some(0.0);
            }
        }
    }
    parry3d::query::distance(&pa, &*sa, &pb, &*sb).ok().map(|d| d.distance.max(0.0))
}

#[inline]
fn transform(pose: &Pose, s: &Segment) -> Segment {
    Segment::new(pose.transform_point(s.a), pose.transform_point(s.b))
}

#[inline]
fn convex_distance(local: &Segment, shape: &Convex) -> f32 {
    let id = Pose::IDENTITY;
    match shape {
        Convex::Cuboid(c) => distance_support_map_support_map(&id, local, c),
        Convex::Cylinder(c) => distance_support_map_support_map(&id, local, c),
        Convex::Hull(c) => distance_support_map_support_map(&id, local, &**c),
    }
}

/// Signed distance (≤ 0) of a segment that touches a convex shape: minus the penetration depth.
fn convex_depth(local: &Segment, shape: &Convex) -> f32 {
    let id = Pose::IDENTITY;
    let c = match shape {
        Convex::Cuboid(c) => contact_support_map_support_map(&id, local, c, 0.0),
        Convex::Cylinder(c) => contact_support_map_support_map(&id, local, c, 0.0),
        Convex::Hull(c) => contact_support_map_support_map(&id, local, &**c, 0.0),
    };
    // No contact from EPA on a touching pair means a zero-depth touch.
    c.map_or(0.0, |c| c.dist.min(0.0))
}

/// Distance between a segment and a triangle mesh's surface (its frame), `None` when it is at
/// or above `max`: a search of the mesh's tree that prunes a node by the segment's exact
/// distance to the node's box. parry's own segment-vs-mesh distance prunes by the gap between
/// the two boxes, which for a long oblique segment (the swab's shaft through the mouth) visits
/// nearly every triangle in its box.
fn segment_mesh_distance(local: &Segment, mesh: &TriMesh, max: f32) -> Option<f32> {
    // The gap between the boxes first (cheap, and enough to prune most nodes), the exact
    // distance to the node's box when that does not prune (not for a triangle's own box: its
    // distance to the triangle itself costs about as much); less 1e-4 mm for the f32 rounding:
    // a bound, never above the truth.
    let (lo, hi) = (local.a.min(local.b), local.a.max(local.b));
    let bound = |node: &parry3d::partitioning::BvhNode, best: f32| {
        let (mins, maxs) = (node.mins(), node.maxs());
        let gap = (mins - hi).max(lo - maxs).max(Vector::ZERO).length() - 1e-4;
        if gap >= best || node.is_leaf() {
            gap
        } else {
            segment_box_distance(local, mins, maxs) - 1e-4
        }
    };
    let leaf = |i: u32, _: f32| {
        let t = mesh.triangle(i);
        Some(segment_triangle_distance(local.a, local.b, t.a, t.b, t.c))
    };
    mesh.bvh().find_best(max, bound, leaf).map(|(_, d)| d)
}

/// The distance between a segment and an axis-aligned box: the squared distance along the
/// segment is a sum of per-axis gaps squared, a quadratic in the segment's parameter between
/// the points where it crosses a face's plane; each piece's minimiser, and the least distance
/// of a box point to the segment's point there (in f64: the quadratic's coefficients cancel).
fn segment_box_distance(s: &Segment, lo: Vector, hi: Vector) -> f32 {
    let v = |p: Vector| [f64::from(p.x), f64::from(p.y), f64::from(p.z)];
    let (a, b, lo, hi) = (v(s.a), v(s.b), v(lo), v(hi));
    let d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let at = |t: f64| [a[0] + d[0] * t, a[1] + d[1] * t, a[2] + d[2] * t];
    let mut ts = [0f64; 8];
    let mut n = 1;
    for k in 0..3 {
        if d[k] != 0.0 {
            for plane in [lo[k], hi[k]] {
                let t = (plane - a[k]) / d[k];
                if t > 0.0 && t < 1.0 {
                    ts[n] = t;
                    n += 1;
                }
            }
        }
    }
    ts[n] = 1.0;
    n += 1;
    let ts = &mut ts[..n];
    ts.sort_unstable_by(f64::total_cmp);
    let mut best = f64::INFINITY;
    for w in ts.windows(2) {
        let (t0, t1) = (w[0], w[1]);
        let mid = at(0.5 * (t0 + t1));
        // Σ (c + e t)² over the axes outside the box on this piece: minimised at −Σce / Σe².
        let (mut ee, mut ce) = (0f64, 0f64);
        for k in 0..3 {
            let (c, e) = if mid[k] < lo[k] {
                (a[k] - lo[k], d[k])
            } else if mid[k] > hi[k] {
                (a[k] - hi[k], d[k])
            } else {
                continue;
            };
            ee += e * e;
            ce += c * e;
        }
        let t = if ee > 0.0 { (-ce / ee).clamp(t0, t1) } else { t0 };
        let p = at(t);
        let gap2: f64 = (0..3).map(|k| (p[k] - p[k].clamp(lo[k], hi[k])).powi(2)).sum();
        best = best.min(gap2);
    }
    best.sqrt() as f32
}

/// The inside of a closed mesh, with a voxel classification in its frame: each cell wholly
/// inside or outside (its centre's distance to the surface more than its half-diagonal)
/// answers at once; a cell the surface passes through asks the mesh.
#[derive(Debug)]
pub(crate) struct Inside {
    mesh: TriMesh,
    origin: Vector,
    cell: f32,
    dims: [usize; 3],
    /// 0 outside, 1 inside, 2 ask the mesh.
    cells: Vec<u8>,
}

impl Inside {
    /// At most this many cells: about 0.1 s to classify on a 200k-triangle mesh.
    const MAX_CELLS: f32 = 65_536.0;

    fn new(mesh: TriMesh) -> Self {
        let a = mesh.local_aabb();
        let size = a.maxs - a.mins;
        let cell = ((size.x * size.y * size.z) / Self::MAX_CELLS).cbrt().max(1.0);
        let dims = [0, 1, 2].map(|k| ((size[k] / cell).ceil() as usize).max(1));
        let half = 0.5 * cell * 3f32.sqrt();
        let mut cells = Vec::with_capacity(dims[0] * dims[1] * dims[2]);
        for z in 0..dims[2] {
            for y in 0..dims[1] {
                for x in 0..dims[0] {
                    let c = a.mins + (Vector::new(x as f32, y as f32, z as f32) + Vector::splat(0.5)) * cell;
                    let proj = mesh.project_local_point(c, false);
                    // f32 rounding of the projection: a thousandth of a mm of slack.
                    let clear = (c - proj.point).length() > half * (1.0 + 1e-4) + 1e-3;
                    cells.push(if !clear { 2 } else { u8::from(proj.is_inside) });
                }
            }
        }
        Self { mesh, origin: a.mins, cell, dims, cells }
    }

    fn contains(&self, p: Vector) -> bool {
        let q = (p - self.origin) / self.cell;
        if q.cmplt(Vector::ZERO).any() {
            return false;
        }
        let [x, y, z] = [q.x as usize, q.y as usize, q.z as usize];
        if x >= self.dims[0] || y >= self.dims[1] || z >= self.dims[2] {
            return false;
        }
        match self.cells[(z * self.dims[1] + y) * self.dims[0] + x] {
            0 => false,
            1 => true,
            _ => self.mesh.contains_local_point(p),
        }
    }
}

/// The distance between a segment and a closed mesh obstacle's surface: the same search as a
/// mesh region's, unbounded.
fn mesh_distance(local: &Segment, mesh: &TriMesh) -> f32 {
    segment_mesh_distance(local, mesh, f32::INFINITY).unwrap_or(f32::INFINITY)
}

fn to_pose(iso: &Isometry3<f64>) -> Pose {
    let t = iso.translation.vector;
    let q = iso.rotation.coords; // (i, j, k, w)
    Pose::from_parts(
        Vector::new(t.x as f32, t.y as f32, t.z as f32),
        parry3d::math::Rot3::from_xyzw(q.x as f32, q.y as f32, q.z as f32, q.w as f32).normalize(),
    )
}

#[inline]
pub(crate) fn to_vec(v: &nalgebra::Vector3<f64>) -> Vector {
    Vector::new(v.x as f32, v.y as f32, v.z as f32)
}

fn convert(s: &Solid) -> Result<(Core, Aabb), CollisionError> {
    let bad = |what: &str| CollisionError::BadSolid { name: s.name.clone(), what: what.to_string() };
    let iso = &s.world_from_shape;
    if !(iso.translation.vector.iter().all(|v| v.is_finite()) && iso.rotation.coords.iter().all(|v| v.is_finite())) {
        return Err(bad("world_from_shape must be finite"));
    }
    let positive = |v: f64, what: &str| {
        if v.is_finite() && v > 0.0 {
            Ok(v as f32)
        } else {
            Err(bad(&format!("{what} must be a positive number of mm, got {v}")))
        }
    };
    let pose = to_pose(iso);
    let mut core = match &s.shape {
        Shape::Ball { radius } => Core::Point { centre: Vector::ZERO, radius: positive(*radius, "radius")? },
        Shape::Capsule { radius, half_length } => {
            let r = positive(*radius, "radius")?;
            if !(half_length.is_finite() && *half_length >= 0.0) {
                return Err(bad("half_length must be ≥ 0 mm"));
            }
            let h = *half_length as f32;
            Core::Segment { segment: Segment::new(Vector::ZERO, Vector::ZERO), radius: r, half: h }
        }
        Shape::Cuboid { half_extents } => {
            let h = half_extents;
            let c = Cuboid::new(Vector::new(
                positive(h.x, "half_extents.x")?,
                positive(h.y, "half_extents.y")?,
                positive(h.z, "half_extents.z")?,
            ));
            Core::Convex { local_from_world: Pose::IDENTITY, shape: Convex::Cuboid(c) }
        }
        Shape::Cylinder { radius, half_height } => {
            let c = Cylinder::new(positive(*half_height, "half_height")?, positive(*radius, "radius")?);
            Core::Convex { local_from_world: Pose::IDENTITY, shape: Convex::Cylinder(c) }
        }
        Shape::ConvexHull { points } => {
            if points.iter().any(|p| !p.coords.iter().all(|v| v.is_finite())) {
                return Err(bad("hull points must be finite"));
            }
            let pts: Vec<Vector> = points.iter().map(|p| to_vec(&p.coords)).collect();
            let hull = ConvexPolyhedron::from_convex_hull(&pts)
                .ok_or_else(|| bad("the hull points are degenerate (need 4 points not in one plane)"))?;
            Core::Convex { local_from_world: Pose::IDENTITY, shape: Convex::Hull(Box::new(hull)) }
        }
        Shape::TriMesh { vertices, triangles } => {
            let mesh = convert_mesh(vertices, triangles)
                .map_err(|source| CollisionError::BadMesh { name: s.name.clone(), source })?;
            Core::Mesh { local_from_world: Pose::IDENTITY, mesh: Box::new(mesh) }
        }
        Shape::MeshRegion { mesh, part, grown } => {
            if !(grown.is_finite() && *grown >= 0.0) {
                return Err(bad("a mesh region's growth must be ≥ 0 mm"));
            }
            let bad_mesh = |source| CollisionError::BadMesh { name: s.name.clone(), source };
            let (surface, depth) = convert_region(mesh, part).map_err(bad_mesh)?;
            Core::Region { local_from_world: Pose::IDENTITY, surface: Arc::new(surface), grown: *grown as f32, depth }
        }
        Shape::MeshInterior { mesh } => {
            let bad_mesh = |source| CollisionError::BadMesh { name: s.name.clone(), source };
            let whole = convert_mesh(&mesh.vertices, &mesh.triangles).map_err(bad_mesh)?;
            let a = whole.local_aabb();
            let depth = 0.5 * (a.maxs - a.mins).length();
            Core::Interior { local_from_world: Pose::IDENTITY, inside: Arc::new(Inside::new(whole)), depth }
        }
    };
    place(&mut core, &pose);
    let aabb = aabb_of(&core);
    Ok((core, aabb))
}

/// Puts a core's world-frame part where `world_from_shape` says (the shape itself, in its own
/// frame, is kept).
fn place(core: &mut Core, pose: &Pose) {
    match core {
        Core::Point { centre, .. } => *centre = pose.translation,
        Core::Segment { segment, half, .. } => {
            let h = *half;
            *segment = Segment::new(*pose * Vector::new(0.0, 0.0, -h), *pose * Vector::new(0.0, 0.0, h));
        }
        Core::Convex { local_from_world, shape: Convex::Cylinder(_) } => {
            // parry's cylinder runs along y, the scene's along z: rotate y onto z.
            let world_from_cyl =
                *pose * Pose::from_rotation(parry3d::math::Rot3::from_rotation_x(std::f32::consts::FRAC_PI_2));
            *local_from_world = world_from_cyl.inverse();
        }
        Core::Convex { local_from_world, .. }
        | Core::Mesh { local_from_world, .. }
        | Core::Region { local_from_world, .. }
        | Core::Interior { local_from_world, .. } => {
            *local_from_world = pose.inverse();
        }
    }
}

/// The world-frame box of a placed core, widened by a few ulps for the f32 rounding of its pose.
fn aabb_of(core: &Core) -> Aabb {
    let aabb = match core {
        Core::Point { centre, radius } => Aabb::of_capsule(*centre, *centre, *radius),
        Core::Segment { segment, radius, .. } => Aabb::of_capsule(segment.a, segment.b, *radius),
        Core::Convex { local_from_world, shape } => {
            let world_from_local = local_from_world.inverse();
            let a = match shape {
                Convex::Cuboid(c) => c.compute_aabb(&world_from_local),
                Convex::Cylinder(c) => c.compute_aabb(&world_from_local),
                Convex::Hull(c) => c.compute_aabb(&world_from_local),
            };
            Aabb { min: a.mins, max: a.maxs }
        }
        Core::Mesh { local_from_world, mesh } => {
            let a = mesh.compute_aabb(&local_from_world.inverse());
            Aabb { min: a.mins, max: a.maxs }
        }
        Core::Region { local_from_world, surface, grown, .. } => {
            let a = surface.compute_aabb(&local_from_world.inverse());
            let g = Vector::splat(*grown);
            Aabb { min: a.mins - g, max: a.maxs + g }
        }
        Core::Interior { local_from_world, inside, .. } => {
            let a = inside.mesh.compute_aabb(&local_from_world.inverse());
            Aabb { min: a.mins, max: a.maxs }
        }
    };
    let pad = Vector::splat(1e-5 * (1.0 + aabb.min.abs().max(aabb.max.abs()).max_element()));
    Aabb { min: aabb.min - pad, max: aabb.max + pad }
}

/// A region's own triangles as a mesh of their own (its vertices only), and half the diagonal of
/// the whole mesh's box (no body penetrates its solid deeper).
fn convert_region(mesh: &crate::geometry::ClosedMesh, part: &[u32]) -> Result<(TriMesh, f32), MeshSolidError> {
    if mesh.vertices.iter().any(|p| !p.coords.iter().all(|v| v.is_finite())) {
        return Err(MeshSolidError::NotFinite);
    }
    let (mut lo, mut hi) = (nalgebra::Point3::from([f64::INFINITY; 3]), nalgebra::Point3::from([f64::NEG_INFINITY; 3]));
    for p in &mesh.vertices {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    let depth = (0.5 * (hi - lo).norm()) as f32;
    let mut index: HashMap<u32, u32> = HashMap::new();
    let mut verts = Vec::new();
    let mut tris = Vec::with_capacity(part.len());
    for &t in part {
        let tri = mesh
            .triangles
            .get(t as usize)
            .ok_or(MeshSolidError::VertexIndex { triangle: [t, t, t], vertices: mesh.triangles.len() })?;
        let mut out = [0u32; 3];
        for (o, &v) in out.iter_mut().zip(tri) {
            let p = mesh
                .vertices
                .get(v as usize)
                .ok_or(MeshSolidError::VertexIndex { triangle: *tri, vertices: mesh.vertices.len() })?;
            *o = *index.entry(v).or_insert_with(|| {
                verts.push(to_vec(&p.coords));
                (verts.len() - 1) as u32
            });
        }
        tris.push(out);
    }
    if tris.is_empty() {
        return Err(MeshSolidError::NoTriangles);
    }
    let surface = TriMesh::new(verts, tris).map_err(MeshSolidError::Rejected)?;
    Ok((surface, depth))
}

fn convert_mesh(vertices: &[nalgebra::Point3<f64>], triangles: &[[u32; 3]]) -> Result<TriMesh, MeshSolidError> {
    if triangles.is_empty() {
        return Err(MeshSolidError::NoTriangles);
    }
    if vertices.iter().any(|p| !p.coords.iter().all(|v| v.is_finite())) {
        return Err(MeshSolidError::NotFinite);
    }
    if let Some(t) = triangles.iter().find(|t| t.iter().any(|&i| i as usize >= vertices.len())) {
        return Err(MeshSolidError::VertexIndex { triangle: *t, vertices: vertices.len() });
    }
    // Closed: every directed edge appears once and its reverse once.
    let mut edges: HashMap<(u32, u32), usize> = HashMap::new();
    for t in triangles {
        for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            *edges.entry((a, b)).or_default() += 1;
        }
    }
    for (&(a, b), &n) in &edges {
        if n != 1 || edges.get(&(b, a)) != Some(&1) {
            return Err(MeshSolidError::NotClosed { a, b });
        }
    }
    let verts: Vec<Vector> = vertices.iter().map(|p| to_vec(&p.coords)).collect();
    // Signed volume: positive for outward normals, which parry's inside test assumes.
    let volume: f32 = triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| verts[i as usize]);
            a.dot(b.cross(c)) / 6.0
        })
        .sum();
    if volume == 0.0 {
        return Err(MeshSolidError::NoVolume);
    }
    let mut tris = triangles.to_vec();
    if volume < 0.0 {
        for t in &mut tris {
            t.swap(1, 2);
        }
    }
    let mut mesh = TriMesh::new(verts, tris).map_err(MeshSolidError::Rejected)?;
    mesh.set_flags(TriMeshFlags::ORIENTED).map_err(MeshSolidError::Topology)?;
    Ok(mesh)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    /// The segment–box distance against the least distance of 20,001 points along the segment
    /// to the box (each a clamp), on random segments and boxes.
    /// The voxel-accelerated inside test against the mesh's own, on 20,000 random points in and
    /// around the parametric head triangulated (a closed mesh with a deep cavity, the mouth).
    #[test]
    fn the_voxel_inside_test_agrees_with_the_mesh() {
        let t = crate::scene::HeadModel::triangulate(&crate::scene::head::HeadFile::default(), 3.5, 8.0).unwrap();
        let mesh = convert_mesh(&t.mesh.vertices, &t.mesh.triangles).unwrap();
        let a = mesh.local_aabb();
        let inside = Inside::new(mesh.clone());
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let pad = Vector::splat(10.0);
        let (lo, hi) = (a.mins - pad, a.maxs + pad);
        let mut counted = [0usize; 2];
        for _ in 0..20_000 {
            let p =
                Vector::new(rng.random_range(lo.x..hi.x), rng.random_range(lo.y..hi.y), rng.random_range(lo.z..hi.z));
            let truth = mesh.contains_local_point(p);
            assert_eq!(inside.contains(p), truth, "at {p:?}");
            counted[usize::from(truth)] += 1;
        }
        assert!(counted[0] > 1000 && counted[1] > 1000, "{counted:?}");
        // Most cells answer without the mesh.
        let asked = inside.cells.iter().filter(|&&c| c == 2).count();
        assert!(asked * 2 < inside.cells.len(), "{asked} of {}", inside.cells.len());
    }

    #[test]
    fn segment_box_distance_matches_sampling_the_segment() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let mut v = |r: f32| Vector::new(rng.random_range(-r..r), rng.random_range(-r..r), rng.random_range(-r..r));
        for _ in 0..300 {
            let (c, h) = (v(20.0), v(10.0).abs() + Vector::splat(0.1));
            let (lo, hi) = (c - h, c + h);
            let s = Segment::new(v(40.0), v(40.0));
            let sampled = (0..=20_000)
                .map(|i| {
                    let p = s.a + (s.b - s.a) * (i as f32 / 20_000.0);
                    (p - p.clamp(lo, hi)).length()
                })
                .fold(f32::INFINITY, f32::min);
            let exact = segment_box_distance(&s, lo, hi);
            // Sampling finds a distance at or above the least, by at most half a step's length.
            let step = (s.b - s.a).length() / 20_000.0;
            assert!(exact <= sampled + 1e-4 && sampled <= exact + step + 1e-4, "{exact} vs {sampled}");
        }
    }
}
