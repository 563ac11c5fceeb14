//! The collision model and its state queries: `in_collision`, `keeps_margin`, `clearance`.
//!
//! Broad phase: every solid has a world AABB (built once); each query poses the robot's
//! capsules, their AABBs, one AABB per link and one for the whole robot. The boolean queries
//! test a capsule against a solid only when all three boxes overlap (inflated by the margin
//! for `keeps_margin`). `clearance` visits solids by increasing AABB lower bound and stops as
//! soon as the bound reaches the best distance found; within a solid it prunes links, then
//! capsules, the same way. Self-collision pairs (links two or more apart, see [`parts`]) are
//! pruned on link and capsule boxes.
//!
//! [`parts`]: super::parts

use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::sync::Arc;

use nalgebra::{Isometry3, Translation3, Vector3};
use parry3d::math::Pose;
use parry3d::query::details::distance_segment_segment;
use parry3d::shape::Segment;

use kinematics::Robot;

use super::allowed::{AllowedContact, AllowedContacts};
use super::envelope::{BodyCapsule, Envelope};
use super::parts::PartId;
use super::swab::Swab;
use super::world::{to_vec, Aabb, World};
use super::CollisionError;
use crate::geometry::{Rig, RigPoses};

/// The mobile insertion stage: it moves the robot base by `stage` mm along a fixed unit
/// `direction` of the base frame, within `[min, max]`. The same type as the inverse
/// kinematics' prismatic base axis, so the guided paths solve with the model's own stage.
pub type InsertionStage = kinematics::inverse::PrismaticBase;

/// Placement and envelope parameters of a [`CollisionModel`].
#[derive(Debug, Clone, PartialEq)]
pub struct ModelConfig {
    /// The robot base (at stage position 0) in the world frame.
    pub world_from_base: Isometry3<f64>,
    pub stage: InsertionStage,
    /// Radius of the tool capsule (mm), default 10.
    pub tool_radius: f64,
    /// Largest sagitta excess of the sheet capsules (mm), default 0.25; see [`Envelope`].
    pub max_excess: f64,
}

impl Default for ModelConfig {
    fn default() -> Self {
        Self {
            world_from_base: Isometry3::identity(),
            stage: InsertionStage::fixed(),
            tool_radius: Envelope::DEFAULT_TOOL_RADIUS,
            max_excess: Envelope::DEFAULT_MAX_EXCESS,
        }
    }
}

/// A robot state: one bending angle per section (rad) and the stage position (mm). Built by
/// [`CollisionModel::state`], which checks it; use it with that model only.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    angles: Vec<f64>,
    stage: f64,
}

impl State {
    pub fn angles(&self) -> &[f64] {
        &self.angles
    }

    pub fn stage(&self) -> f64 {
        self.stage
    }

    /// The state a fraction `t` of the way from `a` to `b` (straight line in angles and stage);
    /// within limits whenever `a` and `b` are, the limits being a box.
    pub fn lerp(a: &Self, b: &Self, t: f64) -> Self {
        let angles = a.angles.iter().zip(&b.angles).map(|(x, y)| x + t * (y - x)).collect();
        Self { angles, stage: a.stage + t * (b.stage - a.stage) }
    }
}

/// What a robot or swab part is closest to.
#[derive(Debug, Clone, PartialEq)]
pub enum Other {
    /// A solid of the scene: its name and obstacle group.
    Obstacle { solid: Arc<str>, group: Arc<str> },
    /// Another robot or swab part (self-collision).
    Part(PartId),
}

/// A (part, other) pair.
#[derive(Debug, Clone, PartialEq)]
pub struct Pair {
    pub part: PartId,
    pub other: Other,
}

/// The clearance of a state, in mm.
#[derive(Debug, Clone, PartialEq)]
pub struct Clearance {
    /// Smallest signed distance (negative = penetration) over the pairs that must keep the
    /// margin: parts against solids not allowed by the table, and non-adjacent part pairs.
    /// `+∞` when there is no such pair. To a grown solid ([`AllowedContacts::grown`]) the
    /// distance is to the grown solid: its growth less.
    pub distance: f64,
    /// The pair at `distance`.
    pub closest: Option<Pair>,
    /// `distance ≥ margin` and no allowed pair penetrates beyond its allowance.
    pub margin_ok: bool,
    /// Some pair collides: `distance ≤ 0` or `allowed_slack < 0` (same as `in_collision`).
    pub collision: bool,
    /// The obstacle part of `distance`: parts against solids not allowed by the table.
    pub obstacle_distance: f64,
    /// The pair at `obstacle_distance`.
    pub obstacle_closest: Option<Pair>,
    /// The self-collision part of `distance`: non-adjacent parts. Even the straight
    /// cruciform robot has only 18 mm here (links 2 and 4 are 60 mm apart along the chain,
    /// less two 21 mm capsule caps).
    pub self_distance: f64,
    /// The pair at `self_distance`.
    pub self_closest: Option<Pair>,
    /// Smallest `allowance + signed distance` over allowed pairs (negative = penetrating
    /// beyond the allowance); `+∞` when nothing is allowed.
    pub allowed_slack: f64,
    /// The allowed pair at `allowed_slack`.
    pub allowed_closest: Option<Pair>,
}

