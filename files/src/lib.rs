//! File plumbing of swabplan, shared by every crate that reads a user file or writes an output.
//!
//! - [`error`]: [`FileError`] (`FILE:LINE:COLUMN: field.path: what was expected`) and the YAML
//!   reader that produces it ([`parse_yaml`], [`load_yaml`], [`read_text`]);
//! - [`values`]: checked values of user files, each with its physical range ([`Positive`],
//!   [`NonNegative`], [`Finite`], [`AngleDeg`], [`LimitDeg`], [`Margin`], [`Speed`], [`Accel`],
//!   [`AtLeastOne`], [`Vec3`]), rejected at their own line and column;
//! - `pose`: [`PoseFile`], a rigid pose as written in user files, and [`PoseError`];
//! - [`atomic`]: writing a file whole or not at all ([`write_atomic`], [`TempFile`],
//!   [`commit_all`] for several files that appear together);
//! - [`temp_files`]: the process-wide registry of temporary output files, emptied by the
//!   program when it stops early (time limit, interrupt);
//! - `schema` (private): JSON Schema of the checked values;
//! - `yaml_locate` (private): where a field path stands in YAML text.
//!
//! A module in `code` rather than a link is private: its public types are re-exported where
//! the list names them.

pub mod atomic;
pub mod error;
mod pose;
mod schema;
pub mod temp_files;
pub mod values;
mod yaml_locate;

pub use atomic::{commit_all, write_atomic, write_atomic_unsynced, TempFile};
pub use error::{load_yaml, parse_yaml, read_text, FileError};
pub use pose::{PoseError, PoseFile};
pub use values::{Accel, AngleDeg, AtLeastOne, Finite, LimitDeg, Margin, NonNegative, Positive, Speed, Vec3};

/// Tests that use the registry take it shared; the one that sweeps it takes it alone.
#[cfg(test)]
static TEST_REGISTRY: std::sync::RwLock<()> = std::sync::RwLock::new(());
