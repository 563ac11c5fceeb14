//! Running one regression scene and checking it against its expectation.

use std::path::{Path, PathBuf};
use std::time::Instant;

use files::error::read_text;
use files::FileError;
use serde_yaml::Value;

use super::expect::{parse_expectation, Bounds, Expectation, ExpectedOutcome, INVALID_SCENE};
use crate::planner::{Planner, PlannerError};
use crate::schedule::WriteOptions;
use crate::sequencer::{step_reports, SequenceError, SequenceOptions, StepReport};
use crate::steps::FailureKind;

/// What a run gave.
#[derive(Debug, Clone, PartialEq)]
pub enum Observed {
    Success,
    /// The step at `index` (1-based; 0 for `start` and `task`) of kind `step` failed.
    Failure {
        kind: FailureKind,
        index: usize,
        step: String,
        reason: String,
    },
    /// The loader or the collision model refused the scene; the reason names the file by its
    /// name only (see [`Observed::reason`]).
    InvalidScene {
        reason: String,
    },
}

impl Observed {
    /// `success`, `KIND@STEP` or `invalid_scene`, as [`ExpectedOutcome::label`].
    pub fn label(&self) -> String {
        match self {
            Observed::Success => "success".into(),
            Observed::Failure { kind, step, .. } => format!("{kind}@{step}"),
            Observed::InvalidScene { .. } => INVALID_SCENE.into(),
        }
    }

    pub fn reason(&self) -> Option<&str> {
        match self {
            Observed::Success => None,
            Observed::Failure { reason, .. } | Observed::InvalidScene { reason } => Some(reason),
        }
    }
}

/// Totals over the planned steps' reports.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measured {
    /// Sum of the steps' durations (s).
    pub duration_s: f64,
    /// Sum of the steps' metric path lengths (mm).
    pub displacement_bound_mm: f64,
    /// Sum of the steps' swab-tip travels (mm).
    pub tip_travel_mm: f64,
    /// The smallest of the steps' smallest clearances (mm), each step's allowed pairs left out.
    pub min_clearance: Option<f64>,
}

/// One run of one scene.
#[derive(Debug, Clone)]
pub struct SceneRun {
    pub path: PathBuf,
    /// The file's stem: the golden file's name.
    pub name: String,
    pub expectation: Expectation,
    pub observed: Observed,
    /// Per step: planned, failed or not planned (empty for an invalid scene).
    pub steps: Vec<StepReport>,
    pub measured: Measured,
    /// The schedule as `swabplan run` writes schedule.csv (successful runs only).
    pub csv: Option<String>,
    /// Wall time of loading and planning (ms); not part of any comparison.
    pub elapsed_ms: f64,
}

impl SceneRun {
    /// Every way the run differs from its expectation (empty: it meets it).
    pub fn mismatches(&self) -> Vec<String> {
        check(&self.expectation, &self.observed, &self.measured)
    }
}

/// The `*.yaml` files of `dir`, sorted by name.
pub fn scene_files(dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir)? {
        let path = entry?.path();
        if path.is_file() && path.extension().is_some_and(|e| e == "yaml") {
            out.push(path);
        }
    }
    out.sort();
    Ok(out)
}

