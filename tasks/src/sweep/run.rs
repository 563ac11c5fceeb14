//! Running a sweep: every (variant, margin) pair on all cores (rayon), each the whole procedure
//! of [`Planner::plan`] on the scene with that patient's head at that margin.
//!
//! With [`SweepSettings::place`] each run is instead the placement search
//! ([`crate::placement::place`]) on that patient's one `Planner`, re-posed between candidates:
//! success is a placement whose whole task plans and certifies, failure `no_placement` with the
//! best candidate's step and reason.
//!
//! A run's outcome depends on (scene, seed, variant, margin) only: the patients come from their
//! own streams ([`super::patient`]), every run plans with the same `SequenceOptions::seed`, and
//! the results are collected in (variant, margin) order whatever thread ran them.

use std::panic::{catch_unwind, AssertUnwindSafe};

use rayon::prelude::*;
use thiserror::Error;

use planner::collision::SceneCollision;
use planner::scene::Scene;

use planner::geometry::Adjustment;
use planner::scene::Placement;

use super::patient::{Patient, Sex, Spread};
use super::variant;
use crate::placement::{self, PlacementError};
use crate::planner::{Planner, PlannerError};
use crate::sequencer::{step_clearances, Procedure, ProcedureFailure, SequenceError, SequenceOptions, StepClearance};
use crate::steps::FailureKind;

/// The step name of a failure before any step could be planned: the head model refused the
/// patient's head (a corridor gap too narrow for the swab tip and the margin, say), or the
/// collision model could not be built.
pub const SCENE_STEP: &str = "scene";
/// The step name of a failure after the steps (the procedure's trajectory or schedule), or of
/// a run that panicked.
pub const PROCEDURE_STEP: &str = "procedure";

/// What to sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSettings {
    /// Seed of the patients and of every run's planner.
    pub seed: u64,
    /// Number of patients (at least 1).
    pub variants: usize,
    /// Margins to run at (mm), as asked; see [`margins`].
    pub margins: Vec<f64>,
    /// How far the heads scatter ([`Spread::Clinic`]: the population of every earlier sweep).
    pub spread: Spread,
    /// Each run searches a placement of the platform instead of planning the file's layout.
    pub place: bool,
}

/// Why a sweep cannot run at all (invalid input, or the scene file unreadable).
#[derive(Debug, Error)]
pub enum SweepError {
    #[error("the number of variants must be at least 1")]
    NoVariants,
    #[error("margin {0} mm: expected a finite number of mm, at least 0")]
    BadMargin(f64),
    #[error("the scene's head is a mesh: a sweep varies the parametric head's parameters")]
    MeshHead,
}

/// A run that planned the whole procedure.
#[derive(Debug, Clone, PartialEq)]
pub struct Success {
    /// The smallest clearance over every timed sample of the procedure (mm), each motion's
    /// allowed contacts left out, as the dry run measures a step's; `None` when no sample
    /// could be measured.
    pub min_clearance: Option<f64>,
    /// Its pair: the robot or swab part, and the head region, obstacle or part.
    pub closest: Option<[String; 2]>,
    /// The procedure's duration (s).
    pub duration_s: f64,
}

/// A run that failed.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    /// The failing step's 1-based index (0 for [`SCENE_STEP`], the start and
    /// [`PROCEDURE_STEP`]).
    pub index: usize,
    /// Its kind (`grasp`, `insert`...), `start`, [`SCENE_STEP`] or [`PROCEDURE_STEP`].
    pub step: String,
    /// The failure's machine-readable kind ([`FailureKind::name`]): the sequencer's; a head the
    /// head model refuses is `infeasible`, a collision model that cannot be built or a run that
    /// panicked `internal`.
    pub kind: &'static str,
    /// The reason as the step gave it.
    pub reason: String,
}

/// What the placement search of one run did (runs with [`SweepSettings::place`]).
#[derive(Debug, Clone, PartialEq)]
pub struct PlacementRun {
    /// The placement found (`None`: none planned).
    pub placement: Option<Placement>,
    /// The range limits that clamped the chosen candidate: (adjustment, at its max).
    pub limits: Vec<(Adjustment, bool)>,
    /// Candidates tried (refused ones included).
    pub tried: usize,
    /// Of those, refused by the riding-solid check (not planned).
    pub refused: usize,
    /// Without a placement: the best candidate's failure kind (`unreachable`...), or `refused`.
    pub best_kind: Option<&'static str>,
}

/// One run of the sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    pub variant: usize,
    pub sex: Sex,
    pub margin: f64,
    pub result: Result<Success, Failure>,
    /// The placement search's record (`None` without [`SweepSettings::place`], or when the run
    /// failed before the search).
    pub placement: Option<PlacementRun>,
    /// The run's wall time (s): building the patient's planner, planning (or the placement
    /// search) and measuring the clearance. Not part of any summary (it depends on the load).
    pub elapsed_s: f64,
}

