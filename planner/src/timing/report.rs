//! Evaluation of a sampled trajectory against the limits, by finite differences of the samples
//! (what a controller stepping through the samples commands): per interval, each drive's rate
//! `(f_{k+1} − f_k)/h_k`, the capped point's chord speed and the capped body's displacement
//! bound over `h_k`; per sample, each drive's
//! acceleration `(v_k − v_{k−1}) / ((h_{k−1} + h_k)/2)` with the robot at rest before the first
//! and after the last sample (so starting and stopping count too), or, for a trajectory that
//! continues a motion, with that motion's last interval before the first sample.

use nalgebra::{Isometry3, Point3};

use super::body::capsule_displacement;
use super::limits::{SampleCap, TimingLimits};
use super::trajectory::Trajectory;
use super::TimingError;

/// The largest use of one kind of limit.
#[derive(Debug, Clone, PartialEq)]
pub struct Peak {
    /// Largest |rate| (mm/s or mm/s²), on the drive or zone that uses its limit the most.
    pub value: f64,
    /// That drive's limit (or the zone's cap).
    pub limit: f64,
    /// Which drive (cable name, "stage", or "tip").
    pub name: String,
    /// When (s): the start of the sample interval for a speed, the sample for an acceleration.
    pub time: f64,
}

impl Peak {
    /// value / limit: ≤ 1 when the limit holds.
    pub fn ratio(&self) -> f64 {
        self.value / self.limit
    }
}

/// Per-trajectory summary.
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectoryReport {
    /// Duration (s).
    pub duration: f64,
    pub samples: usize,
    /// Cable with the largest speed relative to its limit.
    pub peak_cable_speed: Option<Peak>,
    /// Cable with the largest acceleration relative to its limit.
    pub peak_cable_accel: Option<Peak>,
    pub peak_stage_speed: Option<Peak>,
    pub peak_stage_accel: Option<Peak>,
    /// Largest tip speed relative to the zone cap over intervals touching a capped zone.
    pub peak_tip_speed_in_zones: Option<Peak>,
    /// Largest speed bound of the capped body (every point of it) relative to its cap, over
    /// the intervals faster than the limit's floor where either end is capped (the smaller cap
    /// counts; slower ones cannot exceed any cap).
    pub peak_body_speed: Option<Peak>,
}

impl TrajectoryReport {
    /// The largest ratio of any peak (≤ 1 when every limit holds).
    pub fn worst_ratio(&self) -> f64 {
        [
            &self.peak_cable_speed,
            &self.peak_cable_accel,
            &self.peak_stage_speed,
            &self.peak_stage_accel,
            &self.peak_tip_speed_in_zones,
            &self.peak_body_speed,
        ]
        .into_iter()
        .flatten()
        .map(Peak::ratio)
        .fold(0.0, f64::max)
    }
}

/// A sample's cap is not queried where a lower bound on it keeps the intervals beside it at or
/// below this share of it (unless they could hold the peak: see [`analyse`]). The time scaling
/// plans at 0.95 of the caps where they bind, so those are queried.
const SETTLED_RATIO: f64 = 0.9;

/// The cap of the interval from sample `k` to `k + 1`, the smaller of its ends' (None when
/// neither is capped), and whether it is exact: no end only bounded, or a bound no lower than
/// the other end's exact cap.
fn interval_cap(caps: &[SampleCap], k: usize) -> Option<(f64, bool)> {
    let (mut exact, mut bound): (Option<f64>, Option<f64>) = (None, None);
    for c in [caps[k], caps[k + 1]] {
        match c {
            SampleCap::Exact(Some(v)) => exact = Some(exact.map_or(v, |e| e.min(v))),
            SampleCap::Exact(None) => {}
            SampleCap::AtLeast(v) => bound = Some(bound.map_or(v, |b| b.min(v))),
        }
    }
    match (exact, bound) {
        (Some(e), Some(b)) if b < e => Some((b, false)),
        (Some(e), _) => Some((e, true)),
        (None, Some(b)) => Some((b, false)),
        (None, None) => None,
    }
}

/// A limit exceeded between `start` and `end` (s) by `ratio` (> 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Violation {
    pub start: f64,
    pub end: f64,
    pub ratio: f64,
    pub accel: bool,
}

fn keep_peak(slot: &mut Option<Peak>, value: f64, limit: f64, name: &str, time: f64) {
    let better = slot.as_ref().is_none_or(|p| value / limit > p.ratio());
    if better {
        *slot = Some(Peak { value, limit, name: name.to_string(), time });
    }
}

/// Evaluates `trajectory` against `limits` (see the module documentation for the differences).
pub fn evaluate(trajectory: &Trajectory, limits: &TimingLimits) -> Result<TrajectoryReport, TimingError> {
    Ok(analyse(trajectory, limits, 1.0, None)?.0)
}

