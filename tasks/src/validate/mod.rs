//! The trajectory validator: checks a schedule against a scene on its own, independently of the
//! planner that made it. It uses only the robot model (angle limits, cable map, drive limits),
//! the scene (stage travel and limits, margin) and the collision model's certified motion check;
//! never the planner's time scaling or smoothing, so a bug there cannot hide itself here.
//!
//! Checks, each reported for every row or interval where it fails ([`Violation`]; a row check
//! failing the same way on consecutive rows once for the run):
//! - angle limits at every row ([`kinematics::Robot::check_angles`]);
//! - with [`ValidateOptions::period`], every interval between rows one control period (a gap:
//!   a row missing);
//! - stage travel at every row;
//! - cable lengths against the cable map at the row's angles, within
//!   [`Tolerances::cable_length`] (default 1e-6 mm); listed motor steps against the lengths;
//! - speed and acceleration of every cable with drive limits, and of the stage, by finite
//!   differences, at rest before the start and after the end (`rates`); or, for a schedule that
//!   continues another ([`Continues`], an abort from motion), continuous with it at the start:
//!   the first row equal to the continued schedule's row at the join (angles, cables, stage,
//!   [`ViolationKind::Jump`]), the acceleration across the join within the limits
//!   ([`ViolationKind::NotContinuous`]);
//! - the speed rules near the patient (`speeds`): the swab's end in the mouth zone
//!   ([`ViolationKind::MouthSpeed`]), the tool and swab near the face
//!   ([`ViolationKind::FaceSpeed`], [`planner::pipeline::NearFace`]);
//! - with a contacts file (`run`'s contacts.csv), every contact tick recomputed from the row's
//!   geometry and the scene and compared with the file: a tick missing or extra, its region or
//!   stroke, its press (within [`Tolerances::contact_press`]), its force against stiffness ×
//!   press, the force below the abort force, the abort force at most the task's (`contacts`);
//! - certified clearance of the motion between consecutive rows (`clearance`), with the
//!   scene's margin and no contact allowed, or the step's table from a hook; what the tool
//!   holds (the whole swab, the handle part after the break, nothing) by a flag or a per-step
//!   hook.
//!
//! Where to look: [`report`] for the output, `rows`, `rates`, `speeds`, `clearance`,
//! `continues`, `contacts` for the checks; `trace` for what the clearance and mouth-speed checks
//! measure over every motion, as time series (the MCAP recording's `/clearance` and
//! `/swab/tip_speed`); [`profile`] for the clearance and mouth zone over time that the
//! schedule's plot draws, measured by the same checks.

mod clearance;
mod contacts;
mod continues;
pub mod profile;
mod rates;
pub mod report;
mod rows;
mod speeds;
mod trace;

use std::collections::BTreeMap;

use planner::collision::{AllowedContacts, CollisionError, MotionOptions, SceneCollision};
use planner::pipeline::NearFace;
use planner::scene::Scene;
use thiserror::Error;

pub use clearance::ClearanceSample;
pub use continues::{Continues, ContinuesError};
pub use profile::{profile_with_plan, profile_with_rules, MotionClearance, Profile};
pub use report::{MinClearance, Peak, Summary, ValidationReport, Violation, ViolationKind};
pub use speeds::EndSpeedSample;
pub use trace::{trace_with_rules, Trace};

use crate::contacts::ContactsFile;
use crate::schedule::{MotorSteps, Schedule, ScheduleError};
use crate::sequencer::Phase;
use crate::steps::Holding;

/// Default tolerance of a listed cable length against the cable map (mm).
pub const DEFAULT_CABLE_LENGTH_TOLERANCE: f64 = 1e-6;
/// Default tolerance of a contact tick's listed press against the recomputed one (mm).
pub const DEFAULT_CONTACT_PRESS_TOLERANCE: f64 = 1e-6;
/// Default tolerance of a contact tick's force against stiffness × its press (N).
pub const DEFAULT_CONTACT_FORCE_TOLERANCE: f64 = 1e-6;

/// Tolerances of the checks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Largest |listed − computed| cable length (mm).
    pub cable_length: f64,
    /// Largest |listed − recomputed| press of a contact tick (mm).
    pub contact_press: f64,
    /// Largest |listed force − stiffness × listed press| of a contact tick (N).
    pub contact_force: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Self {
            cable_length: DEFAULT_CABLE_LENGTH_TOLERANCE,
            contact_press: DEFAULT_CONTACT_PRESS_TOLERANCE,
            contact_force: DEFAULT_CONTACT_FORCE_TOLERANCE,
        }
    }
}

