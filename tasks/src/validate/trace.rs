//! What the validator's clearance and mouth-speed checks measure, over every motion between
//! consecutive rows, as time series: the same code as the checks (`clearance`, `speeds`, with
//! a sink), so a recording's plot and `swabplan validate` cannot disagree.

use planner::collision::SceneCollision;
use planner::scene::Scene;

use super::clearance::{self, ClearanceSample};
use super::speeds::{self, EndSpeedSample};
use super::{check_shape, rows, PhaseRules, ValidateError, ValidateOptions};
use crate::schedule::Schedule;
use crate::steps::Holding;

/// Per motion (the one ending at each row from the second on; rows outside the limits or
/// that the model refuses are left out, as the checks leave them).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trace {
    /// The smallest certified clearance and the margin of each motion.
    pub clearance: Vec<ClearanceSample>,
    /// The held part's far end's speed over each motion.
    pub end_speed: Vec<EndSpeedSample>,
    /// The mouth zone's speed cap (mm/s).
    pub mouth_tip_speed: f64,
}

/// The trace of `schedule` with `rules` for each row's phase, as [`super::validate_with_rules`]
/// checks it (`options`' hooks replaced; the speed rule near the face is not measured).
pub fn trace_with_rules(
    scene: &Scene,
    collision: &SceneCollision,
    schedule: &Schedule,
    rules: &PhaseRules,
    options: &ValidateOptions,
) -> Result<Trace, ValidateError> {
    let holding = |p| rules.get(&p).map_or(Holding::Nothing, |(h, _)| *h);
    let allowed = |p| rules.get(&p).map_or_else(|| collision.touch_nothing.clone(), |(_, a)| a.clone());
    let options = ValidateOptions {
        attached_by_step: Some(&holding),
        allowed_by_step: Some(&allowed),
        near_face: None,
        ..*options
    };
    check_shape(scene, schedule, &options)?;
    // The violations are the validator's business: only the measures are kept.
    let mut ignored = Vec::new();
    let mut row_ok = rows::check_angles(&scene.robot, schedule, &mut ignored);
    if let Some(stage) = &scene.stage {
        let travel_ok = rows::check_travel(stage, schedule, &mut ignored);
        row_ok.iter_mut().zip(travel_ok).for_each(|(a, b)| *a &= b);
    }
    let states = clearance::row_states(collision, schedule, &row_ok, &mut ignored);
    let mut trace = Trace { mouth_tip_speed: options.mouth_tip_speed, ..Trace::default() };
    speeds::check_speeds(scene, collision, schedule, &states, &options, &mut ignored, Some(&mut trace.end_speed))?;
    clearance::check_clearance(collision, schedule, &states, &options, &mut ignored, Some(&mut trace.clearance))?;
    Ok(trace)
}
