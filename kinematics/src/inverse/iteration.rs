//! The bounded Levenberg–Marquardt iteration shared by every solve of this module.
//!
//! Cost `½ (|r_p|² + |r_a|²)` with the residuals of [`residual`]. Each iteration builds the
//! gradient `g = Jᵀr` and the Gauss–Newton matrix `A = JᵀJ`, holds a variable that sits at a
//! bound with its descent direction pointing out (active set), solves
//! `(A + μ (diag A + ε)) δ = −g` over the free variables by Cholesky, clamps the step into the
//! bounds and accepts it when the cost falls (gain ratio ρ > 0; Nielsen's update of μ).
//!
//! It stops at the first of: the goal met (position error and axis angle within the goals of
//! [`Settings`]); a stationary point (projected gradient below rounding); a step that vanishes
//! (or, with [`Settings::stop_on_clamped_step`], is cut by the bounds into one that) cannot
//! reduce the linear model; an accepted step that gains less than
//! [`Settings::stall`] of the cost (unless polishing); damping beyond 1e20; the iteration
//! budget (rejected steps count). With [`Settings::adapt_cone`] a stop short of the goal first
//! relaxes the axis to its cone, then weighs a violated cone up (see [`Solver::tighten`]).

use super::chain::{evaluate, residual, Problem, State};

/// How one run of the iteration behaves.
#[derive(Debug, Clone, Copy)]
pub(super) struct Settings {
    /// Iterations per run, rejected steps included.
    pub max_iterations: usize,
    /// Initial Marquardt damping μ (dimensionless: it scales diag A).
    pub initial_damping: f64,
    /// The run is done when the position error is within this (mm)...
    pub position_goal: f64,
    /// ...and the axis within the cone plus this (rad).
    pub axis_goal: f64,
    /// Relative cost decrease of an accepted step below which the run counts as stalled.
    pub stall: f64,
    /// Whether a stall changes the axis problem (cone slack, then weight) instead of stopping.
    pub adapt_cone: bool,
    /// Whether a step that the bounds cut into one predicting no decrease ends the run (the
    /// multi-start's rule: it has other starts) or is rejected with more damping.
    pub stop_on_clamped_step: bool,
}

/// Smallest factor by which a good step shrinks the damping.
const MU_SHRINK: f64 = 0.1;

/// Axis weight of a polish, as a multiple of the base weight.
const POLISH_WEIGHT: f64 = 1e3;

/// Largest axis weight, as a multiple of the base weight: past it the cone is as hard as the
/// solver needs for the unreachable report.
const MAX_WEIGHT_GROWTH: f64 = 1e6;

/// One solve's buffers and settings: allocated once, reused by every start and iteration.
pub(super) struct Solver<'a> {
    pub problem: &'a Problem<'a>,
    pub settings: Settings,
    lo: Vec<f64>,
    hi: Vec<f64>,
    pub current: State,
    trial: State,
    gradient: Vec<f64>,
    normal: Vec<f64>,
    step: Vec<f64>,
    free: Vec<bool>,
    /// Axis residual weight (mm/rad) and the slack (rad) it applies beyond.
    weight: f64,
    /// Iterate to convergence, without giving up on a slow start (for the unreachable report).
    pub polish: bool,
    slack: f64,
    /// The free variables, their damped matrix's Cholesky factor and the solved step.
    index: Vec<usize>,
    factor: Vec<f64>,
    solution: Vec<f64>,
    /// Iterations of the last run.
    pub iterations: usize,
}

impl<'a> Solver<'a> {
    pub fn new(problem: &'a Problem<'a>, settings: Settings) -> Self {
        let n = problem.columns();
        let (lo, hi) = problem.bounds();
        Self {
            problem,
            settings,
            lo,
            hi,
            current: State::new(n),
            trial: State::new(n),
            gradient: vec![0.0; n],
            normal: vec![0.0; n * n],
            step: vec![0.0; n],
            free: vec![true; n],
            weight: problem.axis_scale,
            polish: false,
            slack: 0.0,
            index: Vec::with_capacity(n),
            factor: vec![0.0; n * n],
            solution: vec![0.0; n],
            iterations: 0,
        }
    }

    fn solved(&self, s: &State) -> bool {
        s.position_error <= self.settings.position_goal && self.meets_cone(s.axis_error, self.settings.axis_goal)
    }

