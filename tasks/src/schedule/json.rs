//! The JSON form of a schedule, the same table as the CSV:
//!
//! ```json
//! {"schema_version":2,"columns":["t","alpha1",...,"c1",...,"stage"],"rows":[[0.0,0.0,...],...]}
//! ```
//!
//! `columns` are the CSV header's names in order (see [`super::layout`]); each row is an array
//! of the same length: numbers (s, rad, mm; printed shortest round-trip), the step name as a
//! string, motor steps as integers. Arrays rather than one object per row keep a long schedule
//! compact and the column order explicit.

use std::path::Path;

use serde_json::{Map, Value};

use super::layout::Cell;
use super::{Schedule, ScheduleError, WriteOptions};

/// The version of this layout.
pub const JSON_SCHEMA_VERSION: u32 = crate::SCHEMA_VERSION;

impl Schedule {
    /// The JSON value of the schedule.
    pub fn to_json(&self, options: &WriteOptions) -> Result<Value, ScheduleError> {
        let steps = options.motor_steps.as_ref();
        self.check_writable(steps)?;
        let rows = (0..self.rows.len())
            .map(|row| {
                Value::Array(
                    self.cells(row, steps)
                        .into_iter()
                        .map(|c| match c {
                            // Finite, checked above, so `from_f64` always succeeds.
                            Cell::Num(v) => serde_json::Number::from_f64(v).map_or(Value::Null, Value::Number),
                            Cell::Int(v) => Value::from(v),
                            Cell::Text(s) => Value::from(s),
                        })
                        .collect(),
                )
            })
            .collect();
        let mut out = Map::new();
        out.insert("schema_version".into(), Value::from(JSON_SCHEMA_VERSION));
        out.insert("columns".into(), Value::from(self.columns(steps.is_some())));
        out.insert("rows".into(), Value::Array(rows));
        Ok(Value::Object(out))
    }

    /// The JSON form as the file holds it: one line and a newline.
    pub fn to_json_text(&self, options: &WriteOptions) -> Result<String, ScheduleError> {
        let mut text = serde_json::to_string(&self.to_json(options)?)?;
        text.push('\n');
        Ok(text)
    }

    /// Writes the JSON form (one line and a newline) to `path`, whole or not at all.
    pub fn write_json(&self, path: &Path, options: &WriteOptions) -> Result<(), ScheduleError> {
        let text = self.to_json_text(options)?;
        files::write_atomic(path, text.as_bytes())
            .map_err(|source| ScheduleError::Io { path: path.to_path_buf(), source })
    }
}
