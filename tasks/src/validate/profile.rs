//! What the schedule's plot shows of safety over time, measured by the validator's own checks:
//! the smallest clearance of every motion between consecutive rows (the certified check of
//! `clearance`, with each row's phase rules) and the rows whose measured point (the held
//! part's far end, or the tool's origin) is in the mouth zone (the test of `speeds`).

use planner::pipeline::MouthZone;
use planner::scene::Scene;

use super::{clearance, rows, speeds, PhaseRules, ValidateError, ValidateOptions};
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
    /// Time intervals (s) whose rows have the measured point in the mouth zone: each from the
    /// first such row to the last of a run.
    pub mouth_zone: Vec<(f64, f64)>,
}

/// The profile of `schedule` with `rules` for each row's phase, as
/// [`super::validate_with_rules`] checks it.
pub fn profile_with_rules(
    scene: &Scene,
    collision: &planner::collision::SceneCollision,
    schedule: &Schedule,
    rules: &PhaseRules,
    options: &ValidateOptions,
) -> Result<Profile, ValidateError> {
    let holding = |p| rules.get(&p).map_or(crate::steps::Holding::Nothing, |(h, _)| *h);
    let allowed = |p| rules.get(&p).map_or_else(|| collision.touch_nothing.clone(), |(_, a)| a.clone());
    let options = ValidateOptions { attached_by_step: Some(&holding), allowed_by_step: Some(&allowed), ..*options };
    super::check_shape(scene, schedule, &options)?;
    // The validator's row checks decide which rows are posed; their violations are not ours.
    let mut ignored = Vec::new();
    let mut row_ok = rows::check_angles(&scene.robot, schedule, &mut ignored);
    if let Some(stage) = &scene.stage {
        let travel_ok = rows::check_travel(stage, schedule, &mut ignored);
        row_ok.iter_mut().zip(travel_ok).for_each(|(a, b)| *a &= b);
    }
    let states = clearance::row_states(collision, schedule, &row_ok, &mut ignored);
    // The clearance check's own trace: one sample per motion, at the row it ends at.
    let mut samples = Vec::new();
    clearance::check_clearance(collision, schedule, &states, &options, &mut ignored, Some(&mut samples))?;
    let clearance = samples
        .iter()
        .map(|c| MotionClearance { t0: schedule.rows[c.row - 1].t, t1: schedule.rows[c.row].t, mm: c.mm })
        .collect();

    let model = &collision.model;
    let zone = MouthZone::from_landmarks(&scene.head.landmarks);
    let tip_from_tool = *model.envelope().tip_from_tool();
    let mut mouth_zone: Vec<(f64, f64)> = Vec::new();
    let mut open: Option<(f64, f64)> = None;
    for (k, state) in states.iter().enumerate() {
        // A row is measured with the holding of the motion that ends at it (the first row:
        // of the motion that starts there), as `speeds` does.
        let step = schedule.rows[k.max(1).min(schedule.rows.len() - 1)].step.filter(|_| schedule.has_step);
        let inside = match state {
            Some(s) => {
                let swab = clearance::holding_of(step, &options).part(collision);
                let base_from_tip = kinematics::forward::base_from_tip(model.robot(), s.angles())?;
                let world_from_tool = model.world_from_base_at(s.stage()) * base_from_tip * tip_from_tool;
                zone.contains(&speeds::zone_point(&world_from_tool, swab))
            }
            None => false,
        };
        let t = schedule.rows[k].t;
        open = match (open, inside) {
            (Some((a, _)), true) => Some((a, t)),
            (None, true) => Some((t, t)),
            (Some(run), false) => {
                mouth_zone.push(run);
                None
            }
            (None, false) => None,
        };
    }
    mouth_zone.extend(open);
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