/// Loads `path`, reads its expectation and plans its task with the expectation's seed.
///
/// An error is invalid input: a file that cannot be read, a scene the loader refuses without
/// expecting `invalid_scene`, a missing or malformed `expect` block.
pub fn run_scene(path: &Path) -> Result<SceneRun, FileError> {
    let t0 = Instant::now();
    let text = read_text(path)?;
    let name = path.file_stem().map_or_else(|| path.display().to_string(), |s| s.to_string_lossy().into_owned());
    let missing =
        || FileError::new(path, "", "a regression scene needs an `expect:` block (scenes/regression/README.md)");
    let refused = |reason: String, expectation: Expectation| -> Result<SceneRun, FileError> {
        Ok(SceneRun {
            path: path.to_path_buf(),
            name: name.clone(),
            expectation,
            observed: Observed::InvalidScene { reason: strip_dir(&reason, path) },
            steps: Vec::new(),
            measured: Measured { duration_s: 0.0, displacement_bound_mm: 0.0, tip_travel_mm: 0.0, min_clearance: None },
            csv: None,
            elapsed_ms: ms(t0),
        })
    };
    let scene = match planner::scene::parse_scene(&text, path) {
        Ok(s) => s,
        Err(load) => {
            // The expectation straight from the YAML; when there is none to read, the loader's
            // error is the answer.
            let Ok(raw) = serde_yaml::from_str::<Value>(&text) else { return Err(load) };
            let Some(value) = raw.get("expect") else { return Err(load) };
            let expectation = parse_expectation(value, path, &text)?;
            if expectation.outcome != ExpectedOutcome::InvalidScene {
                return Err(load);
            }
            return refused(load.to_string(), expectation);
        }
    };
    let expectation = parse_expectation(scene.expect.as_ref().ok_or_else(missing)?, path, &text)?;
    let planner = match Planner::from_scene(scene) {
        Ok(p) => p,
        Err(e) => {
            let e = match e {
                PlannerError::Collision(c) => c.to_string(),
                other => other.to_string(),
            };
            let reason = format!("{}: building the collision model: {e}", path.display());
            if expectation.outcome != ExpectedOutcome::InvalidScene {
                return Err(FileError::new(path, "", format!("building the collision model: {e}")));
            }
            return refused(reason, expectation);
        }
    };
    let defaults = SequenceOptions::default();
    let options = SequenceOptions {
        seed: expectation.seed,
        iterations: expectation.iterations.unwrap_or(defaults.iterations),
        ..defaults
    };
    let (scene, collision) = (planner.scene(), planner.collision());
    let (observed, steps, csv) = match planner.plan(&options) {
        Ok(p) => {
            let reports = step_reports(scene, collision, &p.steps, &[], None);
            match p.schedule.to_csv(&WriteOptions::default()) {
                Ok(csv) => (Observed::Success, reports, Some(csv)),
                Err(e) => {
                    let reason = format!("the schedule's CSV: {e}");
                    let failure =
                        Observed::Failure { kind: FailureKind::Internal, index: 0, step: "procedure".into(), reason };
                    (failure, reports, None)
                }
            }
        }
        Err(f) => {
            let reports = step_reports(scene, collision, &f.steps, &f.kinds, Some(&f.error));
            let kind = f.error.failure_kind();
            let (index, step, reason) = match &f.error {
                SequenceError::Step { index, kind, reason, .. } => (*index, kind.to_string(), reason.clone()),
                SequenceError::Internal(e) => (f.steps.len() + 1, "procedure".to_string(), e.to_string()),
            };
            (Observed::Failure { kind, index, step, reason }, reports, None)
        }
    };
    let ok = || steps.iter().filter(|r| r.result == "ok");
    // Folded from +0.0: `sum` starts at -0.0, which would print as "-0.000" for no step.
    let measured = Measured {
        // Whole ticks, summed as ticks: exact.
        duration_s: crate::schedule::DEFAULT_CONTROL_PERIOD.total(ok().map(|r| r.duration_s)),
        displacement_bound_mm: ok().map(|r| r.displacement_bound_mm).fold(0.0, |a, b| a + b),
        tip_travel_mm: ok().map(|r| r.tip_travel_mm).fold(0.0, |a, b| a + b),
        min_clearance: ok().filter_map(|r| r.min_clearance).reduce(f64::min),
    };
    Ok(SceneRun { path: path.to_path_buf(), name, expectation, observed, steps, measured, csv, elapsed_ms: ms(t0) })
}

fn ms(t0: Instant) -> f64 {
    t0.elapsed().as_secs_f64() * 1e3
}

/// `reason` with the scene's path as given replaced by its file name, so that a reason reads
/// the same whatever folder the suite was run from.
fn strip_dir(reason: &str, path: &Path) -> String {
    let full = path.display().to_string();
    let file = path.file_name().map_or_else(|| full.clone(), |f| f.to_string_lossy().into_owned());
    reason.replace(&full, &file)
}

