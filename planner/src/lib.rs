//! Collision model, scene geometry, sampling planners, smoothing and time scaling.

pub mod geometry;
