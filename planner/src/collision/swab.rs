//! The swab once grasped: a shaft capsule and a tip capsule, fixed in the tool frame.
//!
//! Swab frame: origin at the handle end, z along the shaft toward the tip. Along z the shaft
//! spans `[0, length − tip_length]` and the tip `[length − tip_length, length]`. The shaft
//! capsule's segment is the shaft's axis over that span (its caps reach `shaft_radius` past each
//! end, covering a flat-ended shaft); the tip capsule spans exactly the tip's length (a rounded
//! foam tip of `tip_radius` fits inside), or is a ball when `tip_length < 2 tip_radius`.

use nalgebra::{Isometry3, Point3};

use super::CollisionError;

/// A swab held by the tool.
#[derive(Debug, Clone, PartialEq)]
pub struct Swab {
    tool_from_swab: Isometry3<f64>,
    length: f64,
    shaft_radius: f64,
    tip_radius: f64,
    tip_length: f64,
}

impl Swab {
    /// A swab of overall `length` (handle end to tip end, mm) grasped at `tool_from_swab`.
    pub fn new(
        tool_from_swab: Isometry3<f64>,
        length: f64,
        shaft_radius: f64,
        tip_radius: f64,
        tip_length: f64,
    ) -> Result<Self, CollisionError> {
        let positive = |v: f64, what: &str| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(CollisionError::BadSwab(format!("{what} must be a positive number of mm, got {v}")))
            }
        };
        positive(length, "length")?;
        positive(shaft_radius, "shaft_radius")?;
        positive(tip_radius, "tip_radius")?;
        positive(tip_length, "tip_length")?;
        if tip_length > length {
            return Err(CollisionError::BadSwab(format!(
                "tip_length {tip_length} mm is longer than the swab ({length} mm)"
            )));
        }
        let t = tool_from_swab.translation.vector;
        if !(t.iter().all(|v| v.is_finite()) && tool_from_swab.rotation.coords.iter().all(|v| v.is_finite())) {
            return Err(CollisionError::BadSwab("tool_from_swab must be finite".into()));
        }
        Ok(Self { tool_from_swab, length, shaft_radius, tip_radius, tip_length })
    }

    pub fn tool_from_swab(&self) -> &Isometry3<f64> {
        &self.tool_from_swab
    }

    pub fn length(&self) -> f64 {
        self.length
    }

    pub fn shaft_radius(&self) -> f64 {
        self.shaft_radius
    }

    pub fn tip_radius(&self) -> f64 {
        self.tip_radius
    }

    pub fn tip_length(&self) -> f64 {
        self.tip_length
    }

    /// The shaft capsule (segment end points in the swab frame, radius).
    pub fn shaft_in_swab(&self) -> (Point3<f64>, Point3<f64>, f64) {
        let end = (self.length - self.tip_length).max(0.0);
        (Point3::origin(), Point3::new(0.0, 0.0, end), self.shaft_radius)
    }

    /// The tip capsule (segment end points in the swab frame, radius).
    pub fn tip_in_swab(&self) -> (Point3<f64>, Point3<f64>, f64) {
        let start = self.length - self.tip_length;
        let inset = self.tip_radius.min(0.5 * self.tip_length);
        let (a, b) = (start + inset, self.length - inset);
        (Point3::new(0.0, 0.0, a), Point3::new(0.0, 0.0, b.max(a)), self.tip_radius)
    }

    /// The shaft and tip capsules in the tool frame: `[(a, b, radius); 2]`, shaft first.
    pub fn capsules_in_tool(&self) -> [(Point3<f64>, Point3<f64>, f64); 2] {
        let t = &self.tool_from_swab;
        let (a, b, r) = self.shaft_in_swab();
        let (c, d, q) = self.tip_in_swab();
        [(t * a, t * b, r), (t * c, t * d, q)]
    }

    /// Largest distance of any swab point from the origin of the frame `frame_from_tool` maps
    /// the tool into (mm): the farthest capsule end point plus its radius.
    pub fn reach_from(&self, frame_from_tool: &Isometry3<f64>) -> f64 {
        self.capsules_in_tool()
            .iter()
            .flat_map(|(a, b, r)| [(frame_from_tool * a).coords.norm() + r, (frame_from_tool * b).coords.norm() + r])
            .fold(0.0, f64::max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tip_capsule_spans_the_tip() {
        let s = Swab::new(Isometry3::identity(), 150.0, 1.0, 1.5, 20.0).unwrap();
        let (a, b, r) = s.tip_in_swab();
        assert!((a.z - r - 130.0).abs() < 1e-12 && (b.z + r - 150.0).abs() < 1e-12);
        assert!((s.reach_from(&Isometry3::identity()) - 150.0).abs() < 1e-12);
        assert!(Swab::new(Isometry3::identity(), 10.0, 1.0, 1.5, 20.0).is_err());
        assert!(Swab::new(Isometry3::identity(), 150.0, -1.0, 1.5, 20.0).is_err());
    }
}
