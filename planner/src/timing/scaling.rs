//! Time scaling along a fixed geometric path: the path stays piecewise linear in configuration
//! space (the collision certificate covers exactly those straight pieces), and only the timing
//! s(t) along its metric arc length is chosen.
//!
//! Algorithm (TOPP-RA style, on the grid of `super::grid`): with `x = ṡ²` at each node and a
//! constant `u = s̈` on each interval (`x_{i+1} = x_i + 2 Δs_i u_i`), every drive f gives
//! `|f'·ṡ| ≤ v` and `|f''·x + f'·u| ≤ a`, where f' and f'' are finite differences of f along
//! the grid (they include the corners and the curvature of the cable map); the capped point gives
//! `|p'|·ṡ ≤ cap`, the capped body `|b'|·ṡ ≤ cap` with `|b'|` its displacement bound per unit of
//! path (`super::body`). A backward pass computes the largest controllable `x` at each node (ending at
//! rest), a forward pass from rest takes the largest feasible `u`. Both solve their 1-D problems
//! by bisection on an interval known to contain 0, so they never step outside the constraints.
//! The greedy forward pass can be forced to rest at an interior node (its x pinned at the
//! controllable bound by a braking constraint); the interval after it, one constant u from rest
//! to rest, could then only be crawled at a rounding-level speed, so such an interval is split
//! at its midpoint and the passes repeated.
//!
//! Starting in motion ([`Start::Moving`], [`time_scale_from`]): the configuration one control
//! period before the path's start is given (the previous row of the schedule being continued),
//! so the start speed is `ṡ₀ = |before → path[0]| / period` (the metric), fixed as `x₀ = ṡ₀²`;
//! the node at the start gets its corner spacing and its f'' from that incoming interval, the
//! backward pass must reach `x₀` at the start (else the path is too short to come to rest:
//! [`TimingError::CannotStop`]), and the forward pass starts from it. The duration is not
//! rounded by a uniform slow-down (that would change the start speed): the path ends at rest
//! between two ticks and is held there until the next one. There is no uniform stretch either:
//! when the repairs do not meet every limit it is an error. [`stop_along`] is the shortest stop
//! from such a start: the same backward pass, then a forward pass that brakes as hard as the
//! limits allow and ends the path where the speed reaches zero.
//!
//! The result is sampled exactly (s(t) quadratic on each interval) at every tick of the control
//! period, its duration rounded up to whole ticks (`super::ticks`), and the samples are checked
//! by [`super::report`]. Where
//! a sampled rate still exceeds a limit (discretisation), the limits of the nodes nearby are
//! tightened and the pass repeated; as a last resort time is stretched uniformly. So the returned
//! trajectory satisfies every limit as its samples' finite differences measure it, or it is an
//! error.

use super::body::capsule_displacement;
use super::grid::{build_grid, Grid};
use super::limits::TimingLimits;
use super::report::{analyse, TrajectoryReport, Violation};
use super::ticks::{ControlPeriod, Tick};
use super::trajectory::Trajectory;
use super::TimingError;
use crate::space::{Config, PlanningSpace};

/// Settings of [`time_scale`].
#[derive(Debug, Clone, PartialEq)]
pub struct TimingSettings {
    /// Control period the trajectory is sampled at (s).
    pub period: f64,
    /// Largest grid spacing along the path (metric mm).
    pub max_step: f64,
    /// Fraction of every limit the grid pass plans with, in (0, 1]: room for the difference
    /// between the grid's and the samples' finite differences.
    pub safety: f64,
    /// Local repairs before falling back to a uniform stretch.
    pub max_repairs: usize,
    /// Longest trajectory (s) a time scaling may return: a longer one is
    /// [`TimingError::TooLong`], never sampled (a motion that slow is a failed scaling, and its
    /// samples would not fit in memory).
    pub max_duration: f64,
}

impl Default for TimingSettings {
    fn default() -> Self {
        Self { period: 0.01, max_step: 0.5, safety: 0.95, max_repairs: 12, max_duration: 300.0 }
    }
}