/// One capsule of the posed robot (world frame, f32).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Cap {
    pub segment: Segment,
    pub radius: f32,
    /// Part row (see [`PartId::index`]).
    pub row: u16,
    pub aabb: Aabb,
}

/// The robot (and swab) at one state: capsules grouped by link, with boxes.
#[derive(Debug, Clone)]
pub(crate) struct Posed {
    pub caps: Vec<Cap>,
    /// Per link (0-based; the last is tool + swab): its box and capsule range.
    pub links: Vec<(Aabb, usize, usize)>,
    pub all: Aabb,
}

/// A node of the best-first clearance search: a lower bound and what it bounds (`level` 0, 1,
/// 2 from coarse to exact; `a`, `b` indices whose meaning depends on the level).
#[derive(Debug, Clone, Copy)]
struct Node {
    bound: f32,
    level: u8,
    a: u32,
    b: u32,
}

impl Node {
    #[inline]
    fn new(bound: f32, level: u8, a: usize, b: usize) -> Self {
        Self { bound, level, a: a as u32, b: b as u32 }
    }
}

// Ordered so that `BinaryHeap` (a max-heap) pops the smallest bound first.
impl PartialEq for Node {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for Node {}
impl PartialOrd for Node {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Node {
    fn cmp(&self, o: &Self) -> Ordering {
        o.bound.total_cmp(&self.bound)
    }
}

/// The collision model of one robot in one scene.
#[derive(Debug, Clone)]
pub struct CollisionModel {
    robot: Robot,
    envelope: Envelope,
    config: ModelConfig,
    world: World,
    /// The base in the platform's frame: the base rides on the platform, so
    /// `config.world_from_base` is `world_from_platform · platform_from_base`.
    platform_from_base: Isometry3<f64>,
    /// Link pairs checked for self-collision (links two or more apart).
    self_links: Vec<(usize, usize)>,
    /// Link (0-based) of each part row.
    link_of_row: Vec<usize>,
    /// Solids of each group.
    group_solids: Vec<Vec<usize>>,
}

impl CollisionModel {
    /// Builds the model of `robot` placed by `config` among the obstacles of `world`.
    pub fn new(robot: Robot, config: ModelConfig, world: World) -> Result<Self, CollisionError> {
        let envelope = Envelope::new(&robot, config.tool_radius, config.max_excess)?;
        let t = &config.world_from_base;
        if !(t.translation.vector.iter().all(|v| v.is_finite()) && t.rotation.coords.iter().all(|v| v.is_finite())) {
            return Err(CollisionError::BadParameter("world_from_base must be finite".into()));
        }
        let dof = robot.dof();
        let links = dof + 1;
        let self_links = (0..links).flat_map(|a| (a + 2..links).map(move |b| (a, b))).collect::<Vec<_>>();
        let link_of_row =
            (0..PartId::count(dof)).map(|r| PartId::from_index(r, dof).map_or(dof, |p| p.link(dof) - 1)).collect();
        let mut group_solids = vec![Vec::new(); world.group_count()];
        for i in 0..world.len() {
            group_solids[world.group_of(i)].push(i);
        }
        let platform_from_base = world.rig_poses().world_from_platform().inverse() * config.world_from_base;
        Ok(Self { robot, envelope, config, world, platform_from_base, self_links, link_of_row, group_solids })
    }

    /// Moves a rig of the world (see [`World::set_rig_pose`]); moving the platform moves the
    /// robot's base with it.
    pub fn set_rig_pose(&mut self, rig: Rig, world_from_rig: &Isometry3<f64>) -> Result<(), CollisionError> {
        self.world.set_rig_pose(rig, world_from_rig)?;
        if rig == Rig::PLATFORM {
            self.config.world_from_base = world_from_rig * self.platform_from_base;
        }
        Ok(())
    }

