//! Poses as written in user files.

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use serde::Deserialize;

use crate::values::{Finite, Vec3};

/// A rigid pose in a file: `position: [x, y, z]` (mm) and at most one of
/// `rpy_deg: [roll, pitch, yaw]` (R = Rz(yaw) · Ry(pitch) · Rx(roll)) or
/// `quaternion: [x, y, z, w]` (normalised when read; it must be within 1e-3 of unit length).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Default, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PoseFile {
    #[serde(default)]
    pub position: Option<Vec3>,
    #[serde(default)]
    pub rpy_deg: Option<Vec3>,
    #[serde(default)]
    pub quaternion: Option<[Finite; 4]>,
}

/// What is wrong with a [`PoseFile`]'s rotation.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum PoseError {
    #[error("give either rpy_deg or quaternion, not both")]
    BothRotations,
    #[error("quaternion [x, y, z, w] must have unit length, it has {norm:.6}")]
    QuaternionNotUnit { norm: f64 },
}

impl PoseFile {
    /// The pose as an isometry, or what is wrong with it.
    pub fn to_isometry(&self) -> Result<Isometry3<f64>, PoseError> {
        let t = self.position.map_or_else(nalgebra::Vector3::zeros, Vec3::to_vector);
        let r = match (self.rpy_deg, self.quaternion) {
            (Some(_), Some(_)) => return Err(PoseError::BothRotations),
            (Some(rpy), None) => {
                let v = rpy.to_vector().map(f64::to_radians);
                UnitQuaternion::from_euler_angles(v.x, v.y, v.z)
            }
            (None, Some(q)) => {
                let q = Quaternion::new(q[3].0, q[0].0, q[1].0, q[2].0);
                let n = q.norm();
                if (n - 1.0).abs() > 1e-3 {
                    return Err(PoseError::QuaternionNotUnit { norm: n });
                }
                UnitQuaternion::from_quaternion(q)
            }
            (None, None) => UnitQuaternion::identity(),
        };
        Ok(Isometry3::from_parts(Translation3::from(t), r))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn rpy_is_yaw_after_pitch_after_roll() {
        // By hand: Rx(90°) maps x→x, y→z, z→−y; Rz(90°) maps x→y, y→−x, z→z.
        // So R = Rz(90°)·Rx(90°) maps x→y, y→z, z→x.
        let p = PoseFile {
            position: None,
            rpy_deg: Some(Vec3([Finite(90.0), Finite(0.0), Finite(90.0)])),
            quaternion: None,
        };
        let r = p.to_isometry().unwrap().rotation;
        assert!((r * Vector3::x() - Vector3::y()).norm() < 1e-12);
        assert!((r * Vector3::y() - Vector3::z()).norm() < 1e-12);
        assert!((r * Vector3::z() - Vector3::x()).norm() < 1e-12);
    }

    #[test]
    fn quaternion_is_xyzw() {
        // 90° about z: (x, y, z, w) = (0, 0, sin 45°, cos 45°).
        let s = std::f64::consts::FRAC_1_SQRT_2;
        let p = PoseFile {
            position: None,
            rpy_deg: None,
            quaternion: Some([Finite(0.0), Finite(0.0), Finite(s), Finite(s)]),
        };
        let r = p.to_isometry().unwrap().rotation;
        assert!((r * Vector3::x() - Vector3::y()).norm() < 1e-12);
    }

    #[test]
    fn a_bad_rotation_is_a_typed_error_with_its_message() {
        let both = PoseFile {
            position: None,
            rpy_deg: Some(Vec3([Finite(0.0); 3])),
            quaternion: Some([Finite(0.0), Finite(0.0), Finite(0.0), Finite(1.0)]),
        };
        assert_eq!(both.to_isometry(), Err(PoseError::BothRotations));
        // |(0, 0, 0, 2)| = 2, far from unit length.
        let long = PoseFile { quaternion: Some([Finite(0.0), Finite(0.0), Finite(0.0), Finite(2.0)]), ..both };
        let long = PoseFile { rpy_deg: None, ..long };
        let e = long.to_isometry().expect_err("not unit");
        assert_eq!(e, PoseError::QuaternionNotUnit { norm: 2.0 });
        assert_eq!(e.to_string(), "quaternion [x, y, z, w] must have unit length, it has 2.000000");
    }
}