/// The number of threads a sweep runs on (rayon's global pool: `RAYON_NUM_THREADS`, else one
/// per core).
pub fn threads() -> usize {
    rayon::current_num_threads()
}

/// The margins a sweep runs at: those asked for and the scene's own, ascending, each once.
pub fn margins(scene_margin: f64, requested: &[f64]) -> Result<Vec<f64>, SweepError> {
    if let Some(&m) = requested.iter().find(|m| !(m.is_finite() && **m >= 0.0)) {
        return Err(SweepError::BadMargin(m));
    }
    let mut all: Vec<f64> = requested.iter().copied().chain(std::iter::once(scene_margin)).collect();
    all.sort_by(f64::total_cmp);
    all.dedup();
    Ok(all)
}

/// Runs the sweep on `scene`; `on_done` is called once per finished run, from the thread that
/// ran it. Returns the outcomes in (variant, margin) order, margins ascending.
pub fn run_sweep(
    scene: &Scene,
    settings: &SweepSettings,
    on_done: &(dyn Fn(&Outcome) + Sync),
) -> Result<Vec<Outcome>, SweepError> {
    let all: Vec<usize> = (0..settings.variants).collect();
    run_sweep_of(scene, settings, &all, on_done)
}

/// [`run_sweep`] on some of its patients only: the variants `of` (indices below
/// `settings.variants`, ascending; a shard's, see [`super::shard`]), each the same patient and
/// the same runs as in the whole sweep. Returns their outcomes in (variant, margin) order.
pub fn run_sweep_of(
    scene: &Scene,
    settings: &SweepSettings,
    of: &[usize],
    on_done: &(dyn Fn(&Outcome) + Sync),
) -> Result<Vec<Outcome>, SweepError> {
    run_sweep_of_until(scene, settings, of, on_done, &|| false)
}

/// [`run_sweep_of`] that can be stopped early (an interrupt): once `stop` returns true, the
/// runs not yet begun are skipped and those under way finish. Returns the outcomes of the runs
/// that ran, in (variant, margin) order; a patient may then have only some of its margins.
pub fn run_sweep_of_until(
    scene: &Scene,
    settings: &SweepSettings,
    of: &[usize],
    on_done: &(dyn Fn(&Outcome) + Sync),
    stop: &(dyn Fn() -> bool + Sync),
) -> Result<Vec<Outcome>, SweepError> {
    if settings.variants == 0 {
        return Err(SweepError::NoVariants);
    }
    if scene.head.params.mesh.is_some() {
        return Err(SweepError::MeshHead);
    }
    let margins = margins(scene.margin, &settings.margins)?;
    let scenes: Vec<Scene> = margins.iter().map(|&m| variant::at_margin(scene, m)).collect();
    // Patient i depends on (seed, i, spread) only: the whole sweep's patient i.
    let people: Vec<Patient> = of.iter().map(|&i| Patient::sample_in(settings.seed, i, settings.spread)).collect();
    let options = SequenceOptions { seed: settings.seed, ..SequenceOptions::default() };
    let jobs: Vec<(&Patient, usize)> = people.iter().flat_map(|p| (0..margins.len()).map(move |k| (p, k))).collect();
    let outcomes = jobs
        .par_iter()
        .filter_map(|&(patient, k)| {
            if stop() {
                return None;
            }
            let began = std::time::Instant::now();
            let (result, placement) = catch_unwind(AssertUnwindSafe(|| {
                if settings.place {
                    place_one(&scenes[k], patient, &options)
                } else {
                    (run_one(&scenes[k], patient, &options), None)
                }
            }))
            .unwrap_or_else(|panic| {
                let what = panic
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| panic.downcast_ref::<String>().cloned())
                    .unwrap_or_else(|| "unknown".into());
                let failure = Failure {
                    index: 0,
                    step: PROCEDURE_STEP.into(),
                    kind: FailureKind::Internal.name(),
                    reason: format!("panicked: {what}"),
                };
                (Err(failure), None)
            });
            let outcome = Outcome {
                variant: patient.index,
                sex: patient.sex,
                margin: margins[k],
                result,
                placement,
                elapsed_s: began.elapsed().as_secs_f64(),
            };
            on_done(&outcome);
            Some(outcome)
        })
        .collect();
    Ok(outcomes)
}

/// For each of `margins` at which the scene's file would not load (see
/// [`variant::loader_refusal`]), the margin and why; nothing when the file cannot be read again.
pub fn loader_refusals(scene: &Scene, margins: &[f64]) -> Vec<(f64, String)> {
    let Ok(text) = std::fs::read_to_string(&scene.source) else { return Vec::new() };
    margins.iter().filter_map(|&m| variant::loader_refusal(scene, &text, m).map(|r| (m, r))).collect()
}