/// Evaluates `trajectory` as the continuation of a motion that was at `before` one control
/// period (`period` s) before its first sample: the first sample's acceleration is measured
/// against that interval instead of rest.
pub fn evaluate_continuing(
    trajectory: &Trajectory,
    limits: &TimingLimits,
    before: &[f64],
    period: f64,
) -> Result<TrajectoryReport, TimingError> {
    Ok(analyse(trajectory, limits, 1.0, Some((before, period)))?.0)
}

/// What the limits measure at every sample: the drives' values, the capped point (and its
/// cap), the capped body's pose.
pub(crate) struct Samples {
    pub values: Vec<Vec<f64>>,
    pub tips: Vec<Option<(Point3<f64>, Option<f64>)>>,
    pub bodies: Vec<Option<Isometry3<f64>>>,
}

/// [`Samples`] of `trajectory` (whose configurations have the limits' length).
pub(crate) fn samples(trajectory: &Trajectory, limits: &TimingLimits) -> Result<Samples, TimingError> {
    let n = trajectory.configs.len();
    let (mut angles, mut row) = (Vec::new(), Vec::new());
    let mut out = Samples { values: Vec::with_capacity(n), tips: Vec::with_capacity(n), bodies: Vec::with_capacity(n) };
    for q in &trajectory.configs {
        let (body, tip) = limits.poses(q, &mut angles)?;
        out.bodies.push(body);
        out.tips.push(tip);
        limits.channel_values(q, &mut angles, &mut row)?;
        out.values.push(row.clone());
    }
    Ok(out)
}

