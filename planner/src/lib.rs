//! Collision model, scene geometry, sampling planners, smoothing and time scaling.

pub mod collision;
pub mod geometry;
pub mod scene;
