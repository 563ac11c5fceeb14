//! The strict CSV reader: a schedule file, written by [`Schedule::write_csv`] or by hand, checked
//! against the robot it is for.
//!
//! Accepted: exactly the layout of `layout` for this robot (`t`, optional `step`,
//! `alpha1..alphaN`, the robot's cable names in order, optional `stage`, optional `<cable>_steps`
//! for every cable); cells separated by `,` with no surrounding whitespace and no quoting; `\n`
//! or `\r\n` line ends; a final newline or none. A `step` cell is a phase's name
//! ([`Phase`]'s strings); any other name is an error at that cell. Numbers are finite decimals (`f64` syntax), step
//! counts integers; times start at 0 and strictly increase; no empty lines; at least one row.
//! A time is read as the nearest tick of the control period (any time within half a tick of
//! `k·period` is that tick, stored as its exact time), so each row must be on a later tick than
//! the one before: a time off by more than half a tick lands on a neighbour's and is refused.
//! Every error names the file, the 1-based line and column (in characters) and what was
//! expected there.

use std::path::{Path, PathBuf};

use kinematics::Robot;
use planner::timing::ControlPeriod;

use super::layout::{columns, STEPS_SUFFIX};
use super::{MotorSteps, Schedule, ScheduleError, ScheduleRow};
use crate::sequencer::Phase;

/// Which optional columns the reader demands.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ReadOptions {
    /// `Some(true)`: the `stage` column must be there (the scene has a stage); `Some(false)`: it
    /// must not; `None`: either.
    pub stage: Option<bool>,
    /// The control period the times are ticks of; `None`: [`super::DEFAULT_CONTROL_PERIOD`].
    pub period: Option<ControlPeriod>,
}

/// A schedule read from a file, with its motor-step columns when it had them.
#[derive(Debug, Clone, PartialEq)]
pub struct ScheduleFile {
    pub schedule: Schedule,
    /// Per row, one step count per cable, when the file has `<cable>_steps` columns.
    pub motor_steps: Option<Vec<Vec<i64>>>,
    /// The 1-based line of each row in the file, for reports.
    pub lines: Vec<usize>,
    /// The 1-based column of each row's `step` cell (empty without a `step` column).
    pub step_columns: Vec<usize>,
}

impl ScheduleFile {
    /// Where row `row`'s `step` cell is: its line and column (the row's first cell without a
    /// `step` column).
    pub fn step_cell(&self, row: usize) -> (usize, usize) {
        (self.lines.get(row).copied().unwrap_or(1), self.step_columns.get(row).copied().unwrap_or(1))
    }
}

impl Schedule {
    /// Reads and checks a CSV schedule for `robot`.
    pub fn read_csv(path: &Path, robot: &Robot, options: ReadOptions) -> Result<ScheduleFile, ScheduleError> {
        let bytes = std::fs::read(path).map_err(|source| ScheduleError::Io { path: path.to_path_buf(), source })?;
        let text = match std::str::from_utf8(&bytes) {
            Ok(t) => t,
            Err(e) => {
                let valid = std::str::from_utf8(&bytes[..e.valid_up_to()]).unwrap_or_default();
                let line = valid.matches('\n').count() + 1;
                let column = valid.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
                return Err(ScheduleError::Parse {
                    path: path.to_path_buf(),
                    line,
                    column,
                    what: "the file is not UTF-8 text".into(),
                });
            }
        };
        parse_csv(text, path, robot, options)
    }
}

/// One comma-separated cell and its 1-based column.
struct CellAt<'a> {
    text: &'a str,
    column: usize,
}

fn split_cells(line: &str) -> Vec<CellAt<'_>> {
    let mut out = Vec::new();
    let mut column = 1;
    for text in line.split(',') {
        out.push(CellAt { text, column });
        column += text.chars().count() + 1;
    }
    out
}

