//! The planner's regression suite: scene files (scenes/regression/) that carry their own
//! expectation in an `expect:` block, run with a fixed seed and checked, and golden records of
//! their runs.
//!
//! Where to look:
//! - `expect`: the expectation (`outcome: success`, `{ failure: KIND, step: STEP }` or
//!   `invalid_scene`; `reason_contains`; bounds on duration, path length and smallest
//!   clearance; seed and iterations), read with located errors;
//! - `run`: [`run_scene`] loads a scene, plans its task with the [`Planner`](crate::Planner)
//!   and measures it as the dry-run report does; [`SceneRun::mismatches`] lists every way it differs from its expectation;
//! - `golden`: the golden record of a run (row count, FNV-1a hash and sampled rows of the
//!   schedule CSV, the per-step summary) and its line-by-line comparison ([`GoldenMismatch`]).
//!
//! The failure kinds are [`FailureKind`](crate::steps::FailureKind)'s, plus `invalid_scene`
//! for a file the loader refuses. The suite is run by `tests/regression.rs` and by
//! `swabplan suite`; scenes/regression/README.md documents the format.

mod expect;
mod golden;
mod run;

pub use expect::{parse_expectation, Bounds, Expectation, ExpectedOutcome, INVALID_SCENE};
pub use golden::{
    compare_golden, fnv1a64, golden_path, golden_text, update_requested, GoldenMismatch, GOLDEN_RELATIVE_TOLERANCE,
    UPDATE_ENV,
};
pub use run::{check, run_scene, scene_files, Measured, Observed, SceneRun};