/// How to validate.
#[derive(Clone, Copy)]
pub struct ValidateOptions<'a> {
    /// Whether the whole swab hangs from the tool (for rows without a step name, or without
    /// the hook).
    pub attached: bool,
    /// Per phase: what the tool holds during it (the whole swab, the handle part left after
    /// the break, or nothing).
    pub attached_by_step: Option<&'a dyn Fn(Phase) -> Holding>,
    /// Per phase: the contacts allowed during it (resolved against the scene's collision
    /// world). Without it, or for rows without a phase, nothing may be touched.
    pub allowed_by_step: Option<&'a dyn Fn(Phase) -> AllowedContacts>,
    /// The motor steps listed per row (`<cable>_steps` columns), to check against the lengths.
    pub motor_steps: Option<&'a [Vec<i64>]>,
    pub tolerances: Tolerances,
    /// Budget of the certified check, per motion.
    pub motion: MotionOptions,
    /// The schedule continues another at its start (instead of starting at rest).
    pub continues: Option<&'a Continues>,
    /// The contacts file written with the schedule, to check against it.
    pub contacts: Option<&'a ContactsFile>,
    /// The swab end's speed cap in the mouth zone (mm/s); default the planner's 20 mm/s.
    pub mouth_tip_speed: f64,
    /// The speed rule near the face; default [`NearFace::default`], the planner's. `None`
    /// leaves it unchecked (and says so in `unchecked`).
    pub near_face: Option<NearFace>,
    /// The control period (s) every interval between rows must be ([`ViolationKind::Gap`]: a
    /// row missing); `None` (the default) leaves the intervals free.
    pub period: Option<f64>,
}

impl Default for ValidateOptions<'_> {
    fn default() -> Self {
        Self {
            attached: false,
            attached_by_step: None,
            allowed_by_step: None,
            motor_steps: None,
            tolerances: Tolerances::default(),
            motion: MotionOptions::default(),
            continues: None,
            contacts: None,
            mouth_tip_speed: planner::timing::DEFAULT_MOUTH_TIP_SPEED,
            near_face: Some(NearFace::default()),
            period: None,
        }
    }
}

/// Largest difference of a position at the join (rad, mm) that counts as the same.
pub const JOIN_TOLERANCE: f64 = 1e-9;