/// The report and every violation above `tolerance` (ratio); `before`: the configuration one
/// interval (its length, s) before the first sample when the trajectory continues a motion.
pub(crate) fn analyse(
    trajectory: &Trajectory,
    limits: &TimingLimits,
    tolerance: f64,
    before: Option<(&[f64], f64)>,
) -> Result<(TrajectoryReport, Vec<Violation>), TimingError> {
    limits.validate()?;
    let n = trajectory.configs.len();
    let expected = limits.config_len();
    if let Some(index) = trajectory.configs.iter().position(|q| q.len() != expected) {
        return Err(TimingError::Dimension { index, expected, got: trajectory.configs[index].len() });
    }
    let channels = limits.channel_count();
    let Samples { values, tips, bodies } = samples(trajectory, limits)?;
    let (mut angles, mut row) = (Vec::new(), Vec::new());
    let incoming = match before {
        Some((q, h)) if q.len() == expected && h.is_finite() && h > 0.0 => {
            limits.channel_values(q, &mut angles, &mut row)?;
            Some((row.clone(), h))
        }
        Some(_) => return Err(TimingError::Dimension { index: 0, expected, got: before.map_or(0, |b| b.0.len()) }),
        None => None,
    };
    let t = &trajectory.times;
    let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    let mut report = TrajectoryReport {
        duration: trajectory.duration(),
        samples: n,
        peak_cable_speed: None,
        peak_cable_accel: None,
        peak_stage_speed: None,
        peak_stage_accel: None,
        peak_tip_speed_in_zones: None,
        peak_body_speed: None,
    };
    let mut violations = Vec::new();
    for c in 0..channels {
        let (limit, name) = limits.channel(c);
        let is_stage = c >= limits.cables.len();
        let v: Vec<f64> = values.windows(2).zip(&h).map(|(w, h)| (w[1][c] - w[0][c]) / h).collect();
        for (k, rate) in v.iter().enumerate() {
            let slot = if is_stage { &mut report.peak_stage_speed } else { &mut report.peak_cable_speed };
            keep_peak(slot, rate.abs(), limit.max_speed, &name, t[k]);
            let ratio = rate.abs() / limit.max_speed;
            if ratio > tolerance {
                violations.push(Violation { start: t[k], end: t[k + 1], ratio, accel: false });
            }
        }
        if v.is_empty() {
            continue;
        }
        // Accelerations at every sample, at rest outside the trajectory.
        for k in 0..n {
            // Before the first sample: rest, or the motion it continues.
            let (v_in, h_in) = match &incoming {
                Some((f, h_in)) => ((values[0][c] - f[c]) / h_in, *h_in),
                None => (0.0, h[0]),
            };
            let before = if k == 0 { v_in } else { v[k - 1] };
            let after = v.get(k).copied().unwrap_or(0.0);
            let h_before = if k == 0 { h_in } else { h[k - 1] };
            let h_after = h.get(k).copied().unwrap_or(h[n - 2]);
            let accel = (after - before) / (0.5 * (h_before + h_after));
            let slot = if is_stage { &mut report.peak_stage_accel } else { &mut report.peak_cable_accel };
            keep_peak(slot, accel.abs(), limit.max_accel, &name, t[k]);
            let ratio = accel.abs() / limit.max_accel;
            if ratio > tolerance {
                violations.push(Violation { start: t[k] - h_before, end: t[k] + h_after, ratio, accel: true });
            }
        }
    }
    for k in 0..n.saturating_sub(1) {
        let (Some((pa, ca)), Some((pb, cb))) = (&tips[k], &tips[k + 1]) else {
            continue;
        };
        let cap = match (ca, cb) {
            (Some(a), Some(b)) => a.min(*b),
            (Some(a), None) | (None, Some(a)) => *a,
            (None, None) => continue,
        };
        if !(cap.is_finite() && cap > 0.0) {
            return Err(TimingError::BadLimit(format!("zone speed cap {cap} is not positive and finite")));
        }
        let speed = (pb - pa).norm() / h[k];
        keep_peak(&mut report.peak_tip_speed_in_zones, speed, cap, "tip", t[k]);
        if speed / cap > tolerance {
            violations.push(Violation { start: t[k], end: t[k + 1], ratio: speed / cap, accel: false });
        }
    }
    if let Some(body) = &limits.body {
        let speed: Vec<f64> = (0..n.saturating_sub(1))
            .map(|k| match (&bodies[k], &bodies[k + 1]) {
                (Some(a), Some(b)) => capsule_displacement(&body.capsules, a, b) / h[k],
                _ => 0.0,
            })
            .collect();
        // A sample's cap only matters next to an interval faster than the floor.
        let fast: Vec<usize> =
            (0..n).filter(|&k| (k > 0 && speed[k - 1] > body.floor) || (k + 1 < n && speed[k] > body.floor)).collect();
        let configs: Vec<&[f64]> = fast.iter().map(|&k| trajectory.configs[k].as_slice()).collect();
        let poses: Vec<Option<Isometry3<f64>>> = fast.iter().map(|&k| bodies[k]).collect();
        // A sample's cap bounds the intervals on either side of it. Where a lower bound on it
        // (the distance moves no more than the body) keeps both well within it, it is not
        // queried; below, every interval that could hold the peak or exceed the tolerance is
        // made exact, so the report and the violations are those of every cap queried.
        let beside = |k: usize| {
            let before = if k > 0 { speed[k - 1] } else { 0.0 };
            before.max(speed.get(k).copied().unwrap_or(0.0))
        };
        let bounded = limits.body_caps_bounded(&configs, &poses, |j, c| beside(fast[j]) <= SETTLED_RATIO * c)?;
        let mut caps: Vec<SampleCap> = vec![SampleCap::Exact(None); n];
        for (k, cap) in fast.iter().zip(bounded) {
            caps[*k] = cap;
        }
        let mut peak = f64::NEG_INFINITY;
        for (k, v) in speed.iter().enumerate() {
            if let Some((cap, true)) = interval_cap(&caps, k) {
                peak = peak.max(v / cap);
            }
        }
        // The bounded intervals from the highest bound down, until no bound left reaches the
        // peak or the tolerance; an interval whose bound a neighbour's query has since raised
        // the cap of is judged by its cap as it is then.
        let mut open: Vec<(f64, usize)> = (0..n.saturating_sub(1))
            .filter_map(|k| match interval_cap(&caps, k) {
                Some((cap, false)) => Some((speed[k] / cap, k)),
                _ => None,
            })
            .collect();
        open.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
        for (first_bound, k) in open {
            if first_bound < peak && first_bound <= tolerance {
                break;
            }
            let Some((cap, exact)) = interval_cap(&caps, k) else { continue };
            if !exact && (speed[k] / cap >= peak || speed[k] / cap > tolerance) {
                for j in [k, k + 1] {
                    if let SampleCap::AtLeast(_) = caps[j] {
                        caps[j] = SampleCap::Exact(limits.body_cap(&trajectory.configs[j])?);
                    }
                }
            }
            if let Some((cap, true)) = interval_cap(&caps, k) {
                peak = peak.max(speed[k] / cap);
            }
        }
        for k in 0..n.saturating_sub(1) {
            // None: not capped, or not computed (no faster than the floor, which every cap is at
            // least: nothing to exceed). A bound left is below the peak and the tolerance.
            let Some((cap, _)) = interval_cap(&caps, k) else { continue };
            keep_peak(&mut report.peak_body_speed, speed[k], cap, "body", t[k]);
            if speed[k] / cap > tolerance {
                violations.push(Violation { start: t[k], end: t[k + 1], ratio: speed[k] / cap, accel: false });
            }
        }
    }
    Ok((report, violations))
}
