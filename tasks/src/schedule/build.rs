//! A schedule from a trajectory: resampled at the control period, each row's cable lengths
//! computed from its angles by the cable map.

use kinematics::{cable_map, Robot};
use planner::timing::{ControlPeriod, Trajectory};

use super::{Schedule, ScheduleError, ScheduleRow};

/// The default control period (s).
pub const DEFAULT_PERIOD: f64 = 0.01;

/// The default control period as whole nanoseconds (the same 0.01 s).
pub const DEFAULT_CONTROL_PERIOD: ControlPeriod = match ControlPeriod::from_nanos(10_000_000) {
    Some(p) => p,
    None => panic!("the default control period is not zero"),
};

impl Schedule {
    /// Resamples `trajectory` at every tick of `period` (row `k` at the exact time of tick `k`,
    /// the last at the first tick at or after the end, see [`Trajectory::on_ticks`]) and fills each row's cable lengths from its angles. Configurations are the angles (rad),
    /// then the stage position (mm) when `has_stage`. Rows carry no step name.
    pub fn from_trajectory(
        robot: &Robot,
        trajectory: &Trajectory,
        has_stage: bool,
        period: f64,
    ) -> Result<Schedule, ScheduleError> {
        let dof = robot.dof();
        let expected = dof + usize::from(has_stage);
        if trajectory.times.is_empty() || trajectory.configs.is_empty() {
            return Err(ScheduleError::Empty);
        }
        // Check the dimensions before resampling: interpolation would silently truncate.
        if let Some((index, q)) = trajectory.configs.iter().enumerate().find(|(_, q)| q.len() != expected) {
            return Err(ScheduleError::Dimension { index, expected, got: q.len() });
        }
        let period = ControlPeriod::from_seconds(period)?;
        let sampled = trajectory.on_ticks(period)?;
        let mut rows = Vec::with_capacity(sampled.times.len());
        let mut lengths = Vec::with_capacity(robot.cables().len());
        for (row, (&t, q)) in sampled.times.iter().zip(&sampled.configs).enumerate() {
            if !t.is_finite() {
                return Err(ScheduleError::NonFinite { row, t, column: "t".into() });
            }
            if let Some(i) = q.iter().position(|v| !v.is_finite()) {
                let column = if i < dof { format!("alpha{}", i + 1) } else { "stage".into() };
                return Err(ScheduleError::NonFinite { row, t, column });
            }
            let angles = q[..dof].to_vec();
            cable_map::cable_lengths_into(robot, &angles, &mut lengths)?;
            rows.push(ScheduleRow { t, step: None, angles, cables: lengths.clone(), stage: has_stage.then(|| q[dof]) });
        }
        Ok(Schedule {
            cable_names: robot.cables().iter().map(|c| c.name.clone()).collect(),
            has_stage,
            has_step: false,
            rows,
        })
    }

    /// Duration (s): the last row's time.
    pub fn duration(&self) -> f64 {
        self.rows.last().map_or(0.0, |r| r.t)
    }
}
