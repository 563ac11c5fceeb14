//! Whether a planned procedure's remaining motions are still free against the world as it now
//! is (a re-posed head): the motion between every two consecutive rows from the row at or
//! before `at` until `until`, each proven by the certified motion check exactly as the
//! validator proves it (the rows' straight lines in angles and stage), with the rules of the
//! phase the plan gives the motion (never the schedule's phase names) and the head's solids
//! grown by `widening` (mm; [`AllowedContacts::grown`]): every pair with the head keeps the
//! margin plus the widening, the room's and the tray's keep the margin, allowed contacts keep
//! their allowance. The first motion not proven ends the certification at its start.

use std::collections::BTreeMap;

use planner::collision::{
    pair_names, AllowedContacts, CollisionError, FailureReason, MotionChain, MotionOptions, SceneCollision, State,
};
use planner::geometry::Rig;
use thiserror::Error;

use crate::schedule::Schedule;
use crate::sequencer::{Phase, Procedure};
use crate::steps::Holding;

/// How far the plan is still proven.
#[derive(Debug, Clone, PartialEq)]
pub struct Certified {
    /// The row the check starts from: the last at or before `at` (s).
    pub from: f64,
    /// Up to when the plan is proven (s): the horizon (or the schedule's end) when every motion
    /// up to it is, else the start of the first motion that is not.
    pub certified_until: f64,
    /// The time asked for, within the schedule (s).
    pub horizon: f64,
    /// Smallest clearance over the states checked (mm; +∞ when nothing moves).
    pub min_clearance: f64,
    /// Motions checked.
    pub motions: usize,
    /// The first motion not proven, when there is one.
    pub failure: Option<CertifyFailure>,
}

impl Certified {
    /// Whether the plan is proven up to the horizon.
    pub fn holds(&self) -> bool {
        self.failure.is_none()
    }
}

/// The first motion the check could not prove.
#[derive(Debug, Clone, PartialEq)]
pub struct CertifyFailure {
    /// Its start and end rows (s).
    pub t0: f64,
    pub t1: f64,
    /// Why: a collision, the (widened) margin, an allowance, or not provable.
    pub reason: FailureReason,
    /// The pair at the failing state, when there is one (part, other).
    pub pair: Option<[String; 2]>,
}

/// Why the check could not be made.
#[derive(Debug, Error)]
pub enum CertifyError {
    #[error("time {at} s is outside the schedule (0 to {end} s)")]
    OutsideSchedule { at: f64, end: f64 },
    #[error("the widening of the margin must be a finite distance of at least 0 mm, got {0}")]
    BadWidening(f64),
    #[error("the horizon {until} s is before the start {at} s")]
    BadHorizon { at: f64, until: f64 },
    /// A row of the plan the collision model refuses (the plan's own rows: a broken invariant).
    #[error("the row at {t} s: {source}")]
    Row {
        t: f64,
        #[source]
        source: CollisionError,
    },
    /// The widened tables could not be made (a negative margin, say).
    #[error("widening the allowed contacts: {0}")]
    Table(#[source] CollisionError),
    /// A motion whose phase the plan does not know (a broken invariant).
    #[error("the plan has no rules for the motion ending at {t} s")]
    NoRules { t: f64 },
}

/// Checks `procedure`'s schedule from `at` to `until` (both s, within the schedule; `until` is
/// clamped to its end) against `collision` (the world as it now is) with the head's solids
/// grown by `widening` mm; see the module documentation.
pub fn certify_remainder(
    collision: &SceneCollision,
    procedure: &Procedure,
    at: f64,
    until: f64,
    widening: f64,
) -> Result<Certified, CertifyError> {
    certify_schedule(collision, &procedure.schedule, &|t| procedure.phase_at(t), &procedure.phases, at, until, widening)
}

/// As [`certify_remainder`] for any schedule whose motion ending at the row of time `t` has
/// the phase `phase_of(t)`, with the rules (what is held, the contacts allowed) of `rules`: an
/// abort's retreat with its procedure's [`Procedure::continuation_rules`], say.
pub fn certify_schedule(
    collision: &SceneCollision,
    schedule: &Schedule,
    phase_of: &dyn Fn(f64) -> Option<Phase>,
    rules: &BTreeMap<Phase, (Holding, AllowedContacts)>,
    at: f64,
    until: f64,
    widening: f64,
) -> Result<Certified, CertifyError> {
    let rows = &schedule.rows;
    let end = schedule.duration();
    if rows.is_empty() || !(at.is_finite() && (0.0..=end + 1e-9).contains(&at)) {
        return Err(CertifyError::OutsideSchedule { at, end });
    }
    if !(widening.is_finite() && widening >= 0.0) {
        return Err(CertifyError::BadWidening(widening));
    }
    if until.is_nan() || until < at {
        return Err(CertifyError::BadHorizon { at, until });
    }
    let horizon = until.min(end);
    // The row at or before `at` (rows are ticks: `at` between two starts at the earlier).
    let first = rows.partition_point(|r| r.t <= at + 1e-9).saturating_sub(1);
    let model = &collision.model;
    let state = |k: usize| -> Result<State, CertifyError> {
        let r = &rows[k];
        model.state(&r.angles, r.stage.unwrap_or(0.0)).map_err(|source| CertifyError::Row { t: r.t, source })
    };
    // The widened table of each phase met, made once per call when first needed.
    let mut widened: BTreeMap<Phase, (Holding, AllowedContacts)> = BTreeMap::new();
    let mut out = Certified {
        from: rows[first].t,
        certified_until: rows[first].t,
        horizon,
        min_clearance: f64::INFINITY,
        motions: 0,
        failure: None,
    };
    // One chain per run of motions of the same phase: a motion starting where the last ended
    // reuses that state's clearance (the same proof, see `MotionChain`).
    let mut chain: Option<(Phase, MotionChain<'_>)> = None;
    let mut k = first;
    let mut from = state(k)?;
    while k + 1 < rows.len() && rows[k].t < horizon - 1e-9 {
        // The motion k → k+1 is the phase of the row it ends at.
        let t1 = rows[k + 1].t;
        let phase = phase_of(t1).ok_or(CertifyError::NoRules { t: t1 })?;
        if chain.as_ref().is_none_or(|(p, _)| *p != phase) {
            if let std::collections::btree_map::Entry::Vacant(slot) = widened.entry(phase) {
                let (holding, allowed) = rules.get(&phase).ok_or(CertifyError::NoRules { t: t1 })?;
                let table =
                    AllowedContacts::new(model.world(), model.dof(), allowed.margin(), allowed.entries().to_vec())
                        .and_then(|t| t.grown(model.world(), Rig::Head, widening))
                        .map_err(CertifyError::Table)?;
                slot.insert((*holding, table));
            }
            let (holding, table) = widened.get(&phase).ok_or(CertifyError::NoRules { t: t1 })?;
            chain = Some((phase, MotionChain::new(model, holding.part(collision), table, MotionOptions::default())));
        }
        let Some((_, c)) = chain.as_mut() else { return Err(CertifyError::NoRules { t: t1 }) };
        let to = state(k + 1)?;
        let check = c.check(&from, &to);
        out.motions += 1;
        out.min_clearance = out.min_clearance.min(check.min_clearance);
        if let Some(f) = check.failure {
            out.failure =
                Some(CertifyFailure { t0: rows[k].t, t1, reason: f.reason, pair: f.pair.as_ref().map(pair_names) });
            return Ok(out);
        }
        out.certified_until = t1;
        from = to;
        k += 1;
    }
    Ok(out)
}
