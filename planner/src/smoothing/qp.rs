//! The knot-smoothing quadratic program, solved with clarabel.
//!
//! Variables: every coordinate of every knot that is not fixed (first and last knot, pinned
//! knots, coordinates whose bounds coincide). Objective: `accel_weight·Σ (w_j Δ²x)² +
//! jerk_weight·Σ (w_j Δ³x)²` over the extended sequence (end knots repeated: at rest), see
//! [`super::cost`]. Constraints: each variable within its knot bounds ([`super::regions`]).
//!
//! clarabel specifics handled here: P is assembled as its upper triangle only (clarabel drops a
//! lower triangle silently), `verbose` is off (it defaults to on), and `AlmostSolved` is accepted
//! only after the solution passes the same bound check as `Solved`; every other status is a failure.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus};
use thiserror::Error;

use super::cost::difference_rows;
use super::regions::KnotBounds;
use crate::space::{Config, PlanningSpace};

/// Why the QP gave no usable solution.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum QpError {
    #[error("bad QP settings: {0}")]
    Settings(String),
    #[error("QP input: {0}")]
    Input(String),
    #[error("clarabel rejected the problem: {0}")]
    Setup(String),
    #[error("clarabel stopped with status {0}")]
    Status(String),
    #[error("clarabel reported {status} but a bound is violated by {violation:.3e} mm (tolerance {tolerance:.1e})")]
    Infeasible { status: String, violation: f64, tolerance: f64 },
}

/// Settings of the knot QP. Build with [`QpSettings::builder`] or take the default.
#[derive(Debug, Clone, PartialEq)]
pub struct QpSettings {
    /// Weight of the squared second differences (acceleration).
    pub accel_weight: f64,
    /// Weight of the squared third differences (jerk); 0 to leave jerk out.
    pub jerk_weight: f64,
    /// clarabel's iteration limit.
    pub max_iter: u32,
    /// clarabel's time limit (s).
    pub time_limit: f64,
    /// Largest accepted bound violation of a solution, weighted by the metric (mm); the solution
    /// is then clamped into the bounds exactly.
    pub feasibility_tolerance: f64,
}

impl Default for QpSettings {
    fn default() -> Self {
        Self {
            accel_weight: 1.0,
            jerk_weight: 0.0,
            max_iter: 200,
            time_limit: f64::INFINITY,
            feasibility_tolerance: 1e-6,
        }
    }
}

impl QpSettings {
    /// A builder starting from the defaults.
    pub fn builder() -> QpSettingsBuilder {
        QpSettingsBuilder { settings: Self::default() }
    }

    fn validate(&self) -> Result<(), QpError> {
        let weight_ok = |w: f64| w.is_finite() && w >= 0.0;
        if !weight_ok(self.accel_weight) || !weight_ok(self.jerk_weight) {
            return Err(QpError::Settings("weights must be finite and ≥ 0".into()));
        }
        if self.accel_weight + self.jerk_weight <= 0.0 {
            return Err(QpError::Settings("at least one of accel_weight, jerk_weight must be > 0".into()));
        }
        if self.max_iter == 0 {
            return Err(QpError::Settings("max_iter must be > 0".into()));
        }
        if self.time_limit.is_nan() || self.time_limit <= 0.0 {
            return Err(QpError::Settings("time_limit must be > 0".into()));
        }
        if !(self.feasibility_tolerance.is_finite() && self.feasibility_tolerance >= 0.0) {
            return Err(QpError::Settings("feasibility_tolerance must be finite and ≥ 0".into()));
        }
        Ok(())
    }
}

/// Builder of [`QpSettings`]; [`QpSettingsBuilder::build`] validates.
#[derive(Debug, Clone)]
pub struct QpSettingsBuilder {
    settings: QpSettings,
}

