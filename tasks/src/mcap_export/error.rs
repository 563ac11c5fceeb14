//! What can go wrong exporting an MCAP file.

use std::path::PathBuf;

use planner::collision::CollisionError;
use thiserror::Error;

/// Why the MCAP file could not be written. Nothing is left at the target path when any of
/// these is returned.
#[derive(Debug, Error)]
pub enum McapError {
    #[error("the schedule has no rows")]
    EmptySchedule,
    #[error("schedule row {row}: {what}")]
    BadRow { row: usize, what: String },
    #[error("event {index} (`{name}`): {what}")]
    BadEvent { index: usize, name: String, what: String },
    #[error("MCAP option {option}: {what}")]
    BadOption { option: &'static str, what: String },
    /// The scene's robot or stage rejects a row (an angle beyond its limit, the stage outside
    /// its travel), or its solids cannot be modelled.
    #[error("schedule row {row}: {source}")]
    Robot {
        row: usize,
        #[source]
        source: CollisionError,
    },
    #[error(transparent)]
    Collision(#[from] CollisionError),
    /// The planned contacts could not be computed (`crate::contacts`).
    #[error("the planned contacts: {0}")]
    Contacts(#[from] crate::contacts::ContactsError),
    /// The clearance and speed trace of the rules could not be measured.
    #[error("measuring the clearance and the swab's speed: {0}")]
    Trace(#[from] crate::validate::ValidateError),
    #[error("solid `{name}` cannot be drawn: {what}")]
    BadSolid { name: String, what: String },
    #[error("cannot encode a message as JSON: {0}")]
    Json(#[from] serde_json::Error),
    #[error("MCAP writer: {0}")]
    Mcap(#[from] mcap::McapError),
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
}
