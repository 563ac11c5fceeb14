//! The collision model: robot body envelope, attached swab, queries and the certified motion check.
//!
//! Where to look:
//! - [`envelope`]: the robot body as capsules over chords of each arc, with the proven bound;
//! - [`parts`]: the named robot and swab parts and which pairs count as adjacent;
//! - `swab`: the swab's shaft and tip capsules once it is grasped;
//! - `world`: the obstacle set (the only place scene solids become parry shapes);
//! - `segment_triangle`: a segment's distance to a triangle in closed form (a head mesh's leaf test);
//! - `allowed`: per-step allowed contacts and the margin;
//! - `model`: the collision model ([`CollisionModel`]), its states, `in_collision`, `keeps_margin` and `clearance`;
//! - `displacement`: how far any robot or swab point can move between two states (and the tool's and the
//!   swab's tighter bound);
//! - `motion`: the certified (clearance-stepped) motion check, and chains of motions sharing their ends (`MotionChain`);
//! - `scene_model`: the model of a loaded scene.
//!
//! Units: millimetres and radians. Public types use nalgebra `f64`; parry3d (glam `f32`) is
//! used inside `world` and `model` only. f32 rounding of coordinates of a few hundred mm
//! is about 3e-5 mm, and parry's GJK/EPA tolerances are of order 1e-4 mm: the margin of
//! [`AllowedContacts`] must cover this (any margin ≥ 0.01 mm does).

mod allowed;
mod displacement;
pub mod envelope;
mod model;
mod motion;
pub mod parts;
mod scene_model;
mod segment_triangle;
mod swab;
pub(crate) mod world;

pub use allowed::{AllowedContact, AllowedContacts};
pub use displacement::{tip_rigid_capsules, DisplacementBound};
pub use envelope::{BodyCapsule, Envelope};
pub use model::{Clearance, CollisionModel, InsertionStage, ModelConfig, Other, Pair, State};
pub use motion::{FailureReason, MotionChain, MotionCheck, MotionFailure, MotionOptions};
pub use parts::PartId;
pub use scene_model::{pair_names, SceneCollision};
pub use swab::Swab;
pub use world::{RidingContact, World};

use kinematics::KinematicsError;
use thiserror::Error;

/// Why a triangle mesh cannot be a solid of the collision model.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MeshSolidError {
    #[error("the mesh has no triangles")]
    NoTriangles,
    #[error("mesh vertices must be finite")]
    NotFinite,
    #[error("triangle {triangle:?} refers to a vertex beyond the {vertices} given")]
    VertexIndex { triangle: [u32; 3], vertices: usize },
    #[error("the mesh is not closed and consistently oriented (edge {a}-{b}); a solid needs a closed surface")]
    NotClosed { a: u32, b: u32 },
    #[error("the mesh encloses no volume")]
    NoVolume,
    #[error("parry rejected the mesh: {0:?}")]
    Rejected(#[source] parry3d::shape::TriMeshBuilderError),
    #[error("parry rejected the mesh topology: {0:?}")]
    Topology(#[source] parry3d::shape::TopologyError),
}

/// What is wrong with an input of the collision model.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CollisionError {
    #[error("solid `{name}`: {what}")]
    BadSolid { name: String, what: String },
    /// A triangle-mesh solid that is not a closed, oriented surface parry accepts.
    #[error("solid `{name}`: {source}")]
    BadMesh {
        name: String,
        #[source]
        source: MeshSolidError,
    },
    #[error("two solids are named `{0}`; solid names must be unique")]
    DuplicateSolid(String),
    #[error("unknown part `{name}`: expected section1..section{dof}, connector1..connector{dof}, tool, swab_shaft or swab_tip")]
    UnknownPart { name: String, dof: usize },
    #[error("allowed contact {index} ({part}): the scene has no obstacle group `{group}`")]
    UnknownGroup { index: usize, part: String, group: String },
    #[error("allowed contact {index} ({part} / {group}): {what}")]
    BadAllowance { index: usize, part: String, group: String, what: String },
    #[error("swab: {0}")]
    BadSwab(String),
    #[error("{0}")]
    BadParameter(String),
    #[error("the stage position {stage} mm is outside its travel [{min}, {max}] mm")]
    StageOutOfRange { stage: f64, min: f64, max: f64 },
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
}
