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
//!
//! The parts rigidly attached to the tip (the tool, the held swab) have a tighter bound
//! ([`DisplacementBound::rigid_between`]): their largest chord between the two states, plus the
//! bound on how far their paths curve ([`kinematics::forward::rigid_path_curvature`]). Where
//! sections bend against each other (a stroke pivoting the shaft at the mouth) the lever arms'
//! sum is many times the tip's travel, the chord is not.

use kinematics::forward::{base_from_tip, lever_arms, rigid_path_curvature};
use nalgebra::{Isometry3, Point3};

use super::model::{CollisionModel, State};
use super::swab::Swab;
use crate::timing::{capsule_displacement, TipCapsule};

/// The capsules of the tool and of the held swab in the tip frame (empty with neither): the
/// parts that move rigidly with the tip.
pub fn tip_rigid_capsules(model: &CollisionModel, attached: Option<&Swab>) -> Vec<TipCapsule> {
    let env = model.envelope();
    let tip_from_tool: Isometry3<f64> = *env.tip_from_tool();
    let mut out = Vec::with_capacity(3);
    if env.tool_reach() > 0.0 {
        out.push((Point3::origin(), Point3::from(tip_from_tool.translation.vector), env.tool_radius()));
    }
    if let Some(s) = attached {
        out.extend(s.capsules_in_tool().into_iter().map(|(a, b, r)| (tip_from_tool * a, tip_from_tool * b, r)));
    }
    out
}

/// Lever arms (mm/rad) for one robot with one (or no) attached swab.
#[derive(Debug, Clone, PartialEq)]
pub struct DisplacementBound {
    arms: Vec<f64>,
    reach: f64,
    /// The tool's and the held swab's capsules in the tip frame.
    rigid: Vec<TipCapsule>,
    /// The farthest point of `rigid` from the tip's origin (mm).
    rigid_reach: f64,
}

impl DisplacementBound {
    pub fn new(model: &CollisionModel, attached: Option<&Swab>) -> Self {
        let env = model.envelope();
        let swab = attached.map_or(0.0, |s| s.reach_from(env.tip_from_tool()));
        let reach = model.robot().max_body_radius().max(env.tool_reach()).max(swab);
        let rigid = tip_rigid_capsules(model, attached);
        let rigid_reach = rigid.iter().map(|(a, b, r)| a.coords.norm().max(b.coords.norm()) + r).fold(0.0, f64::max);
        Self { arms: lever_arms(model.robot(), reach), reach, rigid, rigid_reach }
    }

    /// Largest path length of any point of the tool or the held swab from `a` to `b` (mm), at
    /// most [`Self::between`]; over any part of the motion, its share of the motion times this.
    /// Without a tool or a swab, or for states the robot cannot pose, [`Self::between`].
    pub fn rigid_between(&self, model: &CollisionModel, a: &State, b: &State) -> f64 {
        let loose = self.between(a, b);
        if self.rigid.is_empty() {
            return loose;
        }
        let robot = model.robot();
        let tip = |s: &State| base_from_tip(robot, s.angles()).map(|t| model.world_from_base_at(s.stage()) * t);
        let deltas: Vec<f64> = a.angles().iter().zip(b.angles()).map(|(x, y)| y - x).collect();
        match (tip(a), tip(b), rigid_path_curvature(robot, self.rigid_reach, &deltas)) {
            (Ok(ta), Ok(tb), Ok(curvature)) => (capsule_displacement(&self.rigid, &ta, &tb) + curvature).min(loose),
            _ => loose,
        }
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
