//! A speed cap on a rigid body fixed to the tip: the tool and the held swab near the face.
//!
//! The body is given as capsules in the tip frame. Between two poses `A`, `B` of that frame no
//! point of a capsule `(a, b, r)` moves farther than `max(|Ba − Aa|, |Bb − Ab|) + r·θ`, `θ` the
//! angle of the rotation between them: a point `c + r·n` of the capsule (`c` on the segment,
//! `|n| ≤ 1`) moves by `Δc + (R_B − R_A)·r·n`; `Δc` is affine in the position along the segment,
//! so its length is largest at an end, and `|(R_B − R_A)·n| = 2 sin(θ/2)·|n⊥| ≤ θ`. Divided by
//! the interval's time this bounds the speed of every point of the body, which is what the cap
//! limits (not only one point's).

use nalgebra::{Isometry3, Point3};

/// The cap at a configuration (mm/s), `None` where the body is not capped.
pub type BodyCap<'a> = &'a (dyn Fn(&[f64]) -> Option<f64> + Sync);

/// The cap at a configuration (as [`BodyCap`]) with bounds on the distance it is decided by;
/// see [`CapBands`].
pub type BodyCapNear<'a> = &'a (dyn Fn(&[f64]) -> CapNear + Sync);

/// The cap (mm/s) at a distance (mm), `None` where nothing is capped; see [`CapBands`].
pub type CapAtDistance<'a> = &'a (dyn Fn(f64) -> Option<f64> + Sync);

/// A cap and what is known of the distance `d` it was decided by (mm): `lower ≤ d ≤ upper`
/// (either may be infinite: not known).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CapNear {
    pub cap: Option<f64>,
    pub lower: f64,
    pub upper: f64,
}

/// Where the cap is a function of one distance `d(q)` from the body to fixed solids, the
/// limit's floor wherever `d ≤ floor_within` and `None` (no cap) wherever `d ≥ none_beyond`.
/// `d` moves by no more than the body's displacement: the nearest pair's body point moves at
/// most the bound δ of [`capsule_displacement`], so `d(q′) ≤ d(q) + δ`, and every point moving
/// at most δ, `d(q′) ≥ d(q) − δ`. A configuration whose body moved δ from one with
/// `upper + δ ≤ floor_within` has the floor as its cap, from one with
/// `lower − δ ≥ none_beyond` no cap, both without a distance query: the time scaling asks
/// `cap_near` only where neither settles it (a motion over the table, far from the face, asks
/// it twice instead of at its 1317 nodes and samples: planner/tests/pipeline_clinic.rs).
///
/// The same bound gives a lower bound on the cap itself, `cap_at(lower − δ)` (the cap does not
/// fall as the distance grows): a check of rates against the caps asks the distance only where
/// that bound does not already settle it (`super::report`).
#[derive(Clone, Copy)]
pub struct CapBands<'a> {
    pub cap_near: BodyCapNear<'a>,
    /// The cap at a distance (mm), `None` where nothing is capped: the function `cap_near`'s cap
    /// is of its distance, and not decreasing in it.
    pub cap_at: CapAtDistance<'a>,
    /// Distance (mm) at or below which the cap is the floor.
    pub floor_within: f64,
    /// Distance (mm) at or beyond which nothing is capped.
    pub none_beyond: f64,
}

/// A capsule fixed to the tip: segment ends in the tip frame and radius (mm).
pub type TipCapsule = (Point3<f64>, Point3<f64>, f64);

/// A body fixed to the tip whose every point's speed is capped where `cap` says.
#[derive(Clone)]
pub struct BodySpeedLimit<'a> {
    /// Capsules covering the body, in the tip frame.
    pub capsules: Vec<TipCapsule>,
    /// The robot's base frame in the world at stage position 0.
    pub world_from_base: Isometry3<f64>,
    pub cap: BodyCap<'a>,
    /// No cap is below this (mm/s; a cap below it is an error): an interval no faster needs no
    /// cap, which spares most of `cap`'s calls where the motion is slow anyway.
    pub floor: f64,
    /// Where `cap` is the floor or nothing by a distance (optional; see [`CapBands`]).
    pub bands: Option<CapBands<'a>>,
}

impl std::fmt::Debug for BodySpeedLimit<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("BodySpeedLimit")
            .field("capsules", &self.capsules)
            .field("world_from_base", &self.world_from_base)
            .field("floor", &self.floor)
            .finish_non_exhaustive()
    }
}

/// The largest distance any point of `capsules` moves between the poses `a` and `b` of their
/// frame (see the module documentation).
pub fn capsule_displacement(capsules: &[TipCapsule], a: &Isometry3<f64>, b: &Isometry3<f64>) -> f64 {
    let theta = a.rotation.angle_to(&b.rotation);
    capsules
        .iter()
        .map(|(p, q, r)| ((b * p) - (a * p)).norm().max(((b * q) - (a * q)).norm()) + r * theta)
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion, Vector3};

    /// The bound is at least every sampled surface point's displacement, and tight for a pure
    /// translation.
    #[test]
    fn bounds_every_surface_point() {
        let caps = vec![(Point3::new(0.0, 0.0, 0.0), Point3::new(0.0, 0.0, 100.0), 3.0)];
        let a =
            Isometry3::from_parts(Translation3::new(1.0, 2.0, 3.0), UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3));
        let b = Isometry3::from_parts(
            Translation3::new(1.5, 1.0, 3.2),
            UnitQuaternion::from_euler_angles(0.15, 0.12, 0.41),
        );
        let bound = capsule_displacement(&caps, &a, &b);
        let mut worst: f64 = 0.0;
        for i in 0..=20 {
            let z = 100.0 * f64::from(i) / 20.0;
            for j in 0..36 {
                let phi = f64::from(j) * std::f64::consts::TAU / 36.0;
                for n in [Vector3::new(phi.cos(), phi.sin(), 0.0), Vector3::z(), -Vector3::z()] {
                    let p = Point3::new(0.0, 0.0, z) + n * 3.0;
                    worst = worst.max(((b * p) - (a * p)).norm());
                }
            }
        }
        assert!(worst <= bound + 1e-12, "{worst} > {bound}");
        // The far end alone moves by this much: the bound is no more than r·θ above it.
        let far = Point3::new(0.0, 0.0, 100.0);
        assert!(bound - ((b * far) - (a * far)).norm() <= 3.0 * a.rotation.angle_to(&b.rotation) + 1e-12);
        let shift = Isometry3::translation(0.0, 4.0, 3.0) * a;
        assert!((capsule_displacement(&caps, &a, &shift) - 5.0).abs() < 1e-9);
    }
}
