//! The `expect:` block of a regression scene, read into an [`Expectation`] with located
//! errors (`FILE:LINE:COLUMN: expect.field: what was expected`).
//!
//! ```yaml
//! expect:
//!   outcome: success                  # or { failure: KIND, step: STEP } or invalid_scene
//!   reason_contains: "out of reach"   # failures only: a substring of the reason
//!   duration_s: [13, 90]              # bounds, inclusive, each optional
//!   displacement_bound_mm: [388, 12000]         # mm, summed over the steps (the reports' metric)
//!   tip_travel_mm: [100, 2000]        # mm, the swab tip's travel summed over the steps
//!   min_clearance: [2, 3.01]          # mm, the smallest over the steps' reports
//!   seed: 0                           # the planner's seed (default 0)
//!   iterations: 10000                 # each free motion's iteration limit (default 10000)
//! ```

use std::path::Path;

use files::FileError;
use serde_yaml::Value;

use crate::steps::FailureKind;
use planner::scene::task::KINDS;

/// The step names a failure may name besides the task's kinds: `start` (before the first step),
/// `task` (a malformed task list), `procedure` (after the steps).
pub const EXTRA_STEPS: [&str; 3] = ["start", "task", "procedure"];

/// The keys of an `expect` block.
pub const KEYS: [&str; 8] = [
    "outcome",
    "reason_contains",
    "duration_s",
    "displacement_bound_mm",
    "tip_travel_mm",
    "min_clearance",
    "seed",
    "iterations",
];

/// What a scene's run must give.
#[derive(Debug, Clone, PartialEq)]
pub enum ExpectedOutcome {
    /// Every step planned.
    Success,
    /// The step of kind `step` fails with `kind`.
    Failure { kind: FailureKind, step: String },
    /// The scene loader (or the collision model) refuses the file: invalid input, exit status
    /// 2 in every command.
    InvalidScene,
}

impl ExpectedOutcome {
    /// `success`, `KIND@STEP` or `invalid_scene`.
    pub fn label(&self) -> String {
        match self {
            ExpectedOutcome::Success => "success".into(),
            ExpectedOutcome::Failure { kind, step } => format!("{kind}@{step}"),
            ExpectedOutcome::InvalidScene => INVALID_SCENE.into(),
        }
    }
}

/// The name of [`ExpectedOutcome::InvalidScene`] in files and tables.
pub const INVALID_SCENE: &str = "invalid_scene";

/// An inclusive range `[lo, hi]`.
pub type Bounds = [f64; 2];

/// A scene's expectation.
#[derive(Debug, Clone, PartialEq)]
pub struct Expectation {
    pub outcome: ExpectedOutcome,
    /// A substring the failure's reason must contain.
    pub reason_contains: Option<String>,
    /// Bounds on the planned steps' total duration (s).
    pub duration_s: Option<Bounds>,
    /// Bounds on the planned steps' total metric path length (mm).
    pub displacement_bound_mm: Option<Bounds>,
    /// Bounds on the planned steps' total swab-tip travel (mm).
    pub tip_travel_mm: Option<Bounds>,
    /// Bounds on the smallest clearance over the planned steps (mm).
    pub min_clearance: Option<Bounds>,
    pub seed: u64,
    /// Iteration limit of each free motion; `None`: the sequencer's default.
    pub iterations: Option<usize>,
}