impl TimingSettings {
    /// Checks the settings; the period as whole nanoseconds.
    fn validate(&self) -> Result<ControlPeriod, TimingError> {
        let positive = |v: f64| v.is_finite() && v > 0.0;
        if !positive(self.period) || !positive(self.max_step) || !positive(self.max_duration) {
            return Err(TimingError::BadSettings(
                "period, max_step and max_duration must be positive and finite".into(),
            ));
        }
        if !(self.safety > 0.0 && self.safety <= 1.0) {
            return Err(TimingError::BadSettings("safety must be in (0, 1]".into()));
        }
        ControlPeriod::from_seconds(self.period)
    }
}

/// How a time scaling starts.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Start {
    /// At rest (every time scaling of a planned motion).
    #[default]
    Rest,
    /// Continuing a motion: `before` is the configuration one control period before the path's
    /// first one, so the trajectory's first interval follows the interval `before → path[0]`
    /// (same speed along the path, the turn between them within the acceleration limits).
    Moving { before: Config },
}

/// The time-scaled trajectory and how it was obtained.
#[derive(Debug, Clone, PartialEq)]
pub struct TimedTrajectory {
    /// Samples every `period`, from rest (or the start's motion) to rest; on the geometric path.
    pub trajectory: Trajectory,
    pub report: TrajectoryReport,
    /// Local repair rounds used.
    pub repairs: usize,
    /// Uniform stretch applied after the repairs (1 when none was needed).
    pub stretch: f64,
    /// The further uniform slow-down (≥ 1) that made the duration a whole number of ticks.
    pub tick_rounding: f64,
    /// Grid nodes along the path.
    pub grid_nodes: usize,
}

/// Finite differences of every drive and of the capped point along the grid.
struct Profile {
    /// Δs of each interval.
    ds: Vec<f64>,
    /// [channel][interval]: chord slope df/ds.
    chord: Vec<Vec<f64>>,
    /// [channel][node]: f' and f'' at the node.
    first: Vec<Vec<f64>>,
    second: Vec<Vec<f64>>,
    /// [interval]: |Δp|/Δs of the capped point.
    tip_chord: Vec<f64>,
    /// [node]: cap at the node, tightened to its neighbours' (a zone edge between two nodes).
    tip_cap: Vec<Option<f64>>,
    /// [interval]: the capped body's displacement bound / Δs (`super::body`).
    body_chord: Vec<f64>,
    /// [node]: the body's cap at the node, tightened to its neighbours'.
    body_cap: Vec<Option<f64>>,
    /// Limits of each channel.
    speed: Vec<f64>,
    accel: Vec<f64>,
}

