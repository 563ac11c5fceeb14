//! The grid the time scaling works on: the path kept piecewise linear in configuration space,
//! each straight piece subdivided by the space's metric, finer around the knots (corners).
//!
//! Why finer at corners: on a piecewise-linear path a drive's rate jumps at a corner by
//! `Δd·ṡ` (Δd: change of d(drive)/ds across the corner). The time scaling spreads that jump over
//! the grid spacing `h` beside the corner (`ℓ'' ≈ Δd/h`, so it allows `ṡ² ≤ a·h/Δd`), while a
//! controller sampling every `period` sees it as `Δd·ṡ/period`. The two agree when
//! `h·Δd ≤ a·period²`, so each corner gets that spacing (times the safety factor).

use kinematics::cable_map::cable_jacobian;

use super::limits::TimingLimits;
use super::scaling::TimingSettings;
use super::TimingError;
use crate::space::{Config, PlanningSpace};

/// Smallest spacing used near a corner (mm): below this, a corner is so sharp that the path must
/// nearly stop there anyway.
const MIN_STEP: f64 = 1e-4;

/// Grid nodes along the path: arc length (metric mm) and configuration. Consecutive nodes lie on
/// one straight piece of the input path.
#[derive(Debug, Clone)]
pub(crate) struct Grid {
    pub s: Vec<f64>,
    pub q: Vec<Config>,
}

/// Unit-speed direction dq/ds of the segment a → b (metric length `len` > 0).
fn direction(a: &[f64], b: &[f64], len: f64) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| (y - x) / len).collect()
}

/// Spacing wanted beside the corner at `q` between directions `before` and `after`.
fn corner_spacing(
    limits: &TimingLimits,
    settings: &TimingSettings,
    q: &[f64],
    before: &[f64],
    after: &[f64],
) -> Result<f64, TimingError> {
    let mut angles = Vec::new();
    limits.angles(q, &mut angles);
    let jac = cable_jacobian(limits.robot, &angles)?;
    let turn: Vec<f64> = before.iter().zip(after).map(|(b, a)| a - b).collect();
    let mut turn_angles = Vec::new();
    limits.angles(&turn, &mut turn_angles);
    let budget = settings.safety * settings.period * settings.period;
    let mut h = settings.max_step;
    for (c, limit) in limits.cables.iter().enumerate() {
        let dd: f64 = turn_angles.iter().enumerate().map(|(j, t)| jac[(c, j)] * t).sum();
        if dd.abs() > 0.0 {
            h = h.min(budget * limit.max_accel / dd.abs());
        }
    }
    if let Some(stage) = &limits.stage {
        let dd = turn[stage.index].abs();
        if dd > 0.0 {
            h = h.min(budget * stage.limit.max_accel / dd);
        }
    }
    Ok(h.max(MIN_STEP))
}

/// Arc-length offsets inside a piece of length `len`: spacing `h0` at the start, `h1` at the end,
/// doubling towards `max_step` in the middle.
fn piece_offsets(len: f64, h0: f64, h1: f64, max_step: f64) -> Vec<f64> {
    let graded = |h: f64| {
        let mut out = Vec::new();
        let (mut p, mut step) = (0.0, h.min(max_step));
        while p + step < 0.5 * len {
            p += step;
            out.push(p);
            step = (2.0 * step).min(max_step);
        }
        out
    };
    let mut offsets = graded(h0);
    let mut right: Vec<f64> = graded(h1).into_iter().map(|p| len - p).collect();
    right.reverse();
    let last_left = offsets.last().copied().unwrap_or(0.0);
    let first_right = right.first().copied().unwrap_or(len);
    let gap = first_right - last_left;
    let fill = (gap / max_step).ceil() as usize;
    for k in 1..fill {
        offsets.push(last_left + gap * k as f64 / fill as f64);
    }
    offsets.extend(right);
    offsets
}

/// Builds the grid over `path` (zero-length pieces dropped). A path of one point (or of zero
/// length) gives a one-node grid. `before`: the configuration the motion comes from when it
/// starts moving (see [`super::Start`]); the corner there then gets its spacing too.
pub(crate) fn build_grid(
    space: &PlanningSpace,
    path: &[Config],
    limits: &TimingLimits,
    settings: &TimingSettings,
    before: Option<&Config>,
) -> Result<Grid, TimingError> {
    let vertices = space.distinct_vertices(path);
    let mut grid = Grid { s: vec![0.0], q: vec![vertices[0].clone()] };
    if vertices.len() < 2 {
        return Ok(grid);
    }
    let lengths: Vec<f64> = vertices.windows(2).map(|w| space.distance(w[0], w[1])).collect();
    let dirs: Vec<Vec<f64>> = vertices.windows(2).zip(&lengths).map(|(w, &l)| direction(w[0], w[1], l)).collect();
    // Spacing at each vertex: at the ends the path is at rest, so no corner.
    let mut spacing = vec![settings.max_step; vertices.len()];
    for k in 1..vertices.len() - 1 {
        spacing[k] = corner_spacing(limits, settings, vertices[k], &dirs[k - 1], &dirs[k])?;
    }
    // Moving at the start: the turn from the incoming motion is a corner like any other.
    if let Some(b) = before {
        let len = space.distance(b, vertices[0]);
        if len > 0.0 {
            spacing[0] = corner_spacing(limits, settings, vertices[0], &direction(b, vertices[0], len), &dirs[0])?;
        }
    }
    let mut s0 = 0.0;
    for (k, len) in lengths.iter().enumerate() {
        let (a, b) = (vertices[k], vertices[k + 1]);
        for offset in piece_offsets(*len, spacing[k], spacing[k + 1], settings.max_step) {
            grid.s.push(s0 + offset);
            grid.q.push(space.interpolate(a, b, offset / len));
        }
        s0 += len;
        grid.s.push(s0);
        grid.q.push(b.clone());
    }
    // Two nodes, both at rest, allow no motion: a path shorter than one grid step (the last
    // millimetre of a lift, say) gets its midpoint as a node.
    if grid.s.len() == 2 {
        grid.s.insert(1, 0.5 * s0);
        grid.q.insert(1, space.interpolate(vertices[0], vertices[1], 0.5));
    }
    Ok(grid)
}