/// Every way `observed` and `measured` differ from `expected`.
pub fn check(expected: &Expectation, observed: &Observed, measured: &Measured) -> Vec<String> {
    let mut out = Vec::new();
    let outcome_ok = match (&expected.outcome, observed) {
        (ExpectedOutcome::Success, Observed::Success) => true,
        (ExpectedOutcome::InvalidScene, Observed::InvalidScene { .. }) => true,
        (ExpectedOutcome::Failure { kind, step }, Observed::Failure { kind: k, step: s, .. }) => kind == k && step == s,
        _ => false,
    };
    if !outcome_ok {
        let why = observed.reason().map(|r| format!(" ({r})")).unwrap_or_default();
        out.push(format!("expected {}, got {}{why}", expected.outcome.label(), observed.label()));
    }
    if let Some(want) = &expected.reason_contains {
        match observed.reason() {
            Some(r) if r.contains(want.as_str()) => {}
            Some(r) => out.push(format!("the reason does not contain `{want}`: {r}")),
            None => out.push(format!("no reason to contain `{want}`: the run succeeded")),
        }
    }
    if matches!(observed, Observed::InvalidScene { .. }) {
        return out;
    }
    let mut within = |what: &str, bounds: &Option<Bounds>, value: Option<f64>, unit: &str| {
        let Some([lo, hi]) = *bounds else { return };
        match value {
            Some(v) if (lo..=hi).contains(&v) => {}
            Some(v) => out.push(format!("{what} {v:.3} {unit} outside [{lo}, {hi}]")),
            None => out.push(format!("{what}: nothing measured, expected within [{lo}, {hi}]")),
        }
    };
    within("duration", &expected.duration_s, Some(measured.duration_s), "s");
    within("displacement bound", &expected.displacement_bound_mm, Some(measured.displacement_bound_mm), "mm");
    within("tip travel", &expected.tip_travel_mm, Some(measured.tip_travel_mm), "mm");
    within("min clearance", &expected.min_clearance, measured.min_clearance, "mm");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn expectation(outcome: ExpectedOutcome) -> Expectation {
        Expectation {
            outcome,
            reason_contains: None,
            duration_s: None,
            displacement_bound_mm: None,
            tip_travel_mm: None,
            min_clearance: None,
            seed: 0,
            iterations: None,
        }
    }

    const M: Measured =
        Measured { duration_s: 10.0, displacement_bound_mm: 500.0, tip_travel_mm: 50.0, min_clearance: Some(2.5) };

    fn failure(kind: FailureKind, step: &str, reason: &str) -> Observed {
        Observed::Failure { kind, index: 3, step: step.into(), reason: reason.into() }
    }

    #[test]
    fn a_run_that_meets_its_expectation_has_no_mismatch() {
        let mut e = expectation(ExpectedOutcome::Success);
        e.duration_s = Some([10.0, 10.0]);
        e.displacement_bound_mm = Some([0.0, 500.0]);
        e.tip_travel_mm = Some([50.0, 60.0]);
        e.min_clearance = Some([2.5, 3.0]);
        assert_eq!(check(&e, &Observed::Success, &M), Vec::<String>::new());
        let mut f = expectation(ExpectedOutcome::Failure { kind: FailureKind::NoPath, step: "move".into() });
        f.reason_contains = Some("2000 iterations".into());
        assert!(check(&f, &failure(FailureKind::NoPath, "move", "no path found in 2000 iterations"), &M).is_empty());
    }

    #[test]
    fn each_difference_is_a_mismatch() {
        let success = expectation(ExpectedOutcome::Success);
        let got = check(&success, &failure(FailureKind::Unreachable, "tube", "out of reach"), &M);
        assert_eq!(got, vec!["expected success, got unreachable@tube (out of reach)".to_string()]);

        let f = expectation(ExpectedOutcome::Failure { kind: FailureKind::Unreachable, step: "tube".into() });
        assert_eq!(check(&f, &failure(FailureKind::Unreachable, "break", "x"), &M).len(), 1, "wrong step");
        assert_eq!(check(&f, &failure(FailureKind::OffPath, "tube", "x"), &M).len(), 1, "wrong kind");
        assert_eq!(check(&f, &Observed::Success, &M).len(), 1);

        let mut r = f.clone();
        r.reason_contains = Some("the tube".into());
        let got = check(&r, &failure(FailureKind::Unreachable, "tube", "the holder is out of reach"), &M);
        assert_eq!(got, vec!["the reason does not contain `the tube`: the holder is out of reach".to_string()]);

        let mut b = success.clone();
        b.duration_s = Some([0.0, 9.999]);
        b.displacement_bound_mm = Some([500.001, 600.0]);
        b.tip_travel_mm = Some([10.0, 49.9]);
        b.min_clearance = Some([2.0, 2.4]);
        let got = check(&b, &Observed::Success, &M);
        assert_eq!(
            got,
            vec![
                "duration 10.000 s outside [0, 9.999]".to_string(),
                "displacement bound 500.000 mm outside [500.001, 600]".to_string(),
                "tip travel 50.000 mm outside [10, 49.9]".to_string(),
                "min clearance 2.500 mm outside [2, 2.4]".to_string(),
            ]
        );
        let none = Measured { min_clearance: None, ..M };
        assert_eq!(check(&b, &Observed::Success, &none).len(), 4);

        let inv = expectation(ExpectedOutcome::InvalidScene);
        assert!(check(&inv, &Observed::InvalidScene { reason: "s.yaml:1:1: x".into() }, &M).is_empty());
        assert_eq!(check(&inv, &Observed::Success, &M).len(), 1);
    }

    #[test]
    fn the_scene_path_in_a_reason_becomes_its_file_name() {
        let p = Path::new("/some/where/scenes/regression/x.yaml");
        assert_eq!(
            strip_dir("/some/where/scenes/regression/x.yaml:3:4: tube.height: too short", p),
            "x.yaml:3:4: tube.height: too short"
        );
    }
}
