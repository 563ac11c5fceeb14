//! Timed motions joined end to end into one trajectory and its schedule, each row named by the
//! phase of its motion; shared by the procedure and the abort planner.

use thiserror::Error;

use kinematics::Robot;
use planner::space::Config;
use planner::timing::{TimingError, Trajectory};

use super::phase::Phase;
use super::sequence::Piece;
use crate::schedule::{Schedule, ScheduleError};

/// Rows this close to a motion's end time belong to that motion (s).
pub const TIME_EPS: f64 = 1e-6;

/// Pieces joined: the trajectory, its schedule and each piece's end time.
#[derive(Debug, Clone)]
pub struct Assembly {
    pub trajectory: Trajectory,
    /// Resampled at the control period; every row named by its motion's phase.
    pub schedule: Schedule,
    /// Start and end time of each piece, in order.
    pub spans: Vec<(f64, f64)>,
}

/// Why the pieces do not join.
#[derive(Debug, Error)]
pub enum AssemblyError {
    #[error("the trajectory: {0}")]
    Trajectory(#[source] TimingError),
    #[error("the schedule: {0}")]
    Schedule(#[source] ScheduleError),
}

/// The index of the piece a row at `t` belongs to: the first one ending at or after `t` (within
/// [`TIME_EPS`]), the last one past the end; `None` without pieces. `ends` is ascending.
pub fn piece_at(ends: impl ExactSizeIterator<Item = f64> + Clone, t: f64) -> Option<usize> {
    let n = ends.len();
    if n == 0 {
        return None;
    }
    Some(ends.take(n - 1).position(|e| t <= e + TIME_EPS).unwrap_or(n - 1))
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
    let (mut times, mut configs) = (vec![0.0], vec![first]);
    let mut spans = Vec::with_capacity(pieces.len());
    let mut t = 0.0;
    for p in pieces {
        let tr = &p.trajectory;
        for (&dt, q) in tr.times.iter().zip(&tr.configs).skip(1) {
            times.push(t + dt);
            configs.push(q.clone());
        }
        let t1 = t + tr.duration();
        spans.push((t, t1));
        t = t1;
    }
    let trajectory = Trajectory::new(times, configs).map_err(AssemblyError::Trajectory)?;
    let mut schedule =
        Schedule::from_trajectory(robot, &trajectory, has_stage, period).map_err(AssemblyError::Schedule)?;
    // Rows come in time order: the piece index only moves forward.
    let mut j = 0;
    for row in &mut schedule.rows {
        while j + 1 < spans.len() && row.t > spans[j].1 + TIME_EPS {
            j += 1;
        }
        row.step = Some(pieces.get(j).map_or(Phase::Start, |p| p.phase));
    }
    schedule.has_step = true;
    Ok(Assembly { trajectory, schedule, spans })
}