/// Reads the `expect` value of the scene file `file` (whose text is `text`, for the errors'
/// lines and columns).
pub fn parse_expectation(value: &Value, file: &Path, text: &str) -> Result<Expectation, FileError> {
    let err = |field: &str, message: String| FileError::new(file, field, message).located_in(text);
    let map = value.as_mapping().ok_or_else(|| err("expect", "expected a mapping with `outcome`".into()))?;
    for (k, _) in map {
        let Some(key) = k.as_str() else {
            return Err(err("expect", "expected string keys".into()));
        };
        if !KEYS.contains(&key) {
            let expected = KEYS.iter().map(|k| format!("`{k}`")).collect::<Vec<_>>().join(", ");
            return Err(FileError::new(file, format!("expect.{key}"), format!("unknown field; expected {expected}"))
                .located_in(text));
        }
    }
    let outcome = match map.get("outcome") {
        None => return Err(err("expect", "missing field `outcome`".into())),
        Some(v) => outcome(v, &err)?,
    };
    let reason_contains = match map.get("reason_contains") {
        None => None,
        Some(Value::String(s)) if !s.is_empty() => Some(s.clone()),
        Some(_) => return Err(err("expect.reason_contains", "expected a non-empty string".into())),
    };
    if reason_contains.is_some() && outcome == ExpectedOutcome::Success {
        return Err(err("expect.reason_contains", "a successful run has no reason; expected a failure outcome".into()));
    }
    let bounds = |field: &str| -> Result<Option<Bounds>, FileError> {
        let Some(v) = map.get(field) else { return Ok(None) };
        let at = format!("expect.{field}");
        let b = range(v).map_err(|m| err(&at, m.to_string()))?;
        if outcome == ExpectedOutcome::InvalidScene {
            return Err(err(&at, "an invalid scene is not planned: nothing to bound".into()));
        }
        Ok(Some(b))
    };
    let duration_s = bounds("duration_s")?;
    let displacement_bound_mm = bounds("displacement_bound_mm")?;
    let tip_travel_mm = bounds("tip_travel_mm")?;
    let min_clearance = bounds("min_clearance")?;
    let seed = match map.get("seed") {
        None => 0,
        Some(v) => v.as_u64().ok_or_else(|| err("expect.seed", "expected a whole number ≥ 0".into()))?,
    };
    let iterations = match map.get("iterations") {
        None => None,
        Some(v) => match v.as_u64() {
            Some(n) if n >= 1 => Some(usize::try_from(n).unwrap_or(usize::MAX)),
            _ => return Err(err("expect.iterations", "expected a whole number ≥ 1".into())),
        },
    };
    Ok(Expectation {
        outcome,
        reason_contains,
        duration_s,
        displacement_bound_mm,
        tip_travel_mm,
        min_clearance,
        seed,
        iterations,
    })
}

fn outcome(v: &Value, err: &dyn Fn(&str, String) -> FileError) -> Result<ExpectedOutcome, FileError> {
    let expected = "expected `success`, `invalid_scene` or `{ failure: KIND, step: STEP }`";
    match v {
        Value::String(s) if s == "success" => Ok(ExpectedOutcome::Success),
        Value::String(s) if s == INVALID_SCENE => Ok(ExpectedOutcome::InvalidScene),
        Value::Mapping(m) => {
            if let Some(k) = m.keys().find(|k| !matches!(k.as_str(), Some("failure" | "step"))) {
                let name = k.as_str().unwrap_or("?");
                return Err(err(&format!("expect.outcome.{name}"), "unknown field; expected `failure`, `step`".into()));
            }
            let kind = match m.get("failure") {
                None => return Err(err("expect.outcome", "missing field `failure`".into())),
                Some(k) => k.as_str().and_then(FailureKind::parse).ok_or_else(|| {
                    let all = FailureKind::ALL.iter().map(|k| k.name()).collect::<Vec<_>>().join(", ");
                    err("expect.outcome.failure", format!("expected a failure kind, one of {all}"))
                })?,
            };
            let step = match m.get("step") {
                None => return Err(err("expect.outcome", "missing field `step`".into())),
                Some(s) => s
                    .as_str()
                    .filter(|s| KINDS.contains(s) || EXTRA_STEPS.contains(s))
                    .ok_or_else(|| {
                        let all = KINDS.iter().chain(&EXTRA_STEPS).copied().collect::<Vec<_>>().join(", ");
                        err("expect.outcome.step", format!("expected a step kind, one of {all}"))
                    })?
                    .to_string(),
            };
            Ok(ExpectedOutcome::Failure { kind, step })
        }
        _ => Err(err("expect.outcome", expected.into())),
    }
}

/// What is wrong with a `[lo, hi]` bound.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
enum BoundsError {
    #[error("expected [lo, hi]")]
    NotASequence,
    #[error("expected [lo, hi], got {0} numbers")]
    Count(usize),
    #[error("expected finite numbers [lo, hi]")]
    NotFinite,
    #[error("expected lo ≤ hi, got [{lo}, {hi}]")]
    Reversed { lo: f64, hi: f64 },
}

