//! The certified motion check: is the straight-line motion between two states free?
//!
//! **Claim.** A state `q` whose clearance over the pairs that must keep the margin is `c`
//! (computed on the envelope, which contains the body) certifies every state `q'` with
//! `D(q, q') ≤ c − m` ([`DisplacementBound`]): no body point moves farther than `D`, so the
//! real body at `q'` is still at least `m` from every obstacle. Self pairs certify
//! `relative(q, q') ≤ c_self − m`, and an allowed pair with slack `s = allowance + d` certifies
//! `D ≤ s` (a penetration deepens by at most the displacement). In the motion parameter
//! `t ∈ [0, 1]` the state at `t` covers `[t − ρ, t + ρ]` with
//! `ρ = min((c_obs − m)/D₁, (c_self − m)/R₁, s/A₁)`, `D₁`/`R₁` being the bounds over the whole
//! motion and `A₁` the bound of the allowed pairs' parts: [`DisplacementBound::rigid_between`]
//! when those are all the tool's or the swab's (they move with the tip), else `D₁`.
//!
//! **Algorithm.** Check both ends; keep a stack of uncovered gaps (initially what the ends
//! leave); take the leftmost gap, check its midpoint, and replace the gap by what that state's
//! cover leaves on either side. The motion is free when no gap is left; it fails at the first
//! checked state whose clearance is below the margin (or that collides, or exceeds an
//! allowance). There is no fixed interpolation step: a state far from everything covers a long
//! stretch, a state near an obstacle a short one. The required clearance for "free" is the
//! margin, so every state of a free motion keeps the margin for the real body (the envelope's
//! excess and f32 rounding are inside the margin, see [`super`]). A motion that grazes the
//! margin needs ever more checks; past `max_checks` it is reported as not proven free.
//!
//! [`MotionChain`] checks consecutive motions sharing their ends, each state's clearance
//! computed once.

use super::allowed::AllowedContacts;
use super::displacement::DisplacementBound;
use super::model::{Clearance, CollisionModel, Pair, State};
use super::parts::PartId;
use super::swab::Swab;

/// Options of [`CollisionModel::check_motion`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionOptions {
    /// Give up (not free, [`FailureReason::Unproven`]) after this many state checks.
    pub max_checks: usize,
}

impl Default for MotionOptions {
    fn default() -> Self {
        Self { max_checks: 100_000 }
    }
}

/// Why a motion is not free.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FailureReason {
    /// A pair not in the table has signed distance ≤ 0.
    Collision,
    /// An allowed pair penetrates beyond its allowance.
    Allowance,
    /// No collision, but a pair is closer than the margin.
    Margin,
    /// The check budget ran out before every stretch was covered.
    Unproven,
}

/// The failing state of a motion.
#[derive(Debug, Clone, PartialEq)]
pub struct MotionFailure {
    /// Motion parameter of the state (0 = start, 1 = end). For `Unproven` (the budget ran out
    /// with gaps left, no one state to blame) the tightest state checked: what kept the
    /// cover radii small.
    pub t: f64,
    pub state: State,
    pub reason: FailureReason,
    /// The offending pair (for `Unproven`, the tightest state's closest pair).
    pub pair: Option<Pair>,
    /// The state's clearance.
    pub clearance: Option<Clearance>,
}

/// Result of [`CollisionModel::check_motion`].
#[derive(Debug, Clone, PartialEq)]
pub struct MotionCheck {
    /// Proven free: every state keeps the margin and no allowance is exceeded.
    pub free: bool,
    /// Smallest clearance ([`Clearance::distance`]) over the checked states (mm).
    pub min_clearance: f64,
    /// Number of states checked.
    pub checks: usize,
    pub failure: Option<MotionFailure>,
}

impl CollisionModel {
    /// Checks the straight-line motion from `from` to `to` (angles and stage interpolated
    /// linearly) with the swab `attached` and the step's `allowed` contacts; see the module
    /// documentation for the proof and the algorithm.
    pub fn check_motion(
        &self,
        from: &State,
        to: &State,
        attached: Option<&Swab>,
        allowed: &AllowedContacts,
        options: &MotionOptions,
    ) -> MotionCheck {
        MotionChain::new(self, attached, allowed, *options).check(from, to)
    }
}

/// Consecutive motions that share their ends (a guided segment's states, a trajectory's
/// samples), checked in order with one held part and one table of allowed contacts: a motion
/// that starts at the very state the previous one ended at (bit for bit) takes that state's
/// clearance from the previous check instead of computing it again. Every motion is proven
/// exactly as [`CollisionModel::check_motion`] proves it alone: the same states checked with
/// the same clearances, the same cover radii, the same `checks` and failure; only the second
/// computation of the shared state's clearance (a pure function of the state, the held part and
/// the table) is saved.
#[derive(Debug)]
pub struct MotionChain<'a> {
    model: &'a CollisionModel,
    attached: Option<&'a Swab>,
    allowed: &'a AllowedContacts,
    options: MotionOptions,
    bound: DisplacementBound,
    /// Whether every allowed contact is of the tool or the swab (parts rigid with the tip).
    rigid_allowed: bool,
    /// The last motion's end and its clearance.
    end: Option<(State, Clearance)>,
}