    /// Moves every rig of the world at once (see [`World::set_rig_poses`]), the robot's base
    /// with the whole platform.
    pub fn set_rig_poses(&mut self, rigs: &RigPoses) -> Result<(), CollisionError> {
        self.world.set_rig_poses(rigs)?;
        self.config.world_from_base = rigs.world_from_platform() * self.platform_from_base;
        Ok(())
    }

    /// Gives the solids of `rig` new shapes (see [`World::reshape_rig`]).
    pub fn reshape_rig(&mut self, rig: Rig, solids: &[crate::geometry::Solid]) -> Result<(), CollisionError> {
        self.world.reshape_rig(rig, solids)
    }

    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    pub fn envelope(&self) -> &Envelope {
        &self.envelope
    }

    pub fn world(&self) -> &World {
        &self.world
    }

    pub fn config(&self) -> &ModelConfig {
        &self.config
    }

    pub fn dof(&self) -> usize {
        self.robot.dof()
    }

    /// A checked state: one finite angle per section within its limit, stage within travel.
    pub fn state(&self, angles: &[f64], stage: f64) -> Result<State, CollisionError> {
        self.robot.check_angles(angles)?;
        let (min, max) = self.config.stage.range();
        if !(stage.is_finite() && stage >= min && stage <= max) {
            return Err(CollisionError::StageOutOfRange { stage, min, max });
        }
        Ok(State { angles: angles.to_vec(), stage })
    }

    /// The allowed-contact table of a step, resolved against this model's world.
    pub fn allowed_contacts(
        &self,
        margin: f64,
        entries: Vec<AllowedContact>,
    ) -> Result<AllowedContacts, CollisionError> {
        AllowedContacts::new(&self.world, self.dof(), margin, entries)
    }

    /// The base frame at stage position `stage`: `world_from_base · Translation(direction · stage)`.
    pub fn world_from_base_at(&self, stage: f64) -> Isometry3<f64> {
        self.config.world_from_base * Translation3::from(self.config.stage.direction().into_inner() * stage)
    }

    /// The capsules of the robot and the attached swab at `state`, in the world frame (f64).
    pub fn capsules(&self, state: &State, attached: Option<&Swab>) -> Vec<BodyCapsule> {
        let w = self.world_from_base_at(state.stage);
        let mut out = self.envelope.capsules(&state.angles, &w);
        if let Some(swab) = attached {
            let tool = w * self.tip_frame_from_base(&state.angles) * self.envelope.tip_from_tool();
            for ((a, b, radius), part) in swab.capsules_in_tool().into_iter().zip([PartId::SwabShaft, PartId::SwabTip])
            {
                out.push(BodyCapsule { part, a: tool * a, b: tool * b, radius });
            }
        }
        out
    }

    fn tip_frame_from_base(&self, angles: &[f64]) -> Isometry3<f64> {
        self.envelope.for_each_capsule(angles, &Isometry3::identity(), |_, _, _, _| {})
    }

    /// Poses the capsules of the robot and the swab in the world frame.
    pub(crate) fn pose(&self, state: &State, attached: Option<&Swab>) -> Posed {
        let dof = self.dof();
        let n = self.envelope.capsule_count() + 2;
        let mut caps = Vec::with_capacity(n);
        let mut push = |part: PartId, a: Vector3<f64>, b: Vector3<f64>, r: f64| {
            let (a, b, r) = (to_vec(&a), to_vec(&b), r as f32);
            caps.push(Cap {
                segment: Segment::new(a, b),
                radius: r,
                row: part.index(dof) as u16,
                aabb: Aabb::of_capsule(a, b, r),
            });
        };
        let w = self.world_from_base_at(state.stage);
        let tip = self.envelope.for_each_capsule(&state.angles, &w, &mut push);
        if let Some(swab) = attached {
            let tool = tip * self.envelope.tip_from_tool();
            for ((a, b, r), part) in swab.capsules_in_tool().into_iter().zip([PartId::SwabShaft, PartId::SwabTip]) {
                push(part, (tool * a).coords, (tool * b).coords, r);
            }
        }
        // Capsules come in chain order, so each link is a contiguous range.
        let mut links = vec![(Aabb::EMPTY, 0, 0); dof + 1];
        let mut all = Aabb::EMPTY;
        let mut start = 0;
        for (link, slot) in links.iter_mut().enumerate() {
            let mut end = start;
            let mut b = Aabb::EMPTY;
            while end < caps.len() && self.link_of_row[caps[end].row as usize] == link {
                b = b.union(&caps[end].aabb);
                end += 1;
            }
            *slot = (b, start, end);
            all = all.union(&b);
            start = end;
        }
        Posed { caps, links, all }
    }

