//! Checks of each row on its own: angle limits, stage travel, cable lengths against the angles,
//! motor steps against the cable lengths.

use kinematics::{cable_map, KinematicsError, Robot};
use planner::scene::Stage;

use super::report::{Violation, ViolationKind};
use crate::schedule::{MotorSteps, Schedule};

/// Slack on an angle limit (rad), as [`Robot::check_angles`] allows it.
const ANGLE_SLACK: f64 = 1e-12;

fn row_violation(t: f64, kind: ViolationKind, what: String, value: f64, limit: f64) -> Violation {
    Violation { rows: None, t, t_end: None, kind, what, value: Some(value), limit: Some(limit), pair: None }
}

/// Angle limits of every section at every row. `Robot::check_angles` decides; it stops at the
/// first bad section, so each section of a failing row is then measured to report them all.
pub(crate) fn check_angles(robot: &Robot, schedule: &Schedule, out: &mut Vec<Violation>) -> Vec<bool> {
    let mut ok = Vec::with_capacity(schedule.rows.len());
    for r in &schedule.rows {
        let fine = robot.check_angles(&r.angles).is_ok();
        if !fine {
            for (i, (&a, s)) in r.angles.iter().zip(robot.sections()).enumerate() {
                if !(a.is_finite() && a.abs() <= s.limit + ANGLE_SLACK) {
                    out.push(row_violation(
                        r.t,
                        ViolationKind::AngleLimit,
                        format!("alpha{}", i + 1),
                        a.abs(),
                        s.limit,
                    ));
                }
            }
        }
        ok.push(fine);
    }
    ok
}

/// Stage travel at every row.
pub(crate) fn check_travel(stage: &Stage, schedule: &Schedule, out: &mut Vec<Violation>) -> Vec<bool> {
    let [min, max] = stage.travel;
    schedule
        .rows
        .iter()
        .map(|r| {
            let x = r.stage.unwrap_or(0.0);
            let bound = if x < min {
                Some(min)
            } else if x > max {
                Some(max)
            } else {
                None
            };
            if let Some(b) = bound {
                out.push(row_violation(r.t, ViolationKind::StageTravel, "stage".into(), x, b));
            }
            bound.is_none()
        })
        .collect()
}

/// Every listed cable length against the cable map at the row's angles; returns the largest
/// difference (mm).
pub(crate) fn check_lengths(
    robot: &Robot,
    schedule: &Schedule,
    tolerance: f64,
    out: &mut Vec<Violation>,
) -> Result<f64, KinematicsError> {
    let mut worst: f64 = 0.0;
    let mut expected = Vec::with_capacity(robot.cables().len());
    for r in &schedule.rows {
        cable_map::cable_lengths_into(robot, &r.angles, &mut expected)?;
        for ((name, &listed), &computed) in schedule.cable_names.iter().zip(&r.cables).zip(&expected) {
            let error = (listed - computed).abs();
            // A NaN counts as wrong, not as "no error".
            worst = if error.is_nan() { f64::INFINITY } else { worst.max(error) };
            if error.is_nan() || error > tolerance {
                out.push(row_violation(r.t, ViolationKind::CableLength, name.clone(), error, tolerance));
            }
        }
    }
    Ok(worst)
}

/// Every interval between consecutive rows is `period` (s), to 1e-9 s.
pub(crate) fn check_period(schedule: &Schedule, period: f64, out: &mut Vec<Violation>) {
    for w in schedule.rows.windows(2) {
        let h = w[1].t - w[0].t;
        if (h - period).abs() > 1e-9 {
            out.push(Violation {
                rows: None,
                t: w[0].t,
                t_end: Some(w[1].t),
                kind: ViolationKind::Gap,
                what: "t".into(),
                value: Some(h),
                limit: Some(period),
                pair: None,
            });
        }
    }
}

/// Row violations (no `t_end`, in row order) of the same kind and column on consecutive rows
/// merged into one per run: `t` its first row, `t_end` its last, the value the one farthest
/// from the limit.
/// Passing rows a run of one row check may hold between two failing rows (0.1 s at the
/// clinic's 10 ms): an error that flickers around the tolerance (a schedule rounded to 6
/// decimals) is one run, not one per stretch of rows above it.
pub(crate) const RUN_GAP_ROWS: usize = 10;

pub(crate) fn group_runs(violations: Vec<Violation>, schedule: &Schedule) -> Vec<Violation> {
    let index = |t: f64| schedule.rows.binary_search_by(|r| r.t.total_cmp(&t)).ok();
    let beyond = |v: &Violation| match (v.value, v.limit) {
        (Some(a), Some(b)) if !(a - b).is_nan() => (a - b).abs(),
        _ => f64::INFINITY,
    };
    let mut out: Vec<Violation> = Vec::with_capacity(violations.len());
    // Per (kind, column): the index in `out` of its open run and that run's last row.
    let mut open: std::collections::HashMap<(ViolationKind, String), (usize, usize)> = Default::default();
    for v in violations {
        let row = index(v.t);
        let key = (v.kind, v.what.clone());
        let extends = match (open.get(&key), row) {
            (Some(&(i, last)), Some(k)) if v.t_end.is_none() && k > last && k <= last + 1 + RUN_GAP_ROWS => Some(i),
            _ => None,
        };
        match extends {
            Some(i) => {
                let run = &mut out[i];
                run.t_end = Some(v.t);
                run.rows = Some(run.rows.unwrap_or(1) + 1);
                if beyond(&v) > beyond(run) {
                    (run.value, run.limit) = (v.value, v.limit);
                }
                open.insert(key, (i, row.unwrap_or_default()));
            }
            None => {
                if let (Some(k), None) = (row, v.t_end) {
                    open.insert(key, (out.len(), k));
                }
                out.push(v);
            }
        }
    }
    out
}

/// Listed motor steps against those the listed cable lengths give.
pub(crate) fn check_steps(motor: &MotorSteps, schedule: &Schedule, listed: &[Vec<i64>], out: &mut Vec<Violation>) {
    for (r, counts) in schedule.rows.iter().zip(listed) {
        for (i, (&l, &got)) in r.cables.iter().zip(counts).enumerate() {
            let want = motor.steps(i, l);
            if got != want {
                let what = format!("{}_steps", schedule.cable_names[i]);
                out.push(row_violation(r.t, ViolationKind::MotorSteps, what, got as f64, want as f64));
            }
        }
    }
}