    /// Whether `axis_error` is within the cone plus `slack` (rad).
    pub fn meets_cone(&self, axis_error: Option<f64>, slack: f64) -> bool {
        match (self.problem.axis, axis_error) {
            (Some((_, cone)), Some(theta)) => theta <= cone + slack,
            _ => true,
        }
    }

    /// Iterates from `start` (clamped into the bounds); the end point is `self.current`.
    pub fn run_start(&mut self, start: &[f64]) {
        let n = start.len();
        for (i, a) in self.current.angles.iter_mut().enumerate() {
            *a = start[i].clamp(self.lo[i], self.hi[i]);
        }
        // Aim at the target axis itself first: for a target the robot can meet exactly this is
        // a zero-residual problem, which converges fast; only if that stalls is the cone's
        // slack given. A polish starts from a stalled end point, so it keeps the cone's slack
        // and a heavy weight: the closest point that meets the cone is what it is after.
        self.weight = self.problem.axis_scale;
        self.slack = 0.0;
        if self.polish {
            if let Some((_, cone)) = self.problem.axis {
                // A hair inside the cone, so that the penalty's equilibrium (a violation of
                // about 1e-7 rad at this weight) still meets it.
                self.slack = (cone - 1e-6).max(0.0);
                self.weight *= POLISH_WEIGHT;
            }
        }
        evaluate(self.problem, &mut self.current);
        residual(self.problem, &mut self.current, self.weight, self.slack);
        // Marquardt damping μ·diag(A): dimensionless, so it survives changes of the axis weight.
        let mut mu = self.settings.initial_damping;
        let mut nu = 2.0;
        self.iterations = 0;
        for _ in 0..self.settings.max_iterations {
            if self.solved(&self.current) {
                break;
            }
            self.iterations += 1;
            let c = &self.current;
            // Gradient and Gauss–Newton matrix of the cost.
            for i in 0..n {
                self.gradient[i] = c.jp[i].dot(&c.rp) + c.ja[i].dot(&c.ra);
                for k in 0..=i {
                    let v = c.jp[i].dot(&c.jp[k]) + c.ja[i].dot(&c.ja[k]);
                    self.normal[i * n + k] = v;
                    self.normal[k * n + i] = v;
                }
            }
            // Active set: a variable at its bound whose descent direction points out stays put.
            let mut any_free = false;
            let mut gmax: f64 = 0.0;
            for i in 0..n {
                let g = self.gradient[i];
                let a = c.angles[i];
                self.free[i] = !((a >= self.hi[i] && g < 0.0) || (a <= self.lo[i] && g > 0.0));
                if self.free[i] {
                    any_free = true;
                    gmax = gmax.max(g.abs());
                }
            }
            let dmax = (0..n).map(|i| self.normal[i * n + i]).fold(0.0, f64::max);
            // Stationary (a local minimum, or a saddle such as the straight robot below a
            // target on its axis): tighten the cone if it is what is not met, else give up.
            let stationary = !any_free || gmax <= 1e-14 * (1.0 + dmax) * (1.0 + c.cost.sqrt());
            if stationary {
                if self.tighten(&mut mu) {
                    continue;
                }
                break;
            }
            if !self.lm_step(mu, dmax) {
                mu *= nu;
                nu *= 2.0;
                continue;
            }
            // Predicted decrease from the linear model with the clamped step.
            let c = &self.current;
            let mut moved: f64 = 0.0;
            for i in 0..n {
                let a = (c.angles[i] + self.step[i]).clamp(self.lo[i], self.hi[i]);
                self.step[i] = a - c.angles[i];
                self.trial.angles[i] = a;
                moved = moved.max(self.step[i].abs());
            }
            let mut lp = c.rp;
            let mut la = c.ra;
            for i in 0..n {
                lp += c.jp[i] * self.step[i];
                la += c.ja[i] * self.step[i];
            }
            let predicted = c.cost - 0.5 * (lp.norm_squared() + la.norm_squared());
            if !self.settings.stop_on_clamped_step && moved > 1e-15 && (predicted.is_nan() || predicted <= 0.0) {
                // The clamp cut the step into one the model cannot use: damp more (shorter,
                // better aligned with the gradient) instead of stopping.
                mu *= nu;
                nu *= 2.0;
                if mu > 1e20 {
                    break;
                }
                continue;
            }
            if moved <= 1e-15 || predicted.is_nan() || predicted <= 0.0 {
                // The step vanishes or cannot reduce the cost: converged as far as it goes.
                if self.tighten(&mut mu) {
                    continue;
                }
                break;
            }
            evaluate(self.problem, &mut self.trial);
            residual(self.problem, &mut self.trial, self.weight, self.slack);
            let rho = (c.cost - self.trial.cost) / predicted;
            if rho > 0.0 {
                let gain = c.cost - self.trial.cost;
                let stalled = gain < self.settings.stall * c.cost;
                std::mem::swap(&mut self.current, &mut self.trial);
                mu *= (1.0 - (2.0 * rho - 1.0).powi(3)).max(MU_SHRINK);
                mu = mu.max(1e-15);
                nu = 2.0;
                // A zero-residual solve gains fast; a crawl means a local minimum (or a cone
                // against the position): change the problem or try the next start.
                if stalled && !self.polish && !self.solved(&self.current) {
                    if self.tighten(&mut mu) {
                        continue;
                    }
                    break;
                }
            } else {
                mu *= nu;
                nu *= 2.0;
                if mu > 1e20 {
                    if self.tighten(&mut mu) {
                        continue;
                    }
                    break;
                }
            }
        }
    }

