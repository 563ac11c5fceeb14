//! Patient-variation sweeps (`swabplan sweep`): the whole procedure over sampled patients
//! (anatomy and head pose) at several margins, on all cores, summed up.
//!
//! Where to look:
//! - [`patient`]: the population model (domain.md's numbers and their sources) and the
//!   reproducible draw of each variant's patient;
//! - [`variant`]: a patient applied to a loaded scene's head, and the scene at another margin;
//! - [`run`]: every (variant, margin) run in parallel, its success, failing step and reason, or
//!   smallest clearance; with `place`, the placement search per patient instead;
//! - [`shard`]: a sweep split into N shards (`--shard K/N`), each shard's JSON lines, and their
//!   merge back into the single run's outcomes;
//! - [`summary`]: success rates, failures grouped by step and normalised reason, clearance
//!   distribution.

pub mod patient;
pub mod run;
pub mod shard;
pub mod summary;
pub mod variant;

pub use patient::{patients, patients_in, Patient, Sex, Spread};
pub use run::{
    margins, run_sweep, run_sweep_of, run_sweep_of_until, Failure, Outcome, PlacementRun, Success, SweepError,
    SweepSettings,
};
pub use shard::{merge, parse_shard, MergeError, Merged, Shard, ShardError, ShardFile, ShardHeader};
pub use summary::{normalise_reason, summarise, AdjustmentUse, KindCount, PlacementSummary, Summary};