fn scene_failure(kind: FailureKind) -> impl FnOnce(String) -> Failure {
    move |reason| Failure { index: 0, step: SCENE_STEP.into(), kind: kind.name(), reason }
}

/// The patient's planner: its head in the scene, the collision model built.
fn patient_planner(at_margin: &Scene, patient: &Patient) -> Result<Planner, Failure> {
    let scene =
        variant::apply(at_margin, patient).map_err(|e| scene_failure(FailureKind::Infeasible)(e.to_string()))?;
    Planner::from_scene(scene).map_err(|e| {
        let e = match e {
            PlannerError::Collision(c) => c.to_string(),
            other => other.to_string(),
        };
        scene_failure(FailureKind::Internal)(format!("building the collision model: {e}"))
    })
}

/// One patient at one margin, the file's layout.
fn run_one(at_margin: &Scene, patient: &Patient, options: &SequenceOptions) -> Result<Success, Failure> {
    let planner = patient_planner(at_margin, patient)?;
    let procedure = planner.plan(options).map_err(|f| failure_of(&f))?;
    let (min_clearance, closest) = min_clearance(planner.scene(), planner.collision(), &procedure);
    Ok(Success { min_clearance, closest, duration_s: procedure.schedule.duration() })
}

/// One patient at one margin, the platform placed for it: the placement search on the
/// patient's one planner. Without a placement the failure is `no_placement` at the best
/// candidate's step, with its reason.
fn place_one(
    at_margin: &Scene,
    patient: &Patient,
    options: &SequenceOptions,
) -> (Result<Success, Failure>, Option<PlacementRun>) {
    let mut planner = match patient_planner(at_margin, patient) {
        Ok(p) => p,
        Err(f) => return (Err(f), None),
    };
    let refused = |tried: &[placement::Tried]| {
        tried.iter().filter(|t| matches!(t.outcome, placement::Outcome::Refused(_))).count()
    };
    match placement::place(&mut planner, options) {
        Ok(placed) => {
            // The search measured every step's clearance at the placement: not measured again.
            let (min_clearance, closest) = least(&placed.clearances);
            let run = PlacementRun {
                placement: Some(placed.placement),
                limits: placed.chosen.clamped.iter().map(|l| (l.adjustment, l.at_max)).collect(),
                tried: placed.tried.len(),
                refused: refused(&placed.tried),
                best_kind: None,
            };
            (Ok(Success { min_clearance, closest, duration_s: placed.procedure.schedule.duration() }), Some(run))
        }
        Err(PlacementError::NoPlacement { tried, best }) => {
            let b = &tried[best];
            let (index, step, best_kind, reason) = match &b.outcome {
                placement::Outcome::Failed { index, step, kind, reason } => {
                    (*index, step.clone(), kind.name(), format!("best candidate ({}): {reason}", b.candidate.origin))
                }
                other => (
                    0,
                    SCENE_STEP.to_string(),
                    "refused",
                    format!("best candidate ({}): {}", b.candidate.origin, other.describe()),
                ),
            };
            let run = PlacementRun {
                placement: None,
                limits: b.candidate.clamped.iter().map(|l| (l.adjustment, l.at_max)).collect(),
                tried: tried.len(),
                refused: refused(&tried),
                best_kind: Some(best_kind),
            };
            (Err(Failure { index, step, kind: FailureKind::NoPlacement.name(), reason }), Some(run))
        }
        Err(e @ (PlacementError::Planner(_) | PlacementError::Internal { .. })) => (
            Err(Failure {
                index: 0,
                step: PROCEDURE_STEP.into(),
                kind: e.failure_kind().name(),
                reason: e.to_string(),
            }),
            None,
        ),
    }
}

fn failure_of(f: &ProcedureFailure) -> Failure {
    let kind = f.error.failure_kind().name();
    match &f.error {
        SequenceError::Step { index, kind: step, reason, .. } => {
            Failure { index: *index, step: step.to_string(), kind, reason: reason.clone() }
        }
        SequenceError::Internal(e) => Failure { index: 0, step: PROCEDURE_STEP.into(), kind, reason: e.to_string() },
    }
}

/// The smallest clearance over every timed sample of every motion, with that motion's held
/// part and allowed contacts (the dry run's per-step measure, taken over the whole procedure).
fn min_clearance(
    scene: &Scene,
    collision: &SceneCollision,
    procedure: &Procedure,
) -> (Option<f64>, Option<[String; 2]>) {
    least(&step_clearances(scene, collision, &procedure.steps))
}

/// The smallest of the steps' clearances (the first on a tie) and its pair.
fn least(steps: &[StepClearance]) -> (Option<f64>, Option<[String; 2]>) {
    let l = StepClearance::least(steps);
    (l.min, l.closest)
}
