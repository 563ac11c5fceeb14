//! Timed motions joined end to end into one trajectory and its schedule, each row named by the
//! phase of its motion; shared by the procedure and the abort planner.
//!
//! Every piece lasts a whole number of ticks of the control period (the time scaling rounds its
//! duration up, a dwell is whole ticks), so the join is on integer ticks: piece `i` runs from
//! tick `k_i` to `k_i + n_i`, every row's time is the exact time of its tick, the last row is
//! the end tick, and no float time is ever summed.

use thiserror::Error;

use kinematics::Robot;
use planner::space::Config;
use planner::timing::{ControlPeriod, Tick, TimingError, Trajectory};

use super::phase::Phase;
use super::sequence::Piece;
use crate::schedule::{Schedule, ScheduleError};

/// Pieces joined: the trajectory, its schedule and each piece's end time.
#[derive(Debug, Clone)]
pub struct Assembly {
    pub trajectory: Trajectory,
    /// Resampled at the control period; every row named by its motion's phase.
    pub schedule: Schedule,
    /// Start and end tick of each piece, in order.
    pub spans: Vec<(Tick, Tick)>,
    pub period: ControlPeriod,
}

impl Assembly {
    /// Start and end time of each piece (s, exact), in order.
    pub fn span_seconds(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.spans.iter().map(|&(a, b)| (self.period.seconds(a), self.period.seconds(b)))
    }
}

/// Why the pieces do not join.
#[derive(Debug, Error)]
pub enum AssemblyError {
    #[error("the trajectory: {0}")]
    Trajectory(#[source] TimingError),
    #[error("the schedule: {0}")]
    Schedule(#[source] ScheduleError),
    /// A piece's sample is not on a tick of the control period (the time scaling puts it there).
    #[error("piece {piece} (`{label}`): its sample at {t} s is not on a tick of the control period")]
    OffTick { piece: usize, label: String, t: f64 },
}

/// Joins `pieces` (each from t = 0) starting at `first`; rows are named by their piece's phase,
/// [`Phase::Start`] when there is none.
pub fn assemble(
    robot: &Robot,
    has_stage: bool,
    period: f64,
    first: Config,
    pieces: &[&Piece],
) -> Result<Assembly, AssemblyError> {
    let period = ControlPeriod::from_seconds(period).map_err(AssemblyError::Trajectory)?;
    let (mut times, mut configs) = (vec![0.0], vec![first]);
    let mut spans = Vec::with_capacity(pieces.len());
    let mut start: Tick = 0;
    for (i, p) in pieces.iter().enumerate() {
        let tr = &p.trajectory;
        let off_tick = |t: f64| AssemblyError::OffTick { piece: i, label: p.label.clone(), t };
        for (&dt, q) in tr.times.iter().zip(&tr.configs).skip(1) {
            let k = period.exact(dt).ok_or_else(|| off_tick(dt))?;
            times.push(period.seconds(start + k));
            configs.push(q.clone());
        }
        let end = start + tr.ticks(period).ok_or_else(|| off_tick(tr.duration()))?;
        spans.push((start, end));
        start = end;
    }
    let trajectory = Trajectory::new(times, configs).map_err(AssemblyError::Trajectory)?;
    let mut schedule = Schedule::from_trajectory(robot, &trajectory, has_stage, period.as_seconds())
        .map_err(AssemblyError::Schedule)?;
    // Rows come in time order: the piece index only moves forward.
    let mut j = 0;
    for (k, row) in schedule.rows.iter_mut().enumerate() {
        while j + 1 < spans.len() && k as Tick > spans[j].1 {
            j += 1;
        }
        row.step = Some(pieces.get(j).map_or(Phase::Start, |p| p.phase));
    }
    schedule.has_step = true;
    Ok(Assembly { trajectory, schedule, spans, period })
}