    /// Whether any pair collides at `state`: a pair not in `allowed` with signed distance ≤ 0
    /// (robot or swab part against a solid, or two non-adjacent parts), or an allowed pair
    /// penetrating beyond its allowance.
    pub fn in_collision(&self, state: &State, attached: Option<&Swab>, allowed: &AllowedContacts) -> bool {
        debug_assert!(allowed.belongs_to(&self.world), "allowed contacts resolved against another world");
        let posed = self.pose(state, attached);
        self.violates(&posed, allowed, 0.0, false)
    }

    /// Whether every pair not in `allowed` keeps the margin (signed distance ≥ margin) and no
    /// allowed pair penetrates beyond its allowance.
    pub fn keeps_margin(&self, state: &State, attached: Option<&Swab>, allowed: &AllowedContacts) -> bool {
        debug_assert!(allowed.belongs_to(&self.world), "allowed contacts resolved against another world");
        let posed = self.pose(state, attached);
        !self.violates(&posed, allowed, allowed.margin() as f32, true)
    }

    /// Some pair is closer than `gap` (`strict`: d < gap, else d ≤ gap), or an allowed pair
    /// penetrates beyond its allowance.
    fn violates(&self, posed: &Posed, allowed: &AllowedContacts, gap: f32, strict: bool) -> bool {
        let hit = |d: f32, t: f32| if strict { d < t } else { d <= t };
        let world = &self.world;
        for o in 0..world.len() {
            let ob = world.aabb(o);
            // A grown solid (a pair not in the table) is `grow` nearer: the boxes widen by it.
            let grow = allowed.growth(o);
            let reach = gap + grow;
            if !posed.all.within(ob, reach) {
                continue;
            }
            let group = world.group_of(o);
            for &(lb, start, end) in &posed.links {
                if !lb.within(ob, reach) {
                    continue;
                }
                for cap in &posed.caps[start..end] {
                    match allowed.allowance(cap.row as usize, group) {
                        None => {
                            if cap.aabb.within(ob, reach)
                                && world.within(o, &cap.segment, cap.radius + grow, gap, strict)
                            {
                                return true;
                            }
                        }
                        Some(p) => {
                            // Boxes apart: d > 0 ≥ −p, so only overlapping boxes can exceed it.
                            if cap.aabb.within(ob, 0.0)
                                && world.contact_distance_below(o, &cap.segment, cap.radius, -p) < -p
                            {
                                return true;
                            }
                        }
                    }
                }
            }
        }
        for &(la, lb) in &self.self_links {
            let (ba, sa, ea) = posed.links[la];
            let (bb, sb, eb) = posed.links[lb];
            if !ba.within(&bb, gap) {
                continue;
            }
            for ca in &posed.caps[sa..ea] {
                if !ca.aabb.within(&bb, gap) {
                    continue;
                }
                for cb in &posed.caps[sb..eb] {
                    if ca.aabb.within(&cb.aabb, gap)
                        && hit(
                            distance_segment_segment(&Pose::IDENTITY, &ca.segment, &cb.segment),
                            ca.radius + cb.radius + gap,
                        )
                    {
                        return true;
                    }
                }
            }
        }
        false
    }

    /// The clearance of `state` (see [`Clearance`] and [`AllowedContacts`] for which pairs
    /// count). Distances are exact for the capsule model against convex solids, to f32 and
    /// parry's GJK/EPA precision (≈ 1e-4 mm).
    pub fn clearance(&self, state: &State, attached: Option<&Swab>, allowed: &AllowedContacts) -> Clearance {
        debug_assert!(allowed.belongs_to(&self.world), "allowed contacts resolved against another world");
        let posed = self.pose(state, attached);
        self.clearance_of(&posed, allowed)
    }

    /// The smallest signed distance (mm, negative = penetration) from the tool and the held
    /// swab (the last link's capsules) to the solids riding `rig` (e.g. [`Rig::Head`]), exact
    /// within `(enough, beyond)`: `beyond` when every such solid is at least that far (and when
    /// the rig has none), and some distance ≤ `enough` as soon as one is found (a caller to whom
    /// every distance up to `enough` means the same stops there). Solids are searched nearest
    /// box first, so a far tool costs no exact query.
    pub fn tool_distance_to(&self, state: &State, attached: Option<&Swab>, rig: Rig, enough: f64, beyond: f64) -> f64 {
        self.tool_distance_bounds(state, attached, rig, enough, beyond).0
    }