/// `before`: the incoming configuration of a moving start and its metric distance to the path's
/// first node.
fn profile(grid: &Grid, limits: &TimingLimits, before: Option<(&Config, f64)>) -> Result<Profile, TimingError> {
    let n = grid.s.len();
    let channels = limits.channel_count();
    let ds: Vec<f64> = grid.s.windows(2).map(|w| w[1] - w[0]).collect();
    let (mut angles, mut row) = (Vec::new(), Vec::new());
    let mut values = vec![Vec::with_capacity(n); channels];
    let mut tips = Vec::with_capacity(n);
    let mut bodies = Vec::with_capacity(n);
    for q in &grid.q {
        let (body, tip) = limits.poses(q, &mut angles)?;
        bodies.push(body);
        tips.push(tip);
        limits.channel_values(q, &mut angles, &mut row)?;
        for (c, v) in row.iter().enumerate() {
            values[c].push(*v);
        }
    }
    let mut chord = vec![vec![0.0; n.saturating_sub(1)]; channels];
    let mut first = vec![vec![0.0; n]; channels];
    let mut second = vec![vec![0.0; n]; channels];
    for c in 0..channels {
        for i in 0..n.saturating_sub(1) {
            chord[c][i] = (values[c][i + 1] - values[c][i]) / ds[i];
        }
        for i in 0..n {
            if n < 2 {
                break;
            }
            if i == 0 || i + 1 == n {
                // At rest at both ends (x = 0): only f' matters there.
                first[c][i] = chord[c][i.min(n - 2)];
            } else {
                let span = ds[i - 1] + ds[i];
                first[c][i] = (values[c][i + 1] - values[c][i - 1]) / span;
                second[c][i] = 2.0 * (chord[c][i] - chord[c][i - 1]) / span;
            }
        }
    }
    // Moving at the start: f' and f'' at the first node from the incoming interval too (as an
    // interior node), since x₀ > 0 there.
    if let (Some((b, span0)), true) = (before, n >= 2) {
        if span0 > 0.0 {
            limits.channel_values(b, &mut angles, &mut row)?;
            for c in 0..channels {
                let incoming = (values[c][0] - row[c]) / span0;
                let span = span0 + ds[0];
                first[c][0] = (values[c][1] - row[c]) / span;
                second[c][0] = 2.0 * (chord[c][0] - incoming) / span;
            }
        }
    }
    let mut tip_chord = vec![0.0; n.saturating_sub(1)];
    let mut caps = vec![None; n];
    for i in 0..n {
        if let Some((p, cap)) = &tips[i] {
            if let Some(cap) = cap {
                if !(cap.is_finite() && *cap > 0.0) {
                    return Err(TimingError::BadLimit(format!("zone speed cap {cap} is not positive and finite")));
                }
            }
            caps[i] = *cap;
            if let Some(Some((next, _))) = tips.get(i + 1) {
                tip_chord[i] = (next - p).norm() / ds[i];
            }
        }
    }
    let tightened = |caps: &[Option<f64>]| -> Vec<Option<f64>> {
        (0..n).map(|i| caps[i.saturating_sub(1)..(i + 2).min(n)].iter().flatten().copied().reduce(f64::min)).collect()
    };
    let tip_cap = tightened(&caps);
    let mut body_chord = vec![0.0; n.saturating_sub(1)];
    if let Some(body) = &limits.body {
        for i in 0..n.saturating_sub(1) {
            if let (Some(a), Some(b)) = (&bodies[i], &bodies[i + 1]) {
                body_chord[i] = capsule_displacement(&body.capsules, a, b) / ds[i];
            }
        }
    }
    let body_caps = limits.body_caps(&grid.q, &bodies)?;
    let body_cap = tightened(&body_caps);
    let (speed, accel) = (0..channels).map(|c| limits.channel(c).0).map(|l| (l.max_speed, l.max_accel)).unzip();
    Ok(Profile { ds, chord, first, second, tip_chord, tip_cap, body_chord, body_cap, speed, accel })
}

/// Per-node multipliers of the limits (tightened by the repairs).
struct Scales {
    speed: Vec<f64>,
    accel: Vec<f64>,
}

/// Largest x = ṡ² at node i from the speed limits.
fn max_x(p: &Profile, i: usize, safety: f64, scales: &Scales) -> f64 {
    let n = p.first.first().map_or(p.tip_cap.len(), Vec::len);
    let mut bound = f64::INFINITY;
    let adjacent = |v: &[f64]| {
        let before = if i > 0 { v[i - 1].abs() } else { 0.0 };
        let after = if i + 1 < n { v[i].abs() } else { 0.0 };
        before.max(after)
    };
    for (c, chord) in p.chord.iter().enumerate() {
        let slope = adjacent(chord);
        if slope > 0.0 {
            bound = bound.min((scales.speed[i] * safety * p.speed[c] / slope).powi(2));
        }
    }
    for (cap, chord) in [(p.tip_cap[i], &p.tip_chord), (p.body_cap[i], &p.body_chord)] {
        let Some(cap) = cap else { continue };
        let slope = adjacent(chord);
        if slope > 0.0 {
            bound = bound.min((scales.speed[i] * safety * cap / slope).powi(2));
        }
    }
    bound
}

