//! Speed and acceleration of one drive (a cable or the stage) by finite differences of the rows,
//! what a controller stepping through the rows commands:
//! - speed over each interval: `v_k = (x_{k+1} − x_k) / h_k`, `h_k = t_{k+1} − t_k`;
//! - acceleration at each row: `a_k = (v_k − v_{k−1}) / ((h_{k−1} + h_k) / 2)`, with the robot
//!   held at rest before the first row and after the last one (`v_{−1} = v_{n−1} = 0`, the
//!   missing interval as long as its neighbour). So "starting and stopping at rest" is the end
//!   rows' acceleration being within the limit, reported as [`ViolationKind::NotAtRest`];
//!   for a schedule that continues another, the speed before the first row is the continued
//!   schedule's over its interval ending at the join (`incoming`), and the first row's
//!   acceleration is reported as [`ViolationKind::NotContinuous`].
//!
//! A value exceeds its limit when `value > limit · (1 + RELATIVE_TOLERANCE)`.

use super::report::{keep_peak, Peak, Violation, ViolationKind};

/// Relative slack on speed and acceleration limits, for rounding in the differences.
pub const RELATIVE_TOLERANCE: f64 = 1e-9;

/// One drive's limits and how its violations are named.
pub(crate) struct Drive<'a> {
    pub name: &'a str,
    pub max_speed: f64,
    pub max_accel: f64,
    pub speed_kind: ViolationKind,
    pub accel_kind: ViolationKind,
    /// The speed before the first row when the schedule continues another (mm/s).
    pub incoming: Option<f64>,
}

/// Appends the drive's violations and updates its peaks.
pub(crate) fn check_rates(
    times: &[f64],
    values: &[f64],
    drive: &Drive,
    speed_peak: &mut Option<Peak>,
    accel_peak: &mut Option<Peak>,
    out: &mut Vec<Violation>,
) {
    let n = times.len().min(values.len());
    if n < 2 {
        // One row: nothing moves, so nothing to exceed.
        return;
    }
    let over = |v: f64, limit: f64| v > limit * (1.0 + RELATIVE_TOLERANCE);
    let h: Vec<f64> = times[..n].windows(2).map(|w| w[1] - w[0]).collect();
    let v: Vec<f64> = values[..n].windows(2).zip(&h).map(|(w, h)| (w[1] - w[0]) / h).collect();
    for (k, rate) in v.iter().enumerate() {
        let speed = rate.abs();
        keep_peak(speed_peak, drive.name, speed, drive.max_speed, times[k]);
        if over(speed, drive.max_speed) {
            out.push(Violation {
                rows: None,
                t: times[k],
                t_end: Some(times[k + 1]),
                kind: drive.speed_kind,
                what: drive.name.to_string(),
                value: Some(speed),
                limit: Some(drive.max_speed),
                pair: None,
            });
        }
    }
    for k in 0..n {
        let before = if k == 0 { drive.incoming.unwrap_or(0.0) } else { v[k - 1] };
        let after = if k + 1 < n { v[k] } else { 0.0 };
        let h_before = if k == 0 { h[0] } else { h[k - 1] };
        let h_after = if k + 1 < n { h[k] } else { h[n - 2] };
        let accel = ((after - before) / (0.5 * (h_before + h_after))).abs();
        keep_peak(accel_peak, drive.name, accel, drive.max_accel, times[k]);
        if over(accel, drive.max_accel) {
            let kind = if k == 0 && drive.incoming.is_some() {
                ViolationKind::NotContinuous
            } else if k == 0 || k + 1 == n {
                ViolationKind::NotAtRest
            } else {
                drive.accel_kind
            };
            out.push(Violation {
                rows: None,
                t: times[k],
                t_end: None,
                kind,
                what: drive.name.to_string(),
                value: Some(accel),
                limit: Some(drive.max_accel),
                pair: None,
            });
        }
    }
}