impl QpSettingsBuilder {
    pub fn accel_weight(mut self, w: f64) -> Self {
        self.settings.accel_weight = w;
        self
    }
    pub fn jerk_weight(mut self, w: f64) -> Self {
        self.settings.jerk_weight = w;
        self
    }
    pub fn max_iter(mut self, n: u32) -> Self {
        self.settings.max_iter = n;
        self
    }
    pub fn time_limit(mut self, seconds: f64) -> Self {
        self.settings.time_limit = seconds;
        self
    }
    pub fn feasibility_tolerance(mut self, mm: f64) -> Self {
        self.settings.feasibility_tolerance = mm;
        self
    }
    pub fn build(self) -> Result<QpSettings, QpError> {
        self.settings.validate()?;
        Ok(self.settings)
    }
}

/// Final status of an accepted solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum QpStatus {
    Solved,
    /// Reduced accuracy, accepted because the bounds hold within the tolerance.
    AlmostSolved,
}

/// An accepted QP solution.
#[derive(Debug, Clone, PartialEq)]
pub struct QpSolution {
    /// The knots, first and last unchanged, every knot within its bounds exactly.
    pub knots: Vec<Config>,
    pub status: QpStatus,
    /// Largest bound violation before clamping (metric mm).
    pub max_violation: f64,
    pub iterations: u32,
}

/// One variable of the QP: coordinate `coord` of knot `knot`.
#[derive(Debug, Clone, Copy)]
struct Variable {
    knot: usize,
    coord: usize,
}

/// The knot QP, assembled and ready to solve.
#[derive(Debug, Clone)]
pub struct KnotQp {
    knots: Vec<Config>,
    bounds: Vec<KnotBounds>,
    weights: Vec<f64>,
    variables: Vec<Variable>,
    p: CscMatrix<f64>,
    q: Vec<f64>,
    a: CscMatrix<f64>,
    b: Vec<f64>,
    settings: QpSettings,
}

impl KnotQp {
    /// Assembles the problem for `knots` (the initial, feasible values) within `bounds` (one per
    /// knot, e.g. from [`super::knot_bounds`]).
    pub fn new(
        space: &PlanningSpace,
        knots: &[Config],
        bounds: &[KnotBounds],
        settings: &QpSettings,
    ) -> Result<Self, QpError> {
        settings.validate()?;
        let n = knots.len();
        let dim = space.dim();
        if bounds.len() != n {
            return Err(QpError::Input(format!("{} knots but {} bounds", n, bounds.len())));
        }
        if knots.iter().any(|k| k.len() != dim) || bounds.iter().any(|b| b.lower.len() != dim || b.upper.len() != dim) {
            return Err(QpError::Input("a knot or bound has the wrong dimension".into()));
        }
        // Index of each (knot, coord) among the variables, or None when fixed.
        let mut index = vec![vec![None; dim]; n];
        let mut variables = Vec::new();
        for (k, (q, bnd)) in knots.iter().zip(bounds).enumerate() {
            for j in 0..dim {
                let fixed = k == 0 || k + 1 == n || bnd.upper[j] - bnd.lower[j] <= 1e-12 * (1.0 + q[j].abs());
                if !fixed {
                    index[k][j] = Some(variables.len());
                    variables.push(Variable { knot: k, coord: j });
                }
            }
        }
        let m = variables.len();
        // Scale the metric weights so the largest is 1: the objective is then O(mm²) whatever the
        // lever arms, which keeps clarabel's equilibration in a comfortable range.
        let w_ref = space.weights.iter().cloned().fold(0.0, f64::max).max(f64::MIN_POSITIVE);
        let weights: Vec<f64> = space.weights.iter().map(|w| w / w_ref).collect();
        let (mut pi, mut pj, mut pv) = (Vec::new(), Vec::new(), Vec::new());
        let mut q = vec![0.0; m];
        for (order, alpha) in [(2, settings.accel_weight), (3, settings.jerk_weight)] {
            if alpha == 0.0 {
                continue;
            }
            let rows = difference_rows(n, order);
            for (j, w) in weights.iter().enumerate() {
                let scale = alpha * w * w;
                for row in &rows {
                    // Row value = aᵀx + c; its square contributes 2·scale·a aᵀ to P and
                    // 2·scale·c·a to q.
                    let mut terms: Vec<(usize, f64)> = Vec::with_capacity(row.len());
                    let mut constant = 0.0;
                    for &(k, coef) in row {
                        match index[k][j] {
                            Some(v) => terms.push((v, coef)),
                            None => constant += coef * knots[k][j],
                        }
                    }
                    for &(v1, c1) in &terms {
                        q[v1] += 2.0 * scale * constant * c1;
                        for &(v2, c2) in &terms {
                            // Upper triangle only.
                            if v1 <= v2 {
                                pi.push(v1);
                                pj.push(v2);
                                pv.push(2.0 * scale * c1 * c2);
                            }
                        }
                    }
                }
            }
        }
        let p = CscMatrix::new_from_triplets(m, m, pi, pj, pv);
        // x ≤ upper and −x ≤ −lower, in clarabel's form s = b − A x ∈ R₊.
        let (mut ai, mut aj, mut av) =
            (Vec::with_capacity(2 * m), Vec::with_capacity(2 * m), Vec::with_capacity(2 * m));
        let mut b = vec![0.0; 2 * m];
        for (v, var) in variables.iter().enumerate() {
            ai.push(v);
            aj.push(v);
            av.push(1.0);
            b[v] = bounds[var.knot].upper[var.coord];
            ai.push(m + v);
            aj.push(v);
            av.push(-1.0);
            b[m + v] = -bounds[var.knot].lower[var.coord];
        }
        let a = CscMatrix::new_from_triplets(2 * m, m, ai, aj, av);
        Ok(Self {
            knots: knots.to_vec(),
            bounds: bounds.to_vec(),
            weights: space.weights.clone(),
            variables,
            p,
            q,
            a,
            b,
            settings: settings.clone(),
        })
    }