/// The u = s̈ allowed at node i for x = ṡ² by the acceleration limits: [lo, hi], empty if lo > hi.
fn u_range(p: &Profile, i: usize, x: f64, safety: f64, scales: &Scales) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for c in 0..p.first.len() {
        let a = scales.accel[i] * safety * p.accel[c];
        let (f1, f2x) = (p.first[c][i], p.second[c][i] * x);
        if f1 != 0.0 {
            let (l, h) = ((-a - f2x) / f1, (a - f2x) / f1);
            lo = lo.max(l.min(h));
            hi = hi.min(l.max(h));
        } else if f2x.abs() > a {
            return (f64::INFINITY, f64::NEG_INFINITY);
        }
    }
    (lo, hi)
}

/// The u range at node i that also lands x_{i+1} in [0, next_max].
fn step_range(p: &Profile, i: usize, x: f64, next_max: f64, safety: f64, scales: &Scales) -> (f64, f64) {
    let (lo, hi) = u_range(p, i, x, safety, scales);
    let two_ds = 2.0 * p.ds[i];
    (lo.max(-x / two_ds), hi.min((next_max - x) / two_ds))
}

/// ṡ² at every node: backward (controllable sets) then forward (greedy) pass from `x_start`
/// (0: at rest); `Err(β₀)` when `x_start` is above the largest x₀ = β₀ from which the backward
/// pass can bring the path to rest.
fn topp(p: &Profile, safety: f64, scales: &Scales, x_start: f64) -> Result<Vec<f64>, f64> {
    let n = p.tip_cap.len();
    let mut x = vec![0.0; n];
    if n < 2 {
        return if x_start == 0.0 { Ok(x) } else { Err(0.0) };
    }
    let beta = controllable(p, safety, scales, x_start)?;
    x[0] = x_start;
    // Forward: from the start, the largest u that keeps the next node controllable.
    for i in 0..n - 1 {
        let (lo, hi) = step_range(p, i, x[i], beta[i + 1], safety, scales);
        let u = if hi >= lo { hi } else { lo.min(hi.max(-x[i] / (2.0 * p.ds[i]))) };
        x[i + 1] = (x[i] + 2.0 * p.ds[i] * u).clamp(0.0, beta[i + 1]);
    }
    x[n - 1] = 0.0;
    Ok(x)
}

