//! Collision model, scene geometry, sampling planners, smoothing and time scaling.

pub mod collision;
pub mod geometry;
pub mod pipeline;
pub mod sampling;
pub mod scene;
pub mod smoothing;
pub mod space;
pub mod timing;
pub mod validity;
