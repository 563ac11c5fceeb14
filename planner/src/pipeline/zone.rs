//! The "in the mouth" zone where the swab tip's speed is capped.
//!
//! Chosen shape: a capsule around the mouth corridor, from `front` mm in front of the mouth
//! opening's centre to the posterior wall, of radius `radius`. The default radius (30 mm) is
//! about the half-diagonal of the default 45 × 40 mm opening, so the whole oral cavity the
//! corridor crosses is inside; the 20 mm in front of the lips make the tip slow down before it
//! enters, not at the lips.

use nalgebra::{Point3, Vector3};

use crate::scene::HeadLandmarks;

/// Default radius of the zone around the corridor axis (mm).
pub const DEFAULT_ZONE_RADIUS: f64 = 30.0;
/// Default length of the zone in front of the mouth centre (mm).
pub const DEFAULT_ZONE_FRONT: f64 = 20.0;

/// A capsule zone.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MouthZone {
    /// Axis end outside the mouth.
    pub a: Point3<f64>,
    /// Axis end at the posterior wall.
    pub b: Point3<f64>,
    pub radius: f64,
}

impl MouthZone {
    /// The zone of a head's landmarks.
    pub fn new(landmarks: &HeadLandmarks, front: f64, radius: f64) -> Self {
        Self { a: landmarks.corridor_point(-front), b: landmarks.corridor_point(landmarks.corridor_length), radius }
    }

    /// The default zone (see the module documentation).
    pub fn from_landmarks(landmarks: &HeadLandmarks) -> Self {
        Self::new(landmarks, DEFAULT_ZONE_FRONT, DEFAULT_ZONE_RADIUS)
    }

    /// Distance of `p` from the zone's axis segment (mm).
    pub fn axis_distance(&self, p: &Point3<f64>) -> f64 {
        let ab: Vector3<f64> = self.b - self.a;
        let len2 = ab.norm_squared();
        let t = if len2 > 0.0 { ((p - self.a).dot(&ab) / len2).clamp(0.0, 1.0) } else { 0.0 };
        (p - (self.a + ab * t)).norm()
    }

    pub fn contains(&self, p: &Point3<f64>) -> bool {
        self.axis_distance(p) <= self.radius
    }
}
