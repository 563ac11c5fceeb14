//! Motor steps per cable, from the spool radius and steps per revolution of each cable's drive.
//!
//! Sign convention: steps count from the straight robot (all angles 0) and are positive when the
//! cable is longer than straight (paid out from the spool), negative when shorter (reeled in):
//! `steps = round((L − L_straight) / (2π · spool_radius) · steps_per_rev)`, rounded half away
//! from zero (`f64::round`).

use kinematics::{cable_map, Robot};

use super::ScheduleError;

/// What turns a cable length into motor steps, for every cable of a robot.
#[derive(Debug, Clone, PartialEq)]
pub struct MotorSteps {
    /// Cable lengths of the straight robot (mm): the zero of the step count.
    pub straight: Vec<f64>,
    /// Spool radius of each cable's drive (mm).
    pub spool_radius: Vec<f64>,
    /// Steps per spool revolution of each cable's drive.
    pub steps_per_rev: Vec<u32>,
}

impl MotorSteps {
    /// Takes every cable's spool radius and steps per revolution from the robot; fails naming
    /// the first cable whose drive lacks either.
    pub fn from_robot(robot: &Robot) -> Result<Self, ScheduleError> {
        let mut spool_radius = Vec::with_capacity(robot.cables().len());
        let mut steps_per_rev = Vec::with_capacity(robot.cables().len());
        for c in robot.cables() {
            let missing = |what| ScheduleError::NoSteps { cable: c.name.clone(), what };
            let drive = c.drive.as_ref().ok_or_else(|| missing("drive"))?;
            spool_radius.push(drive.spool_radius.ok_or_else(|| missing("spool_radius"))?);
            steps_per_rev.push(drive.steps_per_rev.ok_or_else(|| missing("steps_per_rev"))?);
        }
        Ok(Self { straight: cable_map::straight_lengths(robot), spool_radius, steps_per_rev })
    }

    /// The step count of cable `cable` at length `length` (mm).
    pub fn steps(&self, cable: usize, length: f64) -> i64 {
        let turns = (length - self.straight[cable]) / (2.0 * std::f64::consts::PI * self.spool_radius[cable]);
        // Saturating cast: a length this far off is caught by the validator, not here.
        (turns * f64::from(self.steps_per_rev[cable])).round() as i64
    }

    /// The step counts of every cable at `lengths` (mm, in cable order).
    pub fn all(&self, lengths: &[f64]) -> Vec<i64> {
        lengths.iter().enumerate().map(|(i, &l)| self.steps(i, l)).collect()
    }
}
