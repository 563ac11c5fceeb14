//! Sequencer, schedules, MCAP export and dry runs of the swab procedure.

pub mod abort;
pub mod guided;
pub mod mcap_export;
pub mod plot;
pub mod regression;
pub mod schedule;
pub mod sequencer;
pub mod steps;
pub mod sweep;
pub mod validate;
