//! The column layout shared by the CSV and JSON forms:
//! `t`, then `step` (when the rows carry step names), `alpha1..alphaN`, the cable names in the
//! robot file's order, `stage` (when the scene has one), then `<cable>_steps` for every cable
//! when motor steps are wanted.

use super::{MotorSteps, Schedule, ScheduleError};

/// One value of a row, as the writers print it.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Cell {
    Num(f64),
    Int(i64),
    Text(String),
}

/// The suffix of a motor-step column.
pub const STEPS_SUFFIX: &str = "_steps";

/// The column names, in order.
pub fn columns(dof: usize, cable_names: &[String], has_step: bool, has_stage: bool, steps: bool) -> Vec<String> {
    let mut out = vec!["t".to_string()];
    if has_step {
        out.push("step".into());
    }
    out.extend((1..=dof).map(|i| format!("alpha{i}")));
    out.extend(cable_names.iter().cloned());
    if has_stage {
        out.push("stage".into());
    }
    if steps {
        out.extend(cable_names.iter().map(|c| format!("{c}{STEPS_SUFFIX}")));
    }
    out
}

impl Schedule {
    /// Number of angle columns (from the first row; 0 for an empty schedule).
    pub fn dof(&self) -> usize {
        self.rows.first().map_or(0, |r| r.angles.len())
    }

    /// The column names of this schedule's CSV/JSON form.
    pub fn columns(&self, steps: bool) -> Vec<String> {
        columns(self.dof(), &self.cable_names, self.has_step, self.has_stage, steps)
    }

    /// Checks what the writers rely on: consistent row shapes, finite numbers, step names that
    /// need no quoting, times strictly increasing from 0.
    pub(crate) fn check_writable(&self, steps: Option<&MotorSteps>) -> Result<(), ScheduleError> {
        let dof = self.dof();
        let cables = self.cable_names.len();
        if let Some(s) = steps {
            if s.straight.len() != cables {
                return Err(ScheduleError::BadRow {
                    row: 0,
                    what: format!("motor steps for {} cables, the schedule has {cables}", s.straight.len()),
                });
            }
        }
        for name in &self.cable_names {
            check_name(name).map_err(|what| ScheduleError::BadRow { row: 0, what: format!("cable name: {what}") })?;
        }
        let mut previous = None;
        for (row, r) in self.rows.iter().enumerate() {
            let bad = |what: String| ScheduleError::BadRow { row, what };
            if r.angles.len() != dof || r.cables.len() != cables {
                return Err(bad(format!(
                    "{} angles and {} cable lengths, expected {dof} and {cables}",
                    r.angles.len(),
                    r.cables.len()
                )));
            }
            if r.stage.is_some() != self.has_stage {
                return Err(bad(format!(
                    "stage is {}, the schedule says has_stage = {}",
                    r.stage.is_some(),
                    self.has_stage
                )));
            }
            match (&r.step, self.has_step) {
                (Some(_), true) => {}
                (None, true) => return Err(bad("no step name, the schedule says has_step = true".into())),
                // A name with has_step = false is simply not written.
                (_, false) => {}
            }
            let non_finite = std::iter::once(("t".to_string(), r.t))
                .chain(r.angles.iter().enumerate().map(|(i, &a)| (format!("alpha{}", i + 1), a)))
                .chain(self.cable_names.iter().cloned().zip(r.cables.iter().copied()))
                .chain(r.stage.map(|s| ("stage".to_string(), s)))
                .find(|(_, v)| !v.is_finite());
            if let Some((column, _)) = non_finite {
                return Err(ScheduleError::NonFinite { row, t: r.t, column });
            }
            match previous {
                None if r.t != 0.0 => return Err(bad(format!("the first time is {} s, expected 0", r.t))),
                Some(p) if r.t <= p => return Err(bad(format!("time {} s is not after {} s", r.t, p))),
                _ => {}
            }
            previous = Some(r.t);
        }
        Ok(())
    }

    /// The cells of row `row`, in column order.
    pub(crate) fn cells(&self, row: usize, steps: Option<&MotorSteps>) -> Vec<Cell> {
        let r = &self.rows[row];
        let mut out = vec![Cell::Num(r.t)];
        if self.has_step {
            out.push(Cell::Text(r.step.map(|p| p.to_string()).unwrap_or_default()));
        }
        out.extend(r.angles.iter().map(|&a| Cell::Num(a)));
        out.extend(r.cables.iter().map(|&l| Cell::Num(l)));
        if self.has_stage {
            out.push(Cell::Num(r.stage.unwrap_or(0.0)));
        }
        if let Some(s) = steps {
            out.extend(s.all(&r.cables).into_iter().map(Cell::Int));
        }
        out
    }
}

/// Why a name cannot be a schedule cell.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub(crate) enum NameError {
    #[error("is empty")]
    Empty,
    #[error("{name:?} has leading or trailing whitespace")]
    Whitespace { name: String },
    #[error("{name:?} contains {found:?}, which a schedule cell may not hold")]
    Forbidden { name: String, found: char },
}

/// A name that a CSV cell can hold without quoting and reads back unchanged.
pub(crate) fn check_name(name: &str) -> Result<(), NameError> {
    if name.is_empty() {
        return Err(NameError::Empty);
    }
    if name.trim() != name {
        return Err(NameError::Whitespace { name: name.to_string() });
    }
    if let Some(found) = name.chars().find(|c| matches!(c, ',' | '"' | '\n' | '\r') || c.is_control()) {
        return Err(NameError::Forbidden { name: name.to_string(), found });
    }
    Ok(())
}
