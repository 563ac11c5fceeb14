//! Motion planning for the cruciform continuum robot in a scene: scene files, collisions,
//! sampling planners, smoothing and time scaling. The whole procedure is planned by the `tasks`
//! crate (`tasks::Planner`); this crate plans and certifies single motions.
//!
//! Where to look (cable lengths and the robot itself are in the `kinematics` crate):
//! - [`scene`]: scene files, their loader ([`load_scene`] → [`Scene`]) and the head model;
//! - [`geometry`]: solids in the world frame, the movable [`Rig`]s they belong to and the
//!   platform's [`Adjustment`]s a platform rig [`Rides`];
//! - [`collision`]: **collision checks** — the body envelope, clearance, the certified motion
//!   check, and [`SceneCollision`], the model of a loaded scene;
//! - [`space`]: the planning space (angles and stage position, bounds, metric);
//! - [`validity`]: the collision model as the samplers' validity checker;
//! - [`sampling`]: RRT-Connect, RRT* and the lazy PRM (with its roadmap files);
//! - [`smoothing`]: shortcutting and **the smoothing QP** in certified boxes (`smoothing::qp`);
//! - [`timing`]: time scaling under cable, stage and swab-tip limits;
//! - [`pipeline`]: one motion end to end ([`plan_motion`]): resolve, plan, smooth, time, prove.
//!
//! A module in `code` rather than a link is private: its public types are re-exported where
//! the list names them.

pub mod collision;
pub mod geometry;
pub mod pipeline;
pub mod sampling;
pub mod scene;
pub mod smoothing;
pub mod space;
pub mod timing;
pub mod validity;

pub use collision::{Clearance, CollisionError, CollisionModel, SceneCollision, State, World};
pub use geometry::{Adjustment, Rides, Rig, RigPoses, Shape, Solid};
pub use pipeline::{plan_motion, MotionRequest, PlanFailure};
pub use scene::{load_scene, parse_scene, Scene};
pub use space::{Config, PlanningSpace};
pub use timing::Trajectory;
