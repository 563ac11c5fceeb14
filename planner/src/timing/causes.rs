//! Where a trajectory's time goes: each sample interval attributed to the limit that binds it,
//! measured on the samples as [`super::report`] measures them (finite differences).
//!
//! Rule: an interval whose largest speed ratio (rate / limit over the cables, the stage, the
//! capped tip in its zone and the capped body near the face) is at least [`AT_LIMIT`] runs *at*
//! that limit and counts for it; a moving interval below it is a *ramp* (speeding up, braking,
//! or an acceleration limit through a corner); an interval where nothing moves is *still*.
//! The time scaling plans with a safety factor (0.95 of every limit) and the tick rounding
//! slows a motion a little more, so "at a limit" starts somewhat below 1.

use super::body::capsule_displacement;
use super::limits::TimingLimits;
use super::report::{samples, Samples};
use super::trajectory::Trajectory;
use super::TimingError;

/// The speed ratio from which an interval counts as running at a limit.
pub const AT_LIMIT: f64 = 0.85;

/// Seconds of a trajectory per cause (they sum to its duration).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct TimeByCause {
    /// At a cable drive's speed limit.
    pub cable_speed: f64,
    /// At the insertion stage's speed limit.
    pub stage_speed: f64,
    /// At the capped tip's speed cap inside its zone (the mouth).
    pub zone_speed: f64,
    /// At the capped body's speed cap near the face.
    pub face_speed: f64,
    /// Moving below every speed limit: speeding up, braking, corners.
    pub ramp: f64,
    /// Nothing moves (dwells, the hold up to the next tick).
    pub still: f64,
}

impl TimeByCause {
    pub fn total(&self) -> f64 {
        self.cable_speed + self.stage_speed + self.zone_speed + self.face_speed + self.ramp + self.still
    }

    pub fn add(&mut self, o: &TimeByCause) {
        self.cable_speed += o.cable_speed;
        self.stage_speed += o.stage_speed;
        self.zone_speed += o.zone_speed;
        self.face_speed += o.face_speed;
        self.ramp += o.ramp;
        self.still += o.still;
    }
}

/// Attributes every interval of `trajectory` (see the module documentation).
pub fn time_by_cause(trajectory: &Trajectory, limits: &TimingLimits) -> Result<TimeByCause, TimingError> {
    limits.validate()?;
    let n = trajectory.configs.len();
    if let Some(index) = trajectory.configs.iter().position(|q| q.len() != limits.config_len()) {
        return Err(TimingError::Dimension {
            index,
            expected: limits.config_len(),
            got: trajectory.configs[index].len(),
        });
    }
    let Samples { values, tips, bodies } = samples(trajectory, limits)?;
    // Each sample's near-face cap once, shared by its two intervals (the bands spare most queries).
    let caps = limits.body_caps(&trajectory.configs, &bodies)?;
    let mut out = TimeByCause::default();
    for k in 0..n.saturating_sub(1) {
        let h = trajectory.times[k + 1] - trajectory.times[k];
        // The largest speed ratio of each kind of limit.
        let (mut cable, mut stage, mut zone, mut face) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        let mut moving = false;
        for (c, (after, before)) in values[k + 1].iter().zip(&values[k]).enumerate() {
            let (limit, _) = limits.channel(c);
            let rate = (after - before).abs() / h;
            moving |= rate > 0.0;
            if c >= limits.cables.len() {
                stage = stage.max(rate / limit.max_speed);
            } else {
                cable = cable.max(rate / limit.max_speed);
            }
        }
        if let (Some((a, ca)), Some((b, cb))) = (&tips[k], &tips[k + 1]) {
            if let Some(cap) = [*ca, *cb].into_iter().flatten().reduce(f64::min) {
                zone = (b - a).norm() / h / cap;
            }
        }
        if let (Some(body), Some(a), Some(b)) = (&limits.body, &bodies[k], &bodies[k + 1]) {
            if let Some(cap) = [caps[k], caps[k + 1]].into_iter().flatten().reduce(f64::min) {
                face = capsule_displacement(&body.capsules, a, b) / h / cap;
            }
        }
        let ratios = [cable, stage, zone, face];
        let (best, which) = ratios.iter().enumerate().fold((0.0, 0), |m, (i, r)| if *r > m.0 { (*r, i) } else { m });
        if best >= AT_LIMIT {
            *[&mut out.cable_speed, &mut out.stage_speed, &mut out.zone_speed, &mut out.face_speed][which] += h;
        } else if moving {
            out.ramp += h;
        } else {
            out.still += h;
        }
    }
    Ok(out)
}