/// Parses CSV text; `path` only names the file in errors.
pub fn parse_csv(text: &str, path: &Path, robot: &Robot, options: ReadOptions) -> Result<ScheduleFile, ScheduleError> {
    let err = |line: usize, column: usize, what: String| ScheduleError::Parse {
        path: PathBuf::from(path),
        line,
        column,
        what,
    };
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    // `split('\n')` keeps a final empty piece after the last newline; that is not a line.
    let mut lines: Vec<&str> = text.split('\n').collect();
    if lines.last() == Some(&"") {
        lines.pop();
    }
    let lines: Vec<&str> = lines.into_iter().map(|l| l.strip_suffix('\r').unwrap_or(l)).collect();
    let Some(header) = lines.first() else {
        return Err(err(1, 1, "the file is empty; expected a header line starting with `t`".into()));
    };

    // The header: match it against the robot column by column, the optional columns where they
    // may stand.
    let dof = robot.dof();
    let names: Vec<String> = robot.cables().iter().map(|c| c.name.clone()).collect();
    let cells = split_cells(header);
    let mut k = 0;
    // Matches the next header cell against `name`, advancing `k`.
    let expect = |k: &mut usize, name: &str, why: &str| -> Result<(), ScheduleError> {
        match cells.get(*k) {
            Some(c) if c.text == name => {
                *k += 1;
                Ok(())
            }
            Some(c) => Err(err(1, c.column, format!("expected column `{name}` ({why}), found `{}`", c.text))),
            None => Err(err(
                1,
                header.chars().count() + 1,
                format!("the header ends early; expected column `{name}` ({why})"),
            )),
        }
    };
    expect(&mut k, "t", "time in s, the first column")?;
    let has_step = cells.get(1).is_some_and(|c| c.text == "step");
    if has_step {
        k += 1;
    }
    for i in 1..=dof {
        expect(&mut k, &format!("alpha{i}"), &format!("angle of section {i} in rad; the robot has {dof} sections"))?;
    }
    for (i, n) in names.iter().enumerate() {
        expect(&mut k, n, &format!("length of cable {} in mm, in the robot file's cable order", i + 1))?;
    }
    let stage_here = cells.get(k).is_some_and(|c| c.text == "stage");
    match (options.stage, stage_here) {
        (Some(false), true) => {
            return Err(err(1, cells[k].column, "unexpected column `stage`: the scene has no stage".into()));
        }
        (Some(true), false) => {
            expect(&mut k, "stage", "stage position in mm; the scene has a stage")?;
        }
        (_, true) => k += 1,
        (_, false) => {}
    }
    let has_stage = stage_here;
    let has_steps = cells.get(k).is_some_and(|c| c.text.ends_with(STEPS_SUFFIX));
    if has_steps {
        let first = cells[k].column;
        for n in &names {
            expect(&mut k, &format!("{n}{STEPS_SUFFIX}"), "motor steps of every cable, in cable order")?;
        }
        // Step columns are only meaningful when the robot says how to count them.
        MotorSteps::from_robot(robot).map_err(|e| err(1, first, format!("motor-step columns: {e}")))?;
    }
    if let Some(c) = cells.get(k) {
        let full = columns(dof, &names, has_step, has_stage, has_steps);
        let what = format!("unexpected column `{}`; the header should end here ({})", c.text, full.join(","));
        return Err(err(1, c.column, what));
    }
    let width = k;

    let mut rows = Vec::with_capacity(lines.len().saturating_sub(1));
    let mut motor_steps = has_steps.then(Vec::new);
    let mut row_lines = Vec::with_capacity(lines.len().saturating_sub(1));
    let mut step_columns = Vec::new();
    let period = options.period.unwrap_or(super::DEFAULT_CONTROL_PERIOD);
    // The previous row's tick and its time as written.
    let mut previous: Option<(u64, f64)> = None;
    for (i, line) in lines.iter().enumerate().skip(1) {
        let n = i + 1;
        if line.is_empty() {
            return Err(err(n, 1, format!("empty line; expected a row of {width} values")));
        }
        let cells = split_cells(line);
        if cells.len() < width {
            return Err(err(
                n,
                line.chars().count() + 1,
                format!("the row ends after {} values; expected {width} (one per header column)", cells.len()),
            ));
        }
        if cells.len() > width {
            return Err(err(
                n,
                cells[width].column,
                format!("{} values; expected {width} (one per header column)", cells.len()),
            ));
        }
        let number = |c: &CellAt, what: &str| -> Result<f64, ScheduleError> {
            if c.text.trim() != c.text || c.text.is_empty() {
                return Err(err(n, c.column, format!("expected {what} (a number, no spaces), found `{}`", c.text)));
            }
            match c.text.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(err(n, c.column, format!("expected {what} (a finite number), found `{}`", c.text))),
            }
        };
        let mut it = cells.iter();
        let mut next = || it.next().ok_or_else(|| err(n, 1, "internal: row shorter than checked".into()));
        let tc = next()?;
        let t = number(tc, "the time in s")?;
        let Some(tick) = period.nearest(t) else {
            return Err(err(n, tc.column, format!("expected a time from 0 s, found {t} s")));
        };
        match previous {
            None if tick != 0 => {
                return Err(err(
                    n,
                    tc.column,
                    format!(
                        "the first time is {t} s; expected 0 (to half a control period of {} s)",
                        period.as_seconds()
                    ),
                ))
            }
            Some((p, pt)) if tick <= p => {
                return Err(err(
                    n,
                    tc.column,
                    format!(
                        "time {t} s is not on a later control period ({} s) than the previous row's {pt} s; \
                         times must strictly increase, each within half a period of a multiple of it",
                        period.as_seconds()
                    ),
                ));
            }
            _ => {}
        }
        previous = Some((tick, t));
        let t = period.seconds(tick);
        let step = if has_step {
            let c = next()?;
            let phase = c.text.parse::<Phase>().map_err(|e| err(n, c.column, e.to_string()))?;
            step_columns.push(c.column);
            Some(phase)
        } else {
            None
        };
        let mut angles = Vec::with_capacity(dof);
        for s in 1..=dof {
            angles.push(number(next()?, &format!("alpha{s} in rad"))?);
        }
        let mut cables = Vec::with_capacity(names.len());
        for name in &names {
            cables.push(number(next()?, &format!("the length of {name} in mm"))?);
        }
        let stage = if has_stage { Some(number(next()?, "the stage position in mm")?) } else { None };
        if let Some(all) = motor_steps.as_mut() {
            let mut counts = Vec::with_capacity(names.len());
            for name in &names {
                let c = next()?;
                let v = c.text.parse::<i64>().map_err(|_| {
                    err(n, c.column, format!("expected the motor steps of {name} (an integer), found `{}`", c.text))
                })?;
                counts.push(v);
            }
            all.push(counts);
        }
        rows.push(ScheduleRow { t, step, angles, cables, stage });
        row_lines.push(n);
    }
    if rows.is_empty() {
        return Err(err(2, 1, "no rows; expected at least one row after the header".into()));
    }
    Ok(ScheduleFile {
        schedule: Schedule { cable_names: names, has_stage, has_step, rows },
        motor_steps,
        lines: row_lines,
        step_columns,
    })
}