/// Bit-for-bit equality (`==` would take −0 for +0).
fn same_state(a: &State, b: &State) -> bool {
    a.stage().to_bits() == b.stage().to_bits()
        && a.angles().len() == b.angles().len()
        && a.angles().iter().zip(b.angles()).all(|(x, y)| x.to_bits() == y.to_bits())
}

impl<'a> MotionChain<'a> {
    pub fn new(
        model: &'a CollisionModel,
        attached: Option<&'a Swab>,
        allowed: &'a AllowedContacts,
        options: MotionOptions,
    ) -> Self {
        let rigid_allowed =
            allowed.entries().iter().all(|e| matches!(e.part, PartId::Tool | PartId::SwabShaft | PartId::SwabTip));
        let bound = DisplacementBound::new(model, attached);
        Self { model, attached, allowed, options, bound, rigid_allowed, end: None }
    }

    /// Checks the straight-line motion from `from` to `to` (see [`CollisionModel::check_motion`]).
    pub fn check(&mut self, from: &State, to: &State) -> MotionCheck {
        let (model, attached, allowed) = (self.model, self.attached, self.allowed);
        let (d1, r1) = (self.bound.between(from, to), self.bound.relative(from, to));
        // Only the allowed pairs' parts move their slack: the tool's and the swab's bound when
        // those are all the table allows (the strokes: the swab's tip on the tissue), computed
        // once a state's slack would bind with the lever arms' bound (it is at most that one,
        // so where the slack does not bind with it, it does not with the tighter one either).
        let rigid = std::cell::OnceCell::new();
        let d_allowed =
            || *rigid.get_or_init(|| if self.rigid_allowed { self.bound.rigid_between(model, from, to) } else { d1 });
        let m = allowed.margin();
        let per = |slack: f64, over: f64| if over > 0.0 { slack / over } else { f64::INFINITY };
        let mut out = MotionCheck { free: false, min_clearance: f64::INFINITY, checks: 0, failure: None };
        // Judges the state at t with its clearance: its cover radius in t, or the failure.
        let judge = |t: f64, state: &State, c: &Clearance, out: &mut MotionCheck| -> Result<f64, Box<MotionFailure>> {
            out.checks += 1;
            out.min_clearance = out.min_clearance.min(c.distance);
            if !c.margin_ok {
                let (reason, pair) = if c.allowed_slack < 0.0 {
                    (FailureReason::Allowance, c.allowed_closest.clone())
                } else if c.distance <= 0.0 {
                    (FailureReason::Collision, c.closest.clone())
                } else {
                    (FailureReason::Margin, c.closest.clone())
                };
                return Err(Box::new(MotionFailure {
                    t,
                    state: state.clone(),
                    reason,
                    pair,
                    clearance: Some(c.clone()),
                }));
            }
            let cover = per(c.obstacle_distance - m, d1).min(per(c.self_distance - m, r1));
            if per(c.allowed_slack, d1) >= cover {
                return Ok(cover);
            }
            Ok(cover.min(per(c.allowed_slack, d_allowed())))
        };
        let start = match self.end.take() {
            Some((s, c)) if same_state(&s, from) => c,
            _ => model.clearance(from, attached, allowed),
        };
        let mut run = |out: &mut MotionCheck| -> Result<(), Box<MotionFailure>> {
            // The ends are the states themselves.
            let r0 = judge(0.0, from, &start, out)?;
            let end = model.clearance(to, attached, allowed);
            let r1 = judge(1.0, to, &end, out)?;
            // The tightest state checked, for an `Unproven` failure's report.
            let mut tightest = if end.distance < start.distance { (1.0, end.clone()) } else { (0.0, start.clone()) };
            self.end = Some((to.clone(), end));
            let mut gaps = vec![(r0, 1.0 - r1)];
            while let Some((lo, hi)) = gaps.pop() {
                if lo >= hi {
                    continue;
                }
                let mid = 0.5 * (lo + hi);
                if out.checks >= self.options.max_checks {
                    let (t, c) = tightest;
                    return Err(Box::new(MotionFailure {
                        t,
                        state: State::lerp(from, to, t),
                        reason: FailureReason::Unproven,
                        pair: c.closest.clone(),
                        clearance: Some(c),
                    }));
                }
                let state = State::lerp(from, to, mid);
                let c = model.clearance(&state, attached, allowed);
                let r = judge(mid, &state, &c, out)?;
                if c.distance < tightest.1.distance {
                    tightest = (mid, c);
                }
                // Right first onto the stack, so the leftmost gap is taken next.
                gaps.push((mid + r, hi));
                gaps.push((lo, mid - r));
            }
            Ok(())
        };
        match run(&mut out) {
            Ok(()) => out.free = true,
            Err(f) => out.failure = Some(*f),
        }
        out
    }
}
