//! The CSV form of a schedule: one header line of column names (see [`super::layout`]), then one
//! line per row, comma-separated, no quoting, `\n` line ends, a final newline.
//!
//! Numbers are printed with Rust's `{}` for `f64` (the shortest decimal that reads back to the
//! same bits, no exponent), so the file is deterministic and reads back exactly; a row's time is
//! the nearest double to its tick's exact decimal, so it prints as that decimal; motor steps are
//! integers; step names are bare text (the writer refuses names with `,`, `"` or line breaks).

use std::fmt::Write as _;
use std::path::Path;

use super::layout::Cell;
use super::{MotorSteps, Schedule, ScheduleError};

/// What to write besides the schedule's own columns.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct WriteOptions {
    /// Adds a `<cable>_steps` column per cable (see [`MotorSteps`]).
    pub motor_steps: Option<MotorSteps>,
    /// Leaves the file unsynced to disk ([`files::write_atomic_unsynced`]): still whole or
    /// absent for every reader, but not kept through a power loss.
    pub unsynced: bool,
}

impl Schedule {
    /// The CSV text of the schedule.
    pub fn to_csv(&self, options: &WriteOptions) -> Result<String, ScheduleError> {
        let steps = options.motor_steps.as_ref();
        self.check_writable(steps)?;
        let mut out = self.columns(steps.is_some()).join(",");
        out.push('\n');
        for row in 0..self.rows.len() {
            for (i, cell) in self.cells(row, steps).into_iter().enumerate() {
                if i > 0 {
                    out.push(',');
                }
                // Writing into a String cannot fail.
                let _ = match cell {
                    Cell::Num(v) => write!(out, "{v}"),
                    Cell::Int(v) => write!(out, "{v}"),
                    Cell::Text(s) => write!(out, "{s}"),
                };
            }
            out.push('\n');
        }
        Ok(out)
    }

    /// Writes the CSV (no motor steps) to `path`, whole or not at all.
    pub fn write_csv(&self, path: &Path) -> Result<(), ScheduleError> {
        self.write_csv_with(path, &WriteOptions::default())
    }

    /// Writes the CSV with `options` to `path`, whole or not at all.
    pub fn write_csv_with(&self, path: &Path, options: &WriteOptions) -> Result<(), ScheduleError> {
        let text = self.to_csv(options)?;
        let write = if options.unsynced { files::write_atomic_unsynced } else { files::write_atomic };
        write(path, text.as_bytes()).map_err(|source| ScheduleError::Io { path: path.to_path_buf(), source })
    }
}