/// Why a schedule could not be validated at all (as opposed to violating something).
#[derive(Debug, Error)]
pub enum ValidateError {
    #[error("the schedule does not fit the robot: {0}")]
    Shape(String),
    #[error(transparent)]
    Schedule(#[from] ScheduleError),
    #[error("collision model of the scene: {0}")]
    Collision(#[from] CollisionError),
    #[error("the allowed contacts of step `{step}` were resolved against another scene")]
    ForeignAllowedContacts { step: Phase },
    /// The cable map refused a row (its shape was checked first: a broken invariant).
    #[error(transparent)]
    Kinematics(#[from] kinematics::KinematicsError),
}

/// Validates `schedule` against `scene`, building the scene's collision model.
pub fn validate(
    scene: &Scene,
    schedule: &Schedule,
    options: &ValidateOptions,
) -> Result<ValidationReport, ValidateError> {
    let collision = SceneCollision::new(scene)?;
    validate_with(scene, &collision, schedule, options)
}

/// Validates `schedule` against `scene` and its collision model `collision`.
pub fn validate_with(
    scene: &Scene,
    collision: &SceneCollision,
    schedule: &Schedule,
    options: &ValidateOptions,
) -> Result<ValidationReport, ValidateError> {
    let robot = &scene.robot;
    check_shape(scene, schedule, options)?;
    let mut violations = Vec::new();
    let mut unchecked = Vec::new();

    let mut row_ok = rows::check_angles(robot, schedule, &mut violations);
    if let Some(stage) = &scene.stage {
        let travel_ok = rows::check_travel(stage, schedule, &mut violations);
        row_ok.iter_mut().zip(travel_ok).for_each(|(a, b)| *a &= b);
    }
    let max_cable_length_error =
        rows::check_lengths(robot, schedule, options.tolerances.cable_length, &mut violations)?;
    if let Some(listed) = options.motor_steps {
        let motor = MotorSteps::from_robot(robot)?;
        rows::check_steps(&motor, schedule, listed, &mut violations);
    }
    // A row check failing on consecutive rows is one violation per run.
    violations = rows::group_runs(violations, schedule);
    if let Some(period) = options.period {
        rows::check_period(schedule, period, &mut violations);
    }

    let times: Vec<f64> = schedule.rows.iter().map(|r| r.t).collect();
    let incoming = |i: usize| options.continues.and_then(|c| c.incoming.get(i).copied());
    if let Some(c) = options.continues {
        check_join(scene, schedule, c, options.tolerances.cable_length, &mut violations);
    }
    let (mut cable_speed, mut cable_accel, mut stage_speed, mut stage_accel) = (None, None, None, None);
    for (c, cable) in robot.cables().iter().enumerate() {
        let Some(d) = &cable.drive else {
            unchecked
                .push(format!("{}: no drive limits in the robot file, speed and acceleration not checked", cable.name));
            continue;
        };
        let values: Vec<f64> = schedule.rows.iter().map(|r| r.cables[c]).collect();
        let drive = rates::Drive {
            name: &cable.name,
            max_speed: d.max_speed,
            max_accel: d.max_accel,
            speed_kind: ViolationKind::CableSpeed,
            accel_kind: ViolationKind::CableAccel,
            incoming: incoming(c),
        };
        rates::check_rates(&times, &values, &drive, &mut cable_speed, &mut cable_accel, &mut violations);
    }
    if let Some(stage) = &scene.stage {
        let values: Vec<f64> = schedule.rows.iter().map(|r| r.stage.unwrap_or(0.0)).collect();
        let drive = rates::Drive {
            name: "stage",
            max_speed: stage.max_speed,
            max_accel: stage.max_accel,
            speed_kind: ViolationKind::StageSpeed,
            accel_kind: ViolationKind::StageAccel,
            incoming: incoming(robot.cables().len()),
        };
        rates::check_rates(&times, &values, &drive, &mut stage_speed, &mut stage_accel, &mut violations);
    }

    let states = clearance::row_states(collision, schedule, &row_ok, &mut violations);
    let speed = speeds::check_speeds(scene, collision, schedule, &states, options, &mut violations, None)?;
    if options.near_face.is_none() {
        unchecked.push("the speed rule near the face was not checked (no rule given)".into());
    }
    let stats = clearance::check_clearance(collision, schedule, &states, options, &mut violations, None)?;
    let contact = match options.contacts {
        Some(file) => Some(contacts::check_contacts(scene, schedule, file, &options.tolerances, &mut violations)?),
        None => None,
    };

    let summary = Summary {
        duration: schedule.duration(),
        rows: schedule.rows.len(),
        motions_checked: stats.motions,
        clearance_checks: stats.checks,
        margin: collision.touch_nothing.margin(),
        min_clearance: stats.min,
        peak_cable_speed: cable_speed,
        peak_cable_accel: cable_accel,
        peak_stage_speed: stage_speed,
        peak_stage_accel: stage_accel,
        peak_mouth_speed: speed.mouth,
        peak_face_speed: speed.face,
        max_cable_length_error,
        unchecked,
        continues_at: options.continues.map(|c| c.at),
        velocity_jump: options.continues.and_then(|c| velocity_jump(scene, schedule, c)),
        contact_ticks: contact.as_ref().map(|c| c.ticks),
        peak_contact_force: contact.and_then(|c| c.peak),
    };
    Ok(ValidationReport { valid: violations.is_empty(), violations, summary })
}

/// The first row against the continued schedule's row at the join.
fn check_join(scene: &Scene, schedule: &Schedule, c: &Continues, cable_tolerance: f64, out: &mut Vec<Violation>) {
    let Some(first) = schedule.rows.first() else { return };
    let mut pairs: Vec<(String, f64, f64, f64)> = Vec::new();
    for (i, (a, b)) in first.angles.iter().zip(&c.row.angles).enumerate() {
        pairs.push((format!("alpha{}", i + 1), *a, *b, JOIN_TOLERANCE));
    }
    for ((name, a), b) in scene.robot.cables().iter().map(|k| k.name.clone()).zip(&first.cables).zip(&c.row.cables) {
        pairs.push((name, *a, *b, cable_tolerance));
    }
    if let (Some(a), Some(b)) = (first.stage, c.row.stage) {
        pairs.push(("stage".into(), a, b, JOIN_TOLERANCE));
    }
    if first.angles.len() != c.row.angles.len() || first.stage.is_some() != c.row.stage.is_some() {
        pairs.push(("columns".into(), 1.0, 0.0, 0.0));
    }
    for (what, a, b, tolerance) in pairs {
        let d = (a - b).abs();
        if d.is_nan() || d > tolerance {
            out.push(Violation {
                rows: None,
                t: first.t,
                t_end: None,
                kind: ViolationKind::Jump,
                what,
                value: Some(d),
                limit: Some(tolerance),
                pair: None,
            });
        }
    }
}

/// The largest change of a drive's speed across the join, relative to what its acceleration
/// limit allows over one interval.
fn velocity_jump(scene: &Scene, schedule: &Schedule, c: &Continues) -> Option<Peak> {
    let rows = &schedule.rows;
    let (a, b) = (rows.first()?, rows.get(1)?);
    let h = b.t - a.t;
    // (index in `incoming`, name, speed over the first interval, max_accel)
    let mut drives: Vec<(usize, String, f64, f64)> = Vec::new();
    for (i, cable) in scene.robot.cables().iter().enumerate() {
        if let Some(d) = cable.drive {
            drives.push((i, cable.name.clone(), (b.cables[i] - a.cables[i]) / h, d.max_accel));
        }
    }
    if let (Some(stage), Some(x0), Some(x1)) = (&scene.stage, a.stage, b.stage) {
        drives.push((scene.robot.cables().len(), "stage".into(), (x1 - x0) / h, stage.max_accel));
    }
    let mut peak = None;
    for (i, name, v, accel) in &drives {
        let i = *i;
        let jump = (v - c.incoming.get(i).copied().unwrap_or(0.0)).abs();
        report::keep_peak(&mut peak, name, jump, accel * h, 0.0);
    }
    peak
}

/// What the tool holds and the contacts allowed, per phase (a plan's `Procedure::phases`, or
/// an abort's `Procedure::continuation_rules`).
pub type PhaseRules = BTreeMap<Phase, (Holding, AllowedContacts)>;

/// Validates `schedule` with `rules` for each row's phase (the hooks of `options` are
/// replaced; a phase without rules holds nothing and touches nothing), as `validate
/// --procedure` does. `collision` must be the world the rules' tables were resolved against.
pub fn validate_with_rules(
    scene: &Scene,
    collision: &SceneCollision,
    schedule: &Schedule,
    rules: &PhaseRules,
    options: &ValidateOptions,
) -> Result<ValidationReport, ValidateError> {
    let holding = |p: Phase| rules.get(&p).map_or(Holding::Nothing, |(h, _)| *h);
    let allowed = |p: Phase| rules.get(&p).map_or_else(|| collision.touch_nothing.clone(), |(_, a)| a.clone());
    let options = ValidateOptions { attached_by_step: Some(&holding), allowed_by_step: Some(&allowed), ..*options };
    validate_with(scene, collision, schedule, &options)
}

/// [`validate_with_rules`] with the rules `procedure` (a plan of the scene's task) gives each
/// phase.
pub fn validate_with_plan(
    scene: &Scene,
    collision: &SceneCollision,
    procedure: &crate::sequencer::Procedure,
    schedule: &Schedule,
    options: &ValidateOptions,
) -> Result<ValidationReport, ValidateError> {
    validate_with_rules(scene, collision, schedule, &procedure.phases, options)
}

/// What every check relies on: the schedule's columns are this robot's and this scene's, rows
/// consistent and finite, times strictly increasing from 0.
fn check_shape(scene: &Scene, schedule: &Schedule, options: &ValidateOptions) -> Result<(), ValidateError> {
    let robot = &scene.robot;
    let names: Vec<&str> = robot.cables().iter().map(|c| c.name.as_str()).collect();
    let given: Vec<&str> = schedule.cable_names.iter().map(String::as_str).collect();
    if names != given {
        return Err(ValidateError::Shape(format!("cables {given:?}, the robot has {names:?}")));
    }
    if schedule.rows.is_empty() {
        return Err(ValidateError::Shape("the schedule has no rows".into()));
    }
    if schedule.dof() != robot.dof() {
        return Err(ValidateError::Shape(format!(
            "{} angles per row, the robot has {} sections",
            schedule.dof(),
            robot.dof()
        )));
    }
    if schedule.has_stage != scene.stage.is_some() {
        return Err(ValidateError::Shape(if schedule.has_stage {
            "the schedule has a stage column, the scene has no stage".into()
        } else {
            "the scene has a stage, the schedule has no stage column".into()
        }));
    }
    if let Some(steps) = options.motor_steps {
        if steps.len() != schedule.rows.len() || steps.iter().any(|s| s.len() != names.len()) {
            return Err(ValidateError::Shape("the motor steps do not have one count per cable and row".into()));
        }
    }
    schedule.check_writable(None)?;
    Ok(())
}
