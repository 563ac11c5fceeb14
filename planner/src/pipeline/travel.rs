//! The travel of the swab tip along an executed motion: the length (mm) of the curve that the
//! held part's far end (the swab's tip; the handle part's far end when only that is held), or
//! the tool's origin when nothing is held, traces as the configuration moves straight from each
//! trajectory sample to the next (how a schedule's rows are executed).

use kinematics::forward::base_from_tip;
use kinematics::travel::point_travel;
use kinematics::KinematicsError;
use nalgebra::{Isometry3, Point3};

use crate::collision::Swab;
use crate::scene::Scene;
use crate::space::Config;

/// Relative accuracy of each segment's length (see [`kinematics::travel`]).
pub const TRAVEL_REL_TOL: f64 = 1e-6;

/// The tip travel (mm) along `path` (angles, then the stage when the scene has one), `held`
/// the part in the tool (see the module documentation). Measured in the base frame: the stage
/// translates the whole robot along its base-frame direction, and a rigid transform to the
/// world keeps lengths. A configuration of the wrong length is an error.
pub fn tip_travel_mm(scene: &Scene, held: Option<&Swab>, path: &[Config]) -> Result<f64, KinematicsError> {
    let robot = &scene.robot;
    let dof = robot.dof();
    let expected = dof + usize::from(scene.stage.is_some());
    if let Some(q) = path.iter().find(|q| q.len() != expected) {
        return Err(KinematicsError::AngleCount { expected, got: q.len() });
    }
    let tip_from_tool = robot.tip_from_tool().copied().unwrap_or_else(Isometry3::identity);
    let tip_from_point = match held {
        Some(s) => tip_from_tool * s.tool_from_swab() * Isometry3::translation(0.0, 0.0, s.length()),
        None => tip_from_tool,
    };
    let stage = scene.stage.as_ref().map(|s| s.direction.into_inner());
    Ok(point_travel(path, TRAVEL_REL_TOL, |q| {
        // Every configuration's length is checked above.
        let p = base_from_tip(robot, &q[..dof]).expect("one angle per section") * tip_from_point * Point3::origin();
        match (stage, q.get(dof)) {
            (Some(d), Some(s)) => p + d * *s,
            _ => p,
        }
    }))
}