    /// When a start stalls short of the target: first lets the axis use the cone's slack, then
    /// weighs a violated cone ten times more at each stall, so that the start moves toward the
    /// closest point that meets it; false when there is nothing left to change (always without
    /// [`Settings::adapt_cone`]).
    fn tighten(&mut self, mu: &mut f64) -> bool {
        if !self.settings.adapt_cone {
            return false;
        }
        let Some((_, cone)) = self.problem.axis else { return false };
        if self.slack < cone {
            self.slack = cone;
        } else if self.meets_cone(self.current.axis_error, 2.0 * self.settings.axis_goal)
            || self.weight >= self.problem.axis_scale * MAX_WEIGHT_GROWTH
        {
            return false;
        } else {
            self.weight *= 10.0;
        }
        residual(self.problem, &mut self.current, self.weight, self.slack);
        *mu = self.settings.initial_damping;
        true
    }

    /// Solves (A + μ (diag A + ε)) δ = −g over the free variables into `step` (zero for the
    /// held ones) by a dense Cholesky factorisation; false when the damped matrix is not
    /// positive definite.
    fn lm_step(&mut self, mu: f64, dmax: f64) -> bool {
        let n = self.step.len();
        self.index.clear();
        self.index.extend((0..n).filter(|&i| self.free[i]));
        let (idx, m, l) = (&self.index, self.index.len(), &mut self.factor);
        for (a, &i) in idx.iter().enumerate() {
            for (b, &k) in idx.iter().enumerate() {
                l[a * m + b] = self.normal[i * n + k];
            }
            // ε keeps a variable with no effect (a zero column) from making A singular.
            l[a * m + a] += mu * (self.normal[i * n + i] + 1e-9 * dmax + 1e-300);
        }
        for a in 0..m {
            for b in 0..=a {
                let mut s = l[a * m + b];
                for k in 0..b {
                    s -= l[a * m + k] * l[b * m + k];
                }
                if a == b {
                    if s.is_nan() || s <= 0.0 {
                        return false;
                    }
                    // The diagonal holds 1/L_aa: multiplications instead of divisions later.
                    l[a * m + a] = 1.0 / s.sqrt();
                } else {
                    l[a * m + b] = s * l[b * m + b];
                }
            }
        }
        let y = &mut self.solution;
        for a in 0..m {
            let mut s = -self.gradient[idx[a]];
            for k in 0..a {
                s -= l[a * m + k] * y[k];
            }
            y[a] = s * l[a * m + a];
        }
        for a in (0..m).rev() {
            let mut s = y[a];
            for k in a + 1..m {
                s -= l[k * m + a] * y[k];
            }
            y[a] = s * l[a * m + a];
        }
        self.step.fill(0.0);
        for (a, &i) in idx.iter().enumerate() {
            self.step[i] = y[a];
        }
        true
    }
}
