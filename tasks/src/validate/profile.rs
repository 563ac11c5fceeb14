//! What the schedule's plot shows of safety over time, measured by the validator's own checks:
//! the smallest clearance of every motion between consecutive rows (the certified check of
//! `clearance`, with each row's phase rules) and the motions with the measured point (the
//! held part's far end, or the tool's origin) in the mouth zone at either end (the test of
//! `speeds`), both read off the validator's trace ([`super::trace_with_rules`]).

use planner::scene::Scene;

use super::{PhaseRules, ValidateError, ValidateOptions};
use crate::schedule::Schedule;

/// The smallest clearance of one motion between two consecutive rows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionClearance {
    /// Start and end time of the motion (s).
    pub t0: f64,
    pub t1: f64,
    /// Smallest clearance over the checked states (mm; [`planner::collision::Clearance`]'s
    /// `distance`, `+∞` when no pair must keep the margin).
    pub mm: f64,
}

/// The clearance and mouth zone over a schedule.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// Every motion that could be checked, in order (rows outside the limits or refused by
    /// the model leave gaps, as in the validator).
    pub clearance: Vec<MotionClearance>,
    /// The scene's margin (mm).
    pub margin: f64,
    /// Time intervals (s) of the motions with the measured point in the mouth zone at either
    /// end, consecutive ones joined.
    pub mouth_zone: Vec<(f64, f64)>,
}

/// The profile of `schedule` with `rules` for each row's phase, as
/// [`super::validate_with_rules`] checks it: read off the validator's own trace
/// ([`super::trace_with_rules`]).
pub fn profile_with_rules(
    scene: &Scene,
    collision: &planner::collision::SceneCollision,
    schedule: &Schedule,
    rules: &PhaseRules,
    options: &ValidateOptions,
) -> Result<Profile, ValidateError> {
    let trace = super::trace_with_rules(scene, collision, schedule, rules, options)?;
    let times = |row: usize| (schedule.rows[row - 1].t, schedule.rows[row].t);
    let clearance =
        trace.clearance.iter().map(|c| MotionClearance { t0: times(c.row).0, t1: times(c.row).1, mm: c.mm }).collect();
    // The motions the mouth zone's cap applies to (either end in the zone), joined into runs.
    let mut mouth_zone: Vec<(f64, f64)> = Vec::new();
    for e in trace.end_speed.iter().filter(|e| e.in_mouth_zone) {
        let (t0, t1) = times(e.row);
        match mouth_zone.last_mut() {
            Some(last) if last.1 >= t0 => last.1 = t1,
            _ => mouth_zone.push((t0, t1)),
        }
    }
    Ok(Profile { clearance, margin: collision.touch_nothing.margin(), mouth_zone })
}

/// [`profile_with_rules`] with the rules of `procedure` (a plan of the scene's task).
pub fn profile_with_plan(
    scene: &Scene,
    collision: &planner::collision::SceneCollision,
    procedure: &crate::sequencer::Procedure,
    schedule: &Schedule,
    options: &ValidateOptions,
) -> Result<Profile, ValidateError> {
    profile_with_rules(scene, collision, schedule, &procedure.phases, options)
}
