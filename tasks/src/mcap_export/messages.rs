//! The JSON messages of the export: the Foxglove types used (field names and nesting as in
//! Foxglove's JSON schemas, every field they mark required present) and swabplan's own.
//!
//! Geometry is in metres here: the conversions from the planner's millimetres live in
//! [`Vector3::from_mm`] and [`Pose::from_mm`], nowhere else. They round to [`GEOMETRY_STEP`]
//! (1 µm, quaternion components to 1e-6): far below what a display shows, and 6 decimals
//! instead of 17 digits per number make the file about three times smaller once compressed.

use nalgebra::{Isometry3, Point3, UnitQuaternion};
use serde::Serialize;

/// Millimetres to metres.
pub const M_PER_MM: f64 = 1e-3;

/// The resolution of geometry in the file: 1 µm for lengths (m); quaternion components are
/// rounded to the same step (a rotation error below 1e-6 rad, under 1 µm at the robot's 0.3 m).
pub const GEOMETRY_STEP: f64 = 1.0 / GEOMETRY_PER_M;
const GEOMETRY_PER_M: f64 = 1e6;

/// `v` rounded to [`GEOMETRY_STEP`] (a negative zero made positive, so it prints `0`).
pub fn round_geometry(v: f64) -> f64 {
    // Divided by the step's inverse (an exact 1e6), so that the result is the double nearest
    // k µm and prints with at most 6 decimals.
    (v * GEOMETRY_PER_M).round() / GEOMETRY_PER_M + 0.0
}

/// foxglove `time`: seconds and nanoseconds since the export's epoch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Time {
    pub sec: u32,
    pub nsec: u32,
}

impl Time {
    /// From nanoseconds; `None` past the u32 seconds the schema allows (year 2106).
    pub fn from_ns(ns: u64) -> Option<Self> {
        let sec = u32::try_from(ns / 1_000_000_000).ok()?;
        Some(Self { sec, nsec: (ns % 1_000_000_000) as u32 })
    }
}

/// foxglove `duration`; only zero is used (entities stay until replaced or deleted).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Duration {
    pub sec: i32,
    pub nsec: u32,
}