    /// [`Self::tool_distance_to`] and a lower bound on the exact distance: the value itself
    /// within `(enough, beyond)`, −∞ at or below `enough` (the value is then a pair's distance,
    /// an upper bound), and at `beyond` the least of `beyond` and the boxes' bounds (at least
    /// `beyond`; more when no solid's box came that near).
    pub fn tool_distance_bounds(
        &self,
        state: &State,
        attached: Option<&Swab>,
        rig: Rig,
        enough: f64,
        beyond: f64,
    ) -> (f64, f64) {
        // Only the tool's and the swab's capsules: posing the whole body would cost more than
        // the search when the tool is far.
        let w = self.world_from_base_at(state.stage);
        let tip = w * self.tip_frame_from_base(&state.angles);
        let tool = tip * self.envelope.tip_from_tool();
        let mut caps: Vec<(Segment, f32, Aabb)> = Vec::with_capacity(3);
        let mut push = |a: Vector3<f64>, b: Vector3<f64>, r: f64| {
            let (a, b, r) = (to_vec(&a), to_vec(&b), r as f32);
            caps.push((Segment::new(a, b), r, Aabb::of_capsule(a, b, r)));
        };
        if self.envelope.tool_reach() > 0.0 {
            push(tip.translation.vector, tool.translation.vector, self.envelope.tool_radius());
        }
        if let Some(swab) = attached {
            for (a, b, r) in swab.capsules_in_tool() {
                push((tool * a).coords, (tool * b).coords, r);
            }
        }
        let Some(tool_box) = caps.iter().map(|c| c.2).reduce(|a, b| a.union(&b)) else {
            return (beyond, f64::INFINITY);
        };
        let world = &self.world;
        let mut best = beyond as f32;
        // The least box bound of the solids left out (all of them when none is near).
        let mut far = f32::INFINITY;
        let mut near: Vec<(f32, usize)> = (0..world.len())
            .filter(|&o| world.solid_rig(o) == Some(rig))
            .map(|o| (tool_box.signed_lower_bound(world.aabb(o)), o))
            .filter(|(bound, _)| {
                let keep = *bound < best;
                if !keep {
                    far = far.min(*bound);
                }
                keep
            })
            .collect();
        let none_near = near.is_empty();
        near.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let enough = enough as f32;
        for (bound, o) in near {
            if bound >= best || best <= enough {
                break;
            }
            let ob = world.aabb(o);
            for (segment, radius, aabb) in &caps {
                if aabb.signed_lower_bound(ob) < best {
                    best = best.min(world.signed_distance(o, segment, *radius));
                }
            }
        }
        let value = f64::from(best).min(beyond);
        let lower = if best <= enough {
            f64::NEG_INFINITY
        } else if value < beyond {
            value
        } else if none_near {
            f64::from(far).max(beyond)
        } else {
            beyond
        };
        (value, lower)
    }