/// `[lo, hi]`, finite, lo ≤ hi.
fn range(v: &Value) -> Result<Bounds, BoundsError> {
    let seq = v.as_sequence().ok_or(BoundsError::NotASequence)?;
    let [lo, hi] = seq.as_slice() else {
        return Err(BoundsError::Count(seq.len()));
    };
    let num = |x: &Value| x.as_f64().filter(|x| x.is_finite()).ok_or(BoundsError::NotFinite);
    let (lo, hi) = (num(lo)?, num(hi)?);
    if lo > hi {
        return Err(BoundsError::Reversed { lo, hi });
    }
    Ok([lo, hi])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(yaml: &str) -> Result<Expectation, FileError> {
        let text = format!("robot: r.yaml\nexpect:\n{yaml}");
        let v: Value = serde_yaml::from_str(&text).unwrap();
        parse_expectation(&v["expect"], Path::new("s.yaml"), &text)
    }

    #[test]
    fn reads_every_field() {
        let e = parse(
            "  outcome: { failure: no_path, step: move }\n  reason_contains: iterations\n  duration_s: [0, 1.5]\n  \
             displacement_bound_mm: [1, 2]\n  min_clearance: [2, 3]\n  seed: 7\n  iterations: 300\n",
        )
        .unwrap();
        assert_eq!(e.outcome, ExpectedOutcome::Failure { kind: FailureKind::NoPath, step: "move".into() });
        assert_eq!(e.reason_contains.as_deref(), Some("iterations"));
        assert_eq!(
            (e.duration_s, e.displacement_bound_mm, e.min_clearance),
            (Some([0.0, 1.5]), Some([1.0, 2.0]), Some([2.0, 3.0]))
        );
        assert_eq!((e.seed, e.iterations), (7, Some(300)));
        let s = parse("  outcome: success\n").unwrap();
        assert_eq!((s.outcome, s.seed, s.iterations, s.duration_s), (ExpectedOutcome::Success, 0, None, None));
        assert_eq!(parse("  outcome: invalid_scene\n").unwrap().outcome, ExpectedOutcome::InvalidScene);
    }

    #[test]
    fn errors_name_the_field_and_its_line_and_column() {
        let cases = [
            ("  outcome: succes\n", "s.yaml:3:12: expect.outcome: expected `success`"),
            (
                "  outcome: { failure: lost, step: tube }\n",
                "s.yaml:3:23: expect.outcome.failure: expected a failure kind",
            ),
            ("  outcome: { failure: no_path, step: wipe }\n", "s.yaml:3:38: expect.outcome.step: expected a step kind"),
            ("  outcome: success\n  duration_s: [3, 1]\n", "s.yaml:4:15: expect.duration_s: expected lo ≤ hi"),
            (
                "  outcome: success\n  displacement_bound_mm: [1]\n",
                "s.yaml:4:26: expect.displacement_bound_mm: expected [lo, hi], got 1",
            ),
            ("  outcome: success\n  min_clearance: [1, .nan]\n", "s.yaml:4:18: expect.min_clearance: expected finite"),
            ("  outcome: success\n  durations: [1, 2]\n", "s.yaml:4:14: expect.durations: unknown field"),
            ("  outcome: success\n  reason_contains: x\n", "s.yaml:4:20: expect.reason_contains: a successful run"),
            ("  outcome: invalid_scene\n  duration_s: [1, 2]\n", "s.yaml:4:15: expect.duration_s: an invalid scene"),
            ("  seed: 1\n", "s.yaml:3:3: expect: missing field `outcome`"),
            ("  outcome: success\n  seed: -1\n", "s.yaml:4:9: expect.seed: expected a whole number"),
            ("  outcome: success\n  iterations: 0\n", "s.yaml:4:15: expect.iterations: expected a whole number ≥ 1"),
        ];
        for (yaml, want) in cases {
            let got = parse(yaml).expect_err(yaml).to_string();
            assert!(got.starts_with(want), "{yaml:?}:\n got  {got}\n want {want}...");
        }
    }
}