    /// Number of free scalar variables.
    pub fn variable_count(&self) -> usize {
        self.variables.len()
    }

    /// Solves the problem. The knots returned satisfy their bounds exactly (clamped after the
    /// tolerance check), and the first and last knot are the input's.
    pub fn solve(&self) -> Result<QpSolution, QpError> {
        if self.variables.is_empty() {
            return Ok(QpSolution {
                knots: self.knots.clone(),
                status: QpStatus::Solved,
                max_violation: 0.0,
                iterations: 0,
            });
        }
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .max_iter(self.settings.max_iter)
            .time_limit(self.settings.time_limit)
            .build()
            .map_err(|e| QpError::Settings(e.to_string()))?;
        let cones = [NonnegativeConeT(self.b.len())];
        let mut solver = DefaultSolver::new(&self.p, &self.q, &self.a, &self.b, &cones, settings)
            .map_err(|e| QpError::Setup(e.to_string()))?;
        solver.solve();
        let status = match solver.solution.status {
            SolverStatus::Solved => QpStatus::Solved,
            SolverStatus::AlmostSolved => QpStatus::AlmostSolved,
            other => return Err(QpError::Status(format!("{other:?}"))),
        };
        let x = &solver.solution.x;
        if x.len() != self.variables.len() || x.iter().any(|v| !v.is_finite()) {
            return Err(QpError::Status(format!("{status:?} with a non-finite or missing solution")));
        }
        let mut knots = self.knots.clone();
        let mut max_violation = 0.0f64;
        for (var, &value) in self.variables.iter().zip(x) {
            let bnd = &self.bounds[var.knot];
            let (lo, hi) = (bnd.lower[var.coord], bnd.upper[var.coord]);
            let violation = self.weights[var.coord] * (lo - value).max(value - hi).max(0.0);
            max_violation = max_violation.max(violation);
            knots[var.knot][var.coord] = value.clamp(lo, hi);
        }
        // The same check for both statuses: "solved" within clarabel's own tolerance can still be
        // outside a bound by more than we accept.
        if max_violation > self.settings.feasibility_tolerance {
            return Err(QpError::Infeasible {
                status: format!("{status:?}"),
                violation: max_violation,
                tolerance: self.settings.feasibility_tolerance,
            });
        }
        Ok(QpSolution { knots, status, max_violation, iterations: solver.solution.iterations })
    }
}