    pub(crate) fn clearance_of(&self, posed: &Posed, allowed: &AllowedContacts) -> Clearance {
        let world = &self.world;
        let caps = &posed.caps;
        // Obstacles, best first: solids by the lower bound to the whole robot's box, then
        // (solid, link), then (solid, capsule), each expanded only while its bound is below
        // the best distance found; the first bound at or above it ends the search.
        // A grown solid's distances are `growth` less (allowed pairs excepted, below).
        let mut heap: BinaryHeap<Node> = (0..world.len())
            .map(|o| Node::new(posed.all.signed_lower_bound(world.aabb(o)) - allowed.growth(o), 0, o, 0))
            .collect();
        let mut obs = (f32::INFINITY, usize::MAX, usize::MAX);
        while let Some(n) = heap.pop() {
            if n.bound >= obs.0 {
                break;
            }
            let (o, i) = (n.a as usize, n.b as usize);
            let ob = world.aabb(o);
            let grow = allowed.growth(o);
            match n.level {
                0 => {
                    for (l, (lb, start, end)) in posed.links.iter().enumerate() {
                        if start < end {
                            let b = lb.signed_lower_bound(ob) - grow;
                            if b < obs.0 {
                                heap.push(Node::new(b, 1, o, l));
                            }
                        }
                    }
                }
                1 => {
                    let (_, start, end) = posed.links[i];
                    let group = world.group_of(o);
                    for (c, cap) in caps.iter().enumerate().take(end).skip(start) {
                        if allowed.allowance(cap.row as usize, group).is_none() {
                            let b = (cap.aabb.signed_lower_bound(ob) - grow).max(world.lower_bound(
                                o,
                                &cap.segment,
                                cap.radius + grow,
                            ));
                            if b < obs.0 {
                                heap.push(Node::new(b, 2, o, c));
                            }
                        }
                    }
                }
                _ => {
                    let cap = &caps[i];
                    let d = world.signed_distance_below(o, &cap.segment, cap.radius + grow, obs.0);
                    if d < obs.0 {
                        obs = (d, i, o);
                    }
                }
            }
        }
        // Self-collision pairs, best first the same way: (link, link), (capsule, link),
        // (capsule, capsule).
        heap.clear();
        heap.extend(
            self.self_links
                .iter()
                .map(|&(la, lb)| Node::new(posed.links[la].0.signed_lower_bound(&posed.links[lb].0), 0, la, lb)),
        );
        let mut own = (f32::INFINITY, usize::MAX, usize::MAX);
        while let Some(n) = heap.pop() {
            if n.bound >= own.0 {
                break;
            }
            let (i, j) = (n.a as usize, n.b as usize);
            match n.level {
                0 => {
                    let (_, sa, ea) = posed.links[i];
                    let bb = &posed.links[j].0;
                    for (a, ca) in caps.iter().enumerate().take(ea).skip(sa) {
                        let b = ca.aabb.signed_lower_bound(bb);
                        if b < own.0 {
                            heap.push(Node::new(b, 1, a, j));
                        }
                    }
                }
                1 => {
                    let (_, sb, eb) = posed.links[j];
                    let ca = &caps[i];
                    for (b, cb) in caps.iter().enumerate().take(eb).skip(sb) {
                        let bound = ca.aabb.signed_lower_bound(&cb.aabb);
                        if bound < own.0 {
                            heap.push(Node::new(bound, 2, i, b));
                        }
                    }
                }
                _ => {
                    let (ca, cb) = (&caps[i], &caps[j]);
                    let d = distance_segment_segment(&Pose::IDENTITY, &ca.segment, &cb.segment) - ca.radius - cb.radius;
                    if d < own.0 {
                        own = (d, i, j);
                    }
                }
            }
        }
        // Allowed pairs: slack = allowance + signed distance.
        let mut slack = (f32::INFINITY, usize::MAX, usize::MAX);
        if !allowed.is_empty() {
            for (c, cap) in caps.iter().enumerate() {
                for &(g, p) in allowed.of_part(cap.row as usize) {
                    for &o in &self.group_solids[g] {
                        if cap.aabb.signed_lower_bound(world.aabb(o)) + p >= slack.0 {
                            continue;
                        }
                        let s = world.contact_distance_below(o, &cap.segment, cap.radius, slack.0 - p) + p;
                        if s < slack.0 {
                            slack = (s, c, o);
                        }
                    }
                }
            }
        }
        let dof = self.dof();
        let part = |c: usize| PartId::from_index(caps[c].row as usize, dof).unwrap_or(PartId::Tool);
        let obstacle_pair = |c: usize, o: usize| {
            let (solid, group) = world.names(o);
            Pair { part: part(c), other: Other::Obstacle { solid, group } }
        };
        let obstacle_closest = (obs.1 != usize::MAX).then(|| obstacle_pair(obs.1, obs.2));
        let self_closest = (own.1 != usize::MAX).then(|| Pair { part: part(own.1), other: Other::Part(part(own.2)) });
        let (distance, closest) =
            if obs.0 <= own.0 { (obs.0, obstacle_closest.clone()) } else { (own.0, self_closest.clone()) };
        let allowed_closest = (slack.1 != usize::MAX).then(|| obstacle_pair(slack.1, slack.2));
        let (distance, allowed_slack) = (f64::from(distance), f64::from(slack.0));
        Clearance {
            distance,
            closest,
            margin_ok: distance >= allowed.margin() && allowed_slack >= 0.0,
            collision: distance <= 0.0 || allowed_slack < 0.0,
            obstacle_distance: f64::from(obs.0),
            obstacle_closest,
            self_distance: f64::from(own.0),
            self_closest,
            allowed_slack,
            allowed_closest,
        }
    }
}
