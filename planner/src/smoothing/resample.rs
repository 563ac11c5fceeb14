//! Lengths and points along a piecewise-linear path in the space's metric, and resampling into
//! knots that keep every original vertex (so the resampled polyline is the same geometric path).

use crate::space::{Config, PlanningSpace};

/// Length of the path in the space's metric (mm): an upper bound on any robot point's travel.
pub fn path_length(space: &PlanningSpace, path: &[Config]) -> f64 {
    path.windows(2).map(|w| space.distance(&w[0], &w[1])).sum()
}

/// Cumulative metric length at each vertex (first entry 0).
pub(crate) fn cumulative_lengths(space: &PlanningSpace, path: &[Config]) -> Vec<f64> {
    let mut out = Vec::with_capacity(path.len());
    let mut total = 0.0;
    out.push(0.0);
    for w in path.windows(2) {
        total += space.distance(&w[0], &w[1]);
        out.push(total);
    }
    out
}

/// The point at metric arc length `s` along the path (clamped to its ends), with the index of the
/// segment it lies on. `cumulative` is [`cumulative_lengths`] of the same path.
pub(crate) fn locate(space: &PlanningSpace, path: &[Config], cumulative: &[f64], s: f64) -> (usize, Config) {
    let n = path.len();
    if n < 2 {
        return (0, path.first().cloned().unwrap_or_default());
    }
    let total = cumulative[n - 1];
    let s = s.clamp(0.0, total);
    // Last vertex whose cumulative length is ≤ s, kept on a real segment.
    let seg = cumulative.partition_point(|&c| c <= s).saturating_sub(1).min(n - 2);
    let len = cumulative[seg + 1] - cumulative[seg];
    let t = if len > 0.0 { ((s - cumulative[seg]) / len).clamp(0.0, 1.0) } else { 0.0 };
    (seg, space.interpolate(&path[seg], &path[seg + 1], t))
}

/// The point at metric arc length `s` along the path (clamped to the ends).
pub fn point_at(space: &PlanningSpace, path: &[Config], s: f64) -> Config {
    let cumulative = cumulative_lengths(space, path);
    locate(space, path, &cumulative, s).1
}

/// Resamples the path into about `knots` knots spaced evenly by the metric, keeping every original
/// vertex: each segment is split into `max(1, round(length / spacing))` equal parts. Zero-length
/// segments are dropped. The result has at least two knots when the path has a positive length,
/// and every knot lies on the input path (consecutive knots on one input segment).
pub fn resample_path(space: &PlanningSpace, path: &[Config], knots: usize) -> Vec<Config> {
    let Some(first) = path.first() else {
        return Vec::new();
    };
    let total = path_length(space, path);
    if total <= 0.0 {
        return vec![first.clone()];
    }
    let spacing = total / (knots.max(2) - 1) as f64;
    let mut out = vec![first.clone()];
    for w in path.windows(2) {
        let len = space.distance(&w[0], &w[1]);
        if len <= 0.0 {
            continue;
        }
        let parts = ((len / spacing).round() as usize).max(1);
        for k in 1..=parts {
            out.push(if k == parts { w[1].clone() } else { space.interpolate(&w[0], &w[1], k as f64 / parts as f64) });
        }
    }
    out
}
