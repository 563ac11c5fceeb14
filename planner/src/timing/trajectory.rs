//! A sampled trajectory and its resampling at a fixed period.
//!
//! Between two samples the configuration moves on the straight segment joining them, uniformly in
//! time (linear interpolation in configuration space). Samples produced by the time scaling lie on
//! the geometric path, and consecutive ones on the same straight piece or close enough that the
//! controller's own linear interpolation is what is executed.

use super::ticks::{ControlPeriod, Tick};
use super::TimingError;
use crate::space::Config;

/// Timestamps (s, from 0, strictly increasing) and the configuration at each.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    pub times: Vec<f64>,
    pub configs: Vec<Config>,
}

impl Trajectory {
    /// Checks the invariants: as many times as configurations, at least one, times finite,
    /// starting at 0 and strictly increasing, configurations of one finite dimension.
    pub fn new(times: Vec<f64>, configs: Vec<Config>) -> Result<Self, TimingError> {
        if times.len() != configs.len() {
            return Err(TimingError::BadTrajectory(format!(
                "{} times for {} configurations",
                times.len(),
                configs.len()
            )));
        }
        let Some(first) = configs.first() else {
            return Err(TimingError::BadTrajectory("no samples".into()));
        };
        if times[0] != 0.0 {
            return Err(TimingError::BadTrajectory("the first time must be 0".into()));
        }
        if times.iter().any(|t| !t.is_finite()) || times.windows(2).any(|w| w[1] <= w[0]) {
            return Err(TimingError::BadTrajectory("times must be finite and strictly increasing".into()));
        }
        let dim = first.len();
        if let Some(i) = configs.iter().position(|q| q.len() != dim || q.iter().any(|v| !v.is_finite())) {
            return Err(TimingError::BadTrajectory(format!(
                "configuration {i} has the wrong dimension or a non-finite value"
            )));
        }
        Ok(Self { times, configs })
    }

    /// Duration (s).
    pub fn duration(&self) -> f64 {
        self.times.last().copied().unwrap_or(0.0)
    }

    /// The configuration at time `t` (clamped to the trajectory), linearly interpolated.
    pub fn config_at(&self, t: f64) -> Config {
        let n = self.times.len();
        if n == 0 {
            return Vec::new();
        }
        if t <= 0.0 || n == 1 {
            return self.configs[0].clone();
        }
        if t >= self.times[n - 1] {
            return self.configs[n - 1].clone();
        }
        let i = self.times.partition_point(|&x| x <= t).saturating_sub(1).min(n - 2);
        let f = ((t - self.times[i]) / (self.times[i + 1] - self.times[i])).clamp(0.0, 1.0);
        self.configs[i].iter().zip(&self.configs[i + 1]).map(|(a, b)| a + (b - a) * f).collect()
    }

    /// The duration as whole ticks of `period`; `None` when it is not on a tick (up to rounding).
    pub fn ticks(&self, period: ControlPeriod) -> Option<Tick> {
        period.exact(self.duration())
    }

    /// Samples at every tick of `period`, from 0 to the first tick at or after the end (holding
    /// the last configuration until then, so the last interval is a whole period too). Every
    /// time is [`ControlPeriod::seconds`] of its tick, exact.
    pub fn on_ticks(&self, period: ControlPeriod) -> Result<Trajectory, TimingError> {
        let end = period.ceil(self.duration()).ok_or_else(|| {
            TimingError::BadTrajectory(format!("the duration {} s has no whole number of ticks", self.duration()))
        })?;
        let times: Vec<f64> = (0..=end).map(|k| period.seconds(k)).collect();
        let configs = times.iter().map(|&t| self.config_at(t)).collect();
        Ok(Trajectory { times, configs })
    }

    /// Samples at `0, period, 2·period, …` and at the end time (the last interval is shorter when
    /// the duration is not a multiple of the period; a remainder below 1e-9·period is absorbed so
    /// that no sample interval is degenerate).
    pub fn resample(&self, period: f64) -> Result<Trajectory, TimingError> {
        if !(period.is_finite() && period > 0.0) {
            return Err(TimingError::BadSettings("the period must be positive and finite".into()));
        }
        let duration = self.duration();
        let whole = (duration / period * (1.0 + 1e-12)).floor() as usize;
        let mut times: Vec<f64> =
            (0..=whole).map(|k| k as f64 * period).filter(|&t| t < duration - 1e-9 * period).collect();
        if times.is_empty() {
            times.push(0.0);
        }
        if duration > 0.0 {
            times.push(duration);
        }
        let configs = times.iter().map(|&t| self.config_at(t)).collect();
        Ok(Trajectory { times, configs })
    }
}
