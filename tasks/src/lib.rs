//! Task model, sequencer, schedules, MCAP export and dry runs of the swab procedure.

pub mod schedule;