impl Duration {
    pub const FOREVER: Self = Self { sec: 0, nsec: 0 };
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Vector3 {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

impl Vector3 {
    /// Metres, rounded to [`GEOMETRY_STEP`].
    pub fn new(x: f64, y: f64, z: f64) -> Self {
        Self { x: round_geometry(x), y: round_geometry(y), z: round_geometry(z) }
    }

    /// A position or length in millimetres, as metres.
    pub fn from_mm(v: &nalgebra::Vector3<f64>) -> Self {
        Self::new(v.x * M_PER_MM, v.y * M_PER_MM, v.z * M_PER_MM)
    }

    pub fn point_from_mm(p: &Point3<f64>) -> Self {
        Self::from_mm(&p.coords)
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Quaternion {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub w: f64,
}

impl Quaternion {
    pub fn from_unit(q: &UnitQuaternion<f64>) -> Self {
        let c = q.coords; // nalgebra stores [i, j, k, w]
        let r = round_geometry;
        Self { x: r(c.x), y: r(c.y), z: r(c.z), w: r(c.w) }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Pose {
    pub position: Vector3,
    pub orientation: Quaternion,
}

impl Pose {
    /// A pose whose translation is in millimetres.
    pub fn from_mm(iso: &Isometry3<f64>) -> Self {
        Self { position: Vector3::from_mm(&iso.translation.vector), orientation: Quaternion::from_unit(&iso.rotation) }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Color {
    pub r: f64,
    pub g: f64,
    pub b: f64,
    pub a: f64,
}

impl Color {
    pub const fn rgba(r: f64, g: f64, b: f64, a: f64) -> Self {
        Self { r, g, b, a }
    }
}

/// foxglove.FrameTransform: the child frame's pose in the parent frame.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrameTransform {
    pub timestamp: Time,
    pub parent_frame_id: String,
    pub child_frame_id: String,
    pub translation: Vector3,
    pub rotation: Quaternion,
}

/// foxglove.FrameTransforms (`/tf`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrameTransforms {
    pub transforms: Vec<FrameTransform>,
}

/// foxglove.PoseInFrame (`/tool`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PoseInFrame {
    pub timestamp: Time,
    pub frame_id: String,
    pub pose: Pose,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KeyValuePair {
    pub key: String,
    pub value: String,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CubePrimitive {
    pub pose: Pose,
    pub size: Vector3,
    pub color: Color,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpherePrimitive {
    pub pose: Pose,
    /// Diameters along x, y, z.
    pub size: Vector3,
    pub color: Color,
}

/// A cylinder along its pose's z, `size` its bounding box.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CylinderPrimitive {
    pub pose: Pose,
    pub size: Vector3,
    pub bottom_scale: f64,
    pub top_scale: f64,
    pub color: Color,
}

/// foxglove.LinePrimitive; `type` 0 is a line strip.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinePrimitive {
    #[serde(rename = "type")]
    pub kind: u8,
    pub pose: Pose,
    pub thickness: f64,
    pub scale_invariant: bool,
    pub points: Vec<Vector3>,
    pub color: Color,
    pub colors: Vec<Color>,
    pub indices: Vec<u32>,
}

/// foxglove.TriangleListPrimitive: every three points (or indices) a triangle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TriangleListPrimitive {
    pub pose: Pose,
    pub points: Vec<Vector3>,
    pub color: Color,
    pub colors: Vec<Color>,
    pub indices: Vec<u32>,
}

/// The primitive kinds this export never draws; their arrays are required, so they are
/// serialized empty.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum Unused {}

/// foxglove.SceneEntity.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SceneEntity {
    pub timestamp: Time,
    pub frame_id: String,
    pub id: String,
    pub lifetime: Duration,
    pub frame_locked: bool,
    pub metadata: Vec<KeyValuePair>,
    pub arrows: Vec<Unused>,
    pub cubes: Vec<CubePrimitive>,
    pub spheres: Vec<SpherePrimitive>,
    pub cylinders: Vec<CylinderPrimitive>,
    pub lines: Vec<LinePrimitive>,
    pub triangles: Vec<TriangleListPrimitive>,
    pub texts: Vec<Unused>,
    pub models: Vec<Unused>,
}

impl SceneEntity {
    /// An empty entity that stays until replaced (lifetime 0).
    pub fn new(timestamp: Time, frame_id: &str, id: &str) -> Self {
        Self {
            timestamp,
            frame_id: frame_id.to_string(),
            id: id.to_string(),
            lifetime: Duration::FOREVER,
            frame_locked: false,
            metadata: Vec::new(),
            arrows: Vec::new(),
            cubes: Vec::new(),
            spheres: Vec::new(),
            cylinders: Vec::new(),
            lines: Vec::new(),
            triangles: Vec::new(),
            texts: Vec::new(),
            models: Vec::new(),
        }
    }

    pub fn with_metadata(mut self, key: &str, value: &str) -> Self {
        self.metadata.push(KeyValuePair { key: key.to_string(), value: value.to_string() });
        self
    }
}

/// foxglove.SceneEntityDeletion; `type` 0 deletes the entity of that id.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SceneEntityDeletion {
    pub timestamp: Time,
    #[serde(rename = "type")]
    pub kind: u8,
    pub id: String,
}

impl SceneEntityDeletion {
    pub fn matching_id(timestamp: Time, id: &str) -> Self {
        Self { timestamp, kind: 0, id: id.to_string() }
    }
}

/// foxglove.SceneUpdate (`/scene`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SceneUpdate {
    pub deletions: Vec<SceneEntityDeletion>,
    pub entities: Vec<SceneEntity>,
}

/// swabplan.Angles (`/robot/angles`): the joint-space state of one schedule row. Joint-space
/// values keep the schedule's units (named in the field) so they read like the CSV.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Angles {
    pub timestamp: Time,
    /// The procedure step of the row ("" when the schedule has none).
    pub step: String,
    /// `section1`...: one per angle.
    pub names: Vec<String>,
    pub angles_rad: Vec<f64>,
    pub angles_deg: Vec<f64>,
    /// The insertion stage position; 0 when the scene has no stage.
    pub stage_mm: f64,
}

/// swabplan.Cables (`/robot/cables`): every cable's length, in the robot file's order.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Cables {
    pub timestamp: Time,
    pub step: String,
    pub names: Vec<String>,
    pub lengths_mm: Vec<f64>,
}

/// swabplan.Contact (`/swab/contact`): one contact tick, as a row of contacts.csv.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ContactMessage {
    pub timestamp: Time,
    pub stroke: usize,
    pub region: &'static str,
    pub press_mm: f64,
    pub force_n: f64,
    pub abort_force_n: f64,
}

/// swabplan.Event (`/events`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EventMessage {
    pub timestamp: Time,
    pub name: String,
    pub detail: String,
}

/// swabplan.Phase (`/phase`): the phase the schedule's rows are in, at each change and with
/// each sending of the static scene.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PhaseMessage {
    pub timestamp: Time,
    /// The row's phase as in schedule.csv's `step` column (`grasp_lift`, `break_handle`...).
    pub phase: String,
    /// The task step it belongs to (`grasp`...; "" for an abort's legs and `start`).
    pub step: String,
    /// Since when (s from the start) the rows are in this phase.
    pub since_s: f64,
}

/// swabplan.Clearance (`/clearance`): the smallest certified clearance over the motion that
/// ends at a row, as `swabplan validate` measures it, and the margin that motion must keep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClearanceMessage {
    pub timestamp: Time,
    pub step: String,
    pub clearance_mm: f64,
    pub margin_mm: f64,
}

/// swabplan.TipSpeed (`/swab/tip_speed`): the speed of the held part's far end (the tool's
/// origin when nothing is held) over the motion ending at a row, and whether the mouth zone's
/// cap applies to it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TipSpeedMessage {
    pub timestamp: Time,
    pub step: String,
    pub speed_mm_s: f64,
    pub in_mouth_zone: bool,
    pub cap_mm_s: f64,
}
