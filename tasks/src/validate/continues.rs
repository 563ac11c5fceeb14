//! What a schedule that continues another (an abort's retreat from motion) must match at its
//! start, taken from the continued schedule's own rows: the state at `at` (angles, cable
//! lengths, stage) and each drive's speed over the interval before it, so the validator can check
//! "same position and velocity at `at`, acceleration within the limits across it" in place of
//! "at rest at the start".

use thiserror::Error;

use planner::timing::ControlPeriod;

use crate::schedule::{Schedule, ScheduleRow};

/// The continued schedule at the join.
#[derive(Debug, Clone, PartialEq)]
pub struct Continues {
    /// The join's time in the continued schedule (s, on a tick).
    pub at: f64,
    /// The continued schedule's row at `at`.
    pub row: ScheduleRow,
    /// Per cable, then the stage when there is one: the speed over the interval ending at `at`
    /// (mm/s; 0 at the continued schedule's first row).
    pub incoming: Vec<f64>,
}

/// Why a join cannot be taken from the continued schedule.
#[derive(Debug, Error, PartialEq)]
pub enum ContinuesError {
    #[error("the continued schedule has no rows")]
    NoRows,
    #[error("time {at} s is outside the continued schedule ({first} to {last} s, to half a control period)")]
    Outside { at: f64, first: f64, last: f64 },
    #[error("the continued schedule has no row at {t} s (its rows must be every control period)")]
    NoRow { t: f64 },
}

impl Continues {
    /// The join at `at` (snapped to the nearest tick of `period`) in `schedule`.
    pub fn from_schedule(schedule: &Schedule, at: f64, period: ControlPeriod) -> Result<Self, ContinuesError> {
        let rows = &schedule.rows;
        let (Some(first), Some(last)) = (rows.first(), rows.last()) else {
            return Err(ContinuesError::NoRows);
        };
        let outside = || ContinuesError::Outside { at, first: first.t, last: last.t };
        let tick = period.nearest(at).ok_or_else(outside)?;
        let (k0, k1) = (period.nearest(first.t).ok_or_else(outside)?, period.nearest(last.t).ok_or_else(outside)?);
        if tick < k0 || tick > k1 {
            return Err(outside());
        }
        let row_at = |k| rows.iter().find(|r| period.nearest(r.t) == Some(k));
        let t = period.seconds(tick);
        let row = row_at(tick).ok_or(ContinuesError::NoRow { t })?.clone();
        let values = |r: &ScheduleRow| r.cables.iter().copied().chain(r.stage).collect::<Vec<f64>>();
        let incoming = if tick == k0 {
            vec![0.0; values(&row).len()]
        } else {
            let prev = row_at(tick - 1).ok_or(ContinuesError::NoRow { t: period.seconds(tick - 1) })?;
            let h = row.t - prev.t;
            values(prev).iter().zip(values(&row)).map(|(a, b)| (b - a) / h).collect()
        };
        Ok(Self { at: t, row, incoming })
    }
}