/// Backward pass: beta[i] = largest x at node i from which rest at the end stays reachable;
/// `Err(β₀)` when `x_start` is above β₀. The feasible x form an interval containing 0 (x = 0,
/// u = 0 is always feasible; the constraints are linear in (x, u)), so bisection finds its upper
/// end.
fn controllable(p: &Profile, safety: f64, scales: &Scales, x_start: f64) -> Result<Vec<f64>, f64> {
    let n = p.tip_cap.len();
    let mut beta = vec![0.0; n];
    for i in (0..n - 1).rev() {
        let feasible = |x: f64| {
            let (lo, hi) = step_range(p, i, x, beta[i + 1], safety, scales);
            lo <= hi
        };
        // At a moving start the speed there is given: only whether rest stays reachable from it
        // is asked, so its speed bound is not imposed (the motion it continues set that speed).
        let top = max_x(p, i, safety, scales);
        let top = if i == 0 && x_start > 0.0 { top.max(x_start) } else { top };
        beta[i] = if top.is_finite() && feasible(top) {
            top
        } else {
            // An infinite speed bound (a node where nothing moves) is capped by what the
            // acceleration allows; 1e12 mm²/s² is far beyond any drive.
            let (mut lo, mut hi) = (0.0, top.min(1e12));
            for _ in 0..80 {
                let mid = 0.5 * (lo + hi);
                if feasible(mid) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            lo
        };
    }
    if x_start > beta[0] * (1.0 + 1e-9) {
        return Err(beta[0]);
    }
    Ok(beta)
}

/// Braking as hard as the limits allow from `x_start` > 0, every node kept controllable: ṡ² at
/// the nodes up to the stop, and where the stop is: `(i, d)`, inside interval i at `d` ≤ Δs_i
/// from node i.
fn brake(p: &Profile, safety: f64, scales: &Scales, x_start: f64) -> Result<(Vec<f64>, usize, f64), f64> {
    let n = p.tip_cap.len();
    if n < 2 {
        return Err(0.0);
    }
    let beta = controllable(p, safety, scales, x_start)?;
    let mut x = vec![x_start];
    for i in 0..n - 1 {
        let (lo, hi) = u_range(p, i, x[i], safety, scales);
        // The strongest braking allowed; where the range is empty (a corner the grid could not
        // resolve) the harder of its bounds, left to the repairs.
        let mut u = lo.min(hi);
        let two_ds = 2.0 * p.ds[i];
        u = u.min((beta[i + 1] - x[i]) / two_ds);
        let next = x[i] + two_ds * u;
        if next <= 0.0 || i + 2 == n {
            let d = if u < 0.0 { (x[i] / (-2.0 * u)).min(p.ds[i]) } else { p.ds[i] };
            return Ok((x, i, d));
        }
        x.push(next);
    }
    Err(beta[0])
}

/// Node times and path speeds of a profile x = ṡ².
struct Timed {
    t: Vec<f64>,
    sdot: Vec<f64>,
    /// s̈ on each interval.
    u: Vec<f64>,
}

fn timed(ds: &[f64], x: &[f64]) -> Result<Timed, TimingError> {
    let n = x.len();
    let sdot: Vec<f64> = x.iter().map(|v| v.max(0.0).sqrt()).collect();
    let mut t = vec![0.0; n];
    let mut u = vec![0.0; n.saturating_sub(1)];
    for i in 0..n.saturating_sub(1) {
        let speed = sdot[i] + sdot[i + 1];
        if speed.is_nan() || speed <= 0.0 {
            return Err(TimingError::Stalled { node: i });
        }
        t[i + 1] = t[i] + 2.0 * ds[i] / speed;
        u[i] = (x[i + 1] - x[i]) / (2.0 * ds[i]);
    }
    Ok(Timed { t, sdot, u })
}

/// Intervals crossed at next to no speed: both ends (nearly) at rest. The forward pass can be
/// forced to a stop at an interior node (x there pinned to β by a braking constraint) that the
/// one-acceleration-per-interval model cannot leave within the next interval; its time would be
/// 2Δs/(ṡᵢ + ṡᵢ₊₁), without bound. Splitting such an interval lets the motion start again.
/// (A stop's last, partial, interval also ends near rest, but it is short: it takes less than a
/// control period and is no stall.)
fn stalled_intervals(ds: &[f64], x: &[f64], period: f64) -> Vec<usize> {
    let sdot: Vec<f64> = x.iter().map(|v| v.max(0.0).sqrt()).collect();
    // Relative to the fastest node: rounding leaves ~1e-11 mm²/s² where the exact x is 0.
    let floor = 1e-6 * sdot.iter().copied().fold(0.0, f64::max);
    (0..ds.len())
        .filter(|&i| {
            let speed = sdot[i] + sdot[i + 1];
            speed <= floor && 2.0 * ds[i] > period * speed
        })
        .collect()
}

/// Splits the intervals `at` of `grid` at their midpoints (on the path's straight pieces: grid
/// nodes lie on them, so a midpoint does too), each new node's repair scales the tighter of its
/// neighbours'.
fn split_intervals(space: &PlanningSpace, grid: &mut Grid, scales: &mut Scales, at: &[usize]) {
    for &i in at.iter().rev() {
        let (s, q) = (0.5 * (grid.s[i] + grid.s[i + 1]), space.interpolate(&grid.q[i], &grid.q[i + 1], 0.5));
        grid.s.insert(i + 1, s);
        grid.q.insert(i + 1, q);
        for v in [&mut scales.speed, &mut scales.accel] {
            let tighter = v[i].min(v[i + 1]);
            v.insert(i + 1, tighter);
        }
    }
}

/// Samples the timed grid at every tick of `period` with time scaled by `stretch` (≥ 1), the
/// duration rounded up to whole ticks: by a uniform slow-down when `uniform`, else by holding the
/// end until the next tick.
fn sample(
    space: &PlanningSpace,
    grid: &Grid,
    timed: &Timed,
    period: ControlPeriod,
    stretch: f64,
    uniform: bool,
) -> Trajectory {
    let n = grid.s.len();
    let duration = timed.t[n - 1] * stretch;
    if n < 2 || duration <= 0.0 {
        return Trajectory { times: vec![0.0], configs: vec![grid.q[0].clone()] };
    }
    // Rounding up to whole ticks slows the motion uniformly by k ≥ 1 (never faster): speeds scale
    // by 1/k ≤ 1 and accelerations by 1/k², so every limit met before is met after. A duration
    // that already is a whole number of ticks up to rounding noise keeps it (no extra tick).
    let ticks: Tick = period.ceil(duration).unwrap_or(1).max(1);
    let k = if uniform { period.seconds(ticks) / timed.t[n - 1] } else { stretch };
    let mut times = Vec::with_capacity(ticks as usize + 1);
    let mut configs: Vec<Config> = Vec::with_capacity(ticks as usize + 1);
    let mut i = 0;
    for m in 0..=ticks {
        let time = period.seconds(m);
        if m == ticks || (!uniform && time / k >= timed.t[n - 1]) {
            times.push(time);
            configs.push(grid.q[n - 1].clone());
            if m == ticks {
                break;
            }
            continue;
        }
        // Unscaled time: t = time / k.
        let tu = time / k;
        while i + 2 < n && timed.t[i + 1] <= tu {
            i += 1;
        }
        let tau = (tu - timed.t[i]).max(0.0);
        let ds = grid.s[i + 1] - grid.s[i];
        let along = (timed.sdot[i] * tau + 0.5 * timed.u[i] * tau * tau).clamp(0.0, ds);
        times.push(time);
        configs.push(space.interpolate(&grid.q[i], &grid.q[i + 1], along / ds));
    }
    Trajectory { times, configs }
}

/// Times `path` (at rest at both ends) so that every limit holds; see the module documentation.
/// `space` gives the metric of the arc length; configurations are the robot's angles with the
/// stage coordinate (if `limits.stage`) at its index.
pub fn time_scale(
    space: &PlanningSpace,
    path: &[Config],
    limits: &TimingLimits,
    settings: &TimingSettings,
) -> Result<TimedTrajectory, TimingError> {
    time_scale_from(space, path, limits, settings, &Start::Rest)
}

/// Times `path` from `start` (at rest, or continuing a motion) to rest at its end so that every
/// limit holds, the first sample's acceleration measured against the incoming interval; see the
/// module documentation.
pub fn time_scale_from(
    space: &PlanningSpace,
    path: &[Config],
    limits: &TimingLimits,
    settings: &TimingSettings,
    start: &Start,
) -> Result<TimedTrajectory, TimingError> {
    scale(space, path, limits, settings, start, false)
}

/// The shortest stop along `path` continuing the motion `before → path[0]` (one control period):
/// braking as hard as every limit allows, every node kept controllable, to rest where the
/// braking ends, on the path (a prefix of it; the rest is not travelled). A start at rest is a
/// trajectory of one sample. [`TimingError::CannotStop`] when the whole path is too short.
pub fn stop_along(
    space: &PlanningSpace,
    path: &[Config],
    limits: &TimingLimits,
    settings: &TimingSettings,
    before: &Config,
) -> Result<TimedTrajectory, TimingError> {
    let moving = path.first().is_some_and(|q| space.distance(before, q) > 0.0);
    if !moving {
        settings.validate()?;
        check_path(space, path, limits)?;
        let trajectory = Trajectory::new(vec![0.0], vec![path[0].clone()])?;
        let report = super::report::evaluate(&trajectory, limits)?;
        return Ok(TimedTrajectory { trajectory, report, repairs: 0, stretch: 1.0, tick_rounding: 1.0, grid_nodes: 1 });
    }
    scale(space, path, limits, settings, &Start::Moving { before: before.clone() }, true)
}

fn scale(
    space: &PlanningSpace,
    path: &[Config],
    limits: &TimingLimits,
    settings: &TimingSettings,
    start: &Start,
    stop: bool,
) -> Result<TimedTrajectory, TimingError> {
    let period = settings.validate()?;
    limits.validate()?;
    check_path(space, path, limits)?;
    let before = match start {
        Start::Rest => None,
        Start::Moving { before } => {
            check_path(space, std::slice::from_ref(before), limits)?;
            Some(before)
        }
    };
    // The start speed along the path (metric mm/s); a start that does not move is a rest.
    let start_speed = before.map_or(0.0, |b| space.distance(b, &path[0]) / period.as_seconds());
    let before = before.filter(|_| start_speed > 0.0);
    let mut full = build_grid(space, path, limits, settings, before)?;
    if before.is_some() && full.s.len() < 2 {
        return Err(TimingError::CannotStop { speed: start_speed, max: 0.0 });
    }
    let stop = stop && before.is_some();
    let before_span = before.map(|b| (b, space.distance(b, &path[0])));
    let mut prof = profile(&full, limits, before_span)?;
    let incoming = before.map(|b| (b.as_slice(), period.as_seconds()));
    let x_start = start_speed * start_speed;
    let mut scales = Scales { speed: vec![1.0; full.s.len()], accel: vec![1.0; full.s.len()] };
    // Ratios within this of 1 count as met: the samples' differences are exact to rounding.
    const TOLERANCE: f64 = 1.0 + 1e-9;
    let mut repairs = 0;
    // Rounds of splitting stalled intervals (each halves them; a few suffice, see
    // `stalled_intervals`), after which a stall is an error.
    const MAX_SPLITS: usize = 8;
    let mut splits = 0;
    loop {
        let cannot = |beta: f64| TimingError::CannotStop { speed: start_speed, max: beta.max(0.0).sqrt() };
        let (grid, x) = if stop {
            let (mut x, i, d) = brake(&prof, settings.safety, &scales, x_start).map_err(cannot)?;
            // The path up to the stop: nodes 0..=i, then the stop inside interval i.
            let mut cut = Grid { s: full.s[..=i].to_vec(), q: full.q[..=i].to_vec() };
            cut.s.push(full.s[i] + d);
            cut.q.push(space.interpolate(&full.q[i], &full.q[i + 1], (d / prof.ds[i]).min(1.0)));
            x.push(0.0);
            (std::borrow::Cow::Owned(cut), x)
        } else {
            (std::borrow::Cow::Borrowed(&full), topp(&prof, settings.safety, &scales, x_start).map_err(cannot)?)
        };
        let nodes = grid.s.len();
        let ds: Vec<f64> = grid.s.windows(2).map(|w| w[1] - w[0]).collect();
        let stalls = stalled_intervals(&ds, &x, settings.period);
        if !stalls.is_empty() && splits < MAX_SPLITS {
            // The cut grid of a stop shares its intervals' indices with the full one (its last,
            // partial, interval lies in the full one of the same index).
            drop(grid);
            split_intervals(space, &mut full, &mut scales, &stalls);
            prof = profile(&full, limits, before_span)?;
            splits += 1;
            continue;
        }
        let timing = timed(&ds, &x)?;
        check_duration(timing.t[nodes - 1], settings)?;
        let trajectory = sample(space, &grid, &timing, period, 1.0, before.is_none());
        let (report, violations) = analyse(&trajectory, limits, TOLERANCE, incoming)?;
        if violations.is_empty() {
            let tick_rounding = trajectory.duration() / timing.t[nodes - 1];
            return Ok(TimedTrajectory { trajectory, report, repairs, stretch: 1.0, tick_rounding, grid_nodes: nodes });
        }
        if repairs >= settings.max_repairs {
            if before.is_some() {
                // A uniform stretch would change the start speed.
                let ratio = violations.iter().map(|v| v.ratio).fold(1.0, f64::max);
                return Err(TimingError::LimitsNotMet { ratio });
            }
            return stretch_until_met(space, &full, &timing, limits, settings, repairs, nodes);
        }
        repairs += 1;
        let k = trajectory.duration() / timing.t[nodes - 1].max(f64::MIN_POSITIVE);
        tighten(&mut scales, &timing.t, k, &violations, settings.period);
    }
}

/// Tightens the limits of the grid nodes whose (scaled) time is near a violation, by the worst
/// excess seen near each node (once per round, relative to the current scale).
fn tighten(scales: &mut Scales, t: &[f64], k: f64, violations: &[Violation], period: f64) {
    let n = t.len();
    let (mut speed, mut accel) = (vec![1.0f64; n], vec![1.0f64; n]);
    for v in violations {
        let (start, end) = ((v.start - period) / k, (v.end + period) / k);
        let from = t.partition_point(|&x| x < start).saturating_sub(1);
        let to = t.partition_point(|&x| x <= end).min(n);
        let worst = if v.accel { &mut accel } else { &mut speed };
        for w in &mut worst[from..to] {
            *w = w.max(v.ratio);
        }
    }
    for i in 0..n {
        // 2% beyond the measured excess. An acceleration spike at a corner scales with the square
        // root of the budget, hence the square for accelerations.
        scales.speed[i] *= (0.98 / speed[i]).min(1.0);
        scales.accel[i] *= (0.98 / accel[i]).min(1.0).powi(2);
    }
}

/// Last resort: stretch time uniformly until the samples meet every limit.
fn stretch_until_met(
    space: &PlanningSpace,
    grid: &Grid,
    timing: &Timed,
    limits: &TimingLimits,
    settings: &TimingSettings,
    repairs: usize,
    nodes: usize,
) -> Result<TimedTrajectory, TimingError> {
    let period = settings.validate()?;
    let mut stretch = 1.0;
    let mut worst = f64::INFINITY;
    for _ in 0..30 {
        check_duration(timing.t[nodes - 1] * stretch, settings)?;
        let trajectory = sample(space, grid, timing, period, stretch, true);
        let (report, violations) = analyse(&trajectory, limits, 1.0 + 1e-9, None)?;
        worst = violations.iter().map(|v| v.ratio).fold(1.0, f64::max);
        if violations.is_empty() {
            let tick_rounding = trajectory.duration() / (timing.t[nodes - 1] * stretch);
            return Ok(TimedTrajectory { trajectory, report, repairs, stretch, tick_rounding, grid_nodes: nodes });
        }
        // Speeds scale with 1/stretch, accelerations with 1/stretch² (1/stretch for a corner
        // spike): stretching by the worst ratio is enough for both, a little more for sampling.
        stretch *= worst * 1.01;
    }
    Err(TimingError::LimitsNotMet { ratio: worst })
}

/// A trajectory of `duration` (s) is not sampled when it is longer than the settings allow.
fn check_duration(duration: f64, settings: &TimingSettings) -> Result<(), TimingError> {
    if duration.is_finite() && duration <= settings.max_duration {
        Ok(())
    } else {
        Err(TimingError::TooLong { duration, max: settings.max_duration })
    }
}

fn check_path(space: &PlanningSpace, path: &[Config], limits: &TimingLimits) -> Result<(), TimingError> {
    if path.is_empty() {
        return Err(TimingError::EmptyPath);
    }
    let expected = limits.config_len();
    if space.dim() != expected || space.weights.len() != expected {
        return Err(TimingError::BadSettings(format!(
            "the space has {} coordinates, the limits describe {expected}",
            space.dim()
        )));
    }
    if space.weights.iter().any(|w| !(w.is_finite() && *w > 0.0)) {
        return Err(TimingError::BadSettings("the space's weights must be positive and finite".into()));
    }
    for (index, q) in path.iter().enumerate() {
        if q.len() != expected {
            return Err(TimingError::Dimension { index, expected, got: q.len() });
        }
        if q.iter().any(|v| !v.is_finite()) {
            return Err(TimingError::NonFinite { index });
        }
    }
    Ok(())
}
