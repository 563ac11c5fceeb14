//! A bound on how far any point of the robot body, the tool or the attached swab can move
//! along a straight-line motion in (angles, stage).
//!
//! From [`kinematics::forward::lever_arms`]: a point at chain distance `L` past the base of
//! section `j`, or rigidly attached within `tip_reach` of the tip, moves at most `arm_j` mm per
//! radian of `α_j`. A body point is its backbone point plus an offset of at most `body_radius`
//! rotating with the backbone frame (at most one radian per radian), so `tip_reach` =
//! max(body radius, tool reach, swab reach) covers the body, the tool capsule and the swab. The
//! stage translates every point by `|Δstage|`. Hence along the segment from `a` to `b` every
//! point's path is at most
//!
//! > `D(a, b) = Σ_j arm_j |Δα_j| + |Δstage|`,
//!
//! and the distance between two robot points changes by at most `2 Σ_j arm_j |Δα_j|` (the
//! stage moves both alike).

use kinematics::forward::lever_arms;

use super::model::{CollisionModel, State};
use super::swab::Swab;

/// Lever arms (mm/rad) for one robot with one (or no) attached swab.
#[derive(Debug, Clone, PartialEq)]
pub struct DisplacementBound {
    arms: Vec<f64>,
    reach: f64,
}

impl DisplacementBound {
    pub fn new(model: &CollisionModel, attached: Option<&Swab>) -> Self {
        let env = model.envelope();
        let swab = attached.map_or(0.0, |s| s.reach_from(env.tip_from_tool()));
        let reach = model.robot().max_body_radius().max(env.tool_reach()).max(swab);
        Self { arms: lever_arms(model.robot(), reach), reach }
    }

    /// Lever arm of each section (mm/rad).
    pub fn arms(&self) -> &[f64] {
        &self.arms
    }

    /// The tip reach used for the arms (mm).
    pub fn reach(&self) -> f64 {
        self.reach
    }

    /// Angle part `Σ arm_j |Δα_j|` (mm).
    fn angular(&self, a: &State, b: &State) -> f64 {
        self.arms.iter().zip(a.angles().iter().zip(b.angles())).map(|(w, (x, y))| w * (y - x).abs()).sum()
    }

    /// Largest path length of any robot or swab point from `a` to `b` (mm).
    pub fn between(&self, a: &State, b: &State) -> f64 {
        self.angular(a, b) + (b.stage() - a.stage()).abs()
    }

    /// Largest change of the distance between two robot or swab points from `a` to `b` (mm).
    pub fn relative(&self, a: &State, b: &State) -> f64 {
        2.0 * self.angular(a, b)
    }
}
