//! Certified clearance along the whole schedule: the motion between every two consecutive rows
//! (straight in angles and stage, as the controller interpolates) goes to the collision model's
//! certified check, with the margin of the scene and the allowed contacts of the row's step.
//!
//! The motion from row k to row k+1 belongs to row k+1's step (a row names the motion that ends
//! at it); rows without a step name touch nothing. Consecutive failing motions of the same kind
//! and pair are merged into one violation spanning them.

use planner::collision::{pair_names, AllowedContacts, FailureReason, MotionFailure, SceneCollision, State};

use super::report::{MinClearance, Violation, ViolationKind};
use super::{ValidateError, ValidateOptions};
use crate::schedule::Schedule;
use crate::sequencer::Phase;
use crate::steps::Holding;

/// What the clearance pass found besides violations.
pub(crate) struct ClearanceStats {
    pub motions: usize,
    pub checks: usize,
    pub min: Option<MinClearance>,
}

/// The smallest certified clearance of the motion ending at row `row` (mm) and the margin its
/// step's table asks (mm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClearanceSample {
    pub row: usize,
    pub mm: f64,
    pub margin: f64,
}

/// The allowed contacts and attachment of one step, asked of the hooks once per run of rows.
struct StepRules {
    step: Option<Phase>,
    allowed: AllowedContacts,
    holding: Holding,
}

/// The model state of every row; `None` (and an unchecked violation) for rows outside the
/// limits, which were reported already, or that the model refuses.
pub(crate) fn row_states(
    collision: &SceneCollision,
    schedule: &Schedule,
    row_ok: &[bool],
    out: &mut Vec<Violation>,
) -> Vec<Option<State>> {
    let model = &collision.model;
    schedule
        .rows
        .iter()
        .zip(row_ok)
        .map(|(r, &ok)| {
            let state = ok.then(|| model.state(&r.angles, r.stage.unwrap_or(0.0)));
            match state {
                Some(Ok(s)) => Some(s),
                Some(Err(e)) => {
                    out.push(unchecked(r.t, format!("the model refuses the row: {e}")));
                    None
                }
                None => {
                    out.push(unchecked(r.t, "the row is outside the angle or stage limits".into()));
                    None
                }
            }
        })
        .collect()
}

/// Checks every motion between consecutive rows; `trace`, when given, gets each checked
/// motion's smallest clearance and margin ([`super::trace`]).
pub(crate) fn check_clearance(
    collision: &SceneCollision,
    schedule: &Schedule,
    states: &[Option<State>],
    options: &ValidateOptions,
    out: &mut Vec<Violation>,
    mut trace: Option<&mut Vec<ClearanceSample>>,
) -> Result<ClearanceStats, ValidateError> {
    let model = &collision.model;
    let mut stats = ClearanceStats { motions: 0, checks: 0, min: None };
    let mut rules: Option<StepRules> = None;
    let mut open: Option<Violation> = None;
    for k in 0..schedule.rows.len().saturating_sub(1) {
        let (Some(from), Some(to)) = (&states[k], &states[k + 1]) else {
            flush(&mut open, out);
            continue;
        };
        let step = schedule.rows[k + 1].step.filter(|_| schedule.has_step);
        if rules.as_ref().is_none_or(|r| r.step != step) {
            rules = Some(step_rules(collision, step, options)?);
        }
        let Some(r) = rules.as_ref() else { continue };
        let check = model.check_motion(from, to, r.holding.part(collision), &r.allowed, &options.motion);
        stats.motions += 1;
        stats.checks += check.checks;
        if let Some(trace) = trace.as_deref_mut() {
            trace.push(ClearanceSample { row: k + 1, mm: check.min_clearance, margin: r.allowed.margin() });
        }
        let (t0, t1) = (schedule.rows[k].t, schedule.rows[k + 1].t);
        if stats.min.as_ref().is_none_or(|m| check.min_clearance < m.mm) {
            stats.min = Some(MinClearance { mm: check.min_clearance, t: t0, t_end: t1, pair: None });
        }
        match &check.failure {
            None => flush(&mut open, out),
            Some(f) => {
                let v = failure_violation(f, t0, t1, r.allowed.margin());
                let same = open.as_ref().is_some_and(|o| o.kind == v.kind && o.pair == v.pair && o.t_end == Some(t0));
                if same {
                    if let Some(o) = open.as_mut() {
                        o.t_end = Some(t1);
                        // Keep the worst value of the merged run.
                        o.value = match (o.value, v.value) {
                            (Some(a), Some(b)) => Some(a.min(b)),
                            (a, b) => a.or(b),
                        };
                    }
                } else {
                    flush(&mut open, out);
                    open = Some(v);
                }
            }
        }
    }
    flush(&mut open, out);
    // The closest pair at the nearer end of the tightest motion, for the summary.
    if let Some(m) = stats.min.as_mut() {
        let k = schedule.rows.iter().position(|r| r.t == m.t);
        if let Some(k) = k {
            let step = schedule.rows[k + 1].step.filter(|_| schedule.has_step);
            let r = step_rules(collision, step, options)?;
            let held = r.holding.part(collision);
            let ends = [&states[k], &states[k + 1]];
            let nearest = ends
                .into_iter()
                .flatten()
                .map(|s| model.clearance(s, held, &r.allowed))
                .min_by(|a, b| a.distance.total_cmp(&b.distance));
            m.pair = nearest.and_then(|c| c.closest.as_ref().map(pair_names));
        }
    }
    Ok(stats)
}

fn unchecked(t: f64, what: String) -> Violation {
    Violation {
        rows: None,
        t,
        t_end: None,
        kind: ViolationKind::ClearanceUnchecked,
        what,
        value: None,
        limit: None,
        pair: None,
    }
}

fn flush(open: &mut Option<Violation>, out: &mut Vec<Violation>) {
    if let Some(v) = open.take() {
        out.push(v);
    }
}

fn step_rules(
    collision: &SceneCollision,
    step: Option<Phase>,
    options: &ValidateOptions,
) -> Result<StepRules, ValidateError> {
    let allowed = match (step, options.allowed_by_step) {
        (Some(s), Some(hook)) => {
            let table = hook(s);
            // A table resolved against another world would index the wrong groups.
            if !table.belongs_to(collision.model.world()) {
                return Err(ValidateError::ForeignAllowedContacts { step: s });
            }
            table
        }
        _ => collision.touch_nothing.clone(),
    };
    Ok(StepRules { step, allowed, holding: holding_of(step, options) })
}

/// What the tool holds during `step` (rows without one: the `attached` flag).
pub(crate) fn holding_of(step: Option<Phase>, options: &ValidateOptions) -> Holding {
    match (step, options.attached_by_step) {
        (Some(s), Some(hook)) => hook(s),
        _ if options.attached => Holding::Swab,
        _ => Holding::Nothing,
    }
}

/// The violation of a failed motion between rows at `t0` and `t1`, timed at the failing state.
/// That state lies between two ticks: its time is given to the whole nanosecond (the MCAP log's
/// resolution), so that it too prints as an exact decimal.
fn failure_violation(f: &MotionFailure, t0: f64, t1: f64, margin: f64) -> Violation {
    let t = ((t0 + f.t * (t1 - t0)) * 1e9).round() / 1e9;
    let pair = f.pair.as_ref().map(pair_names);
    let what = pair.as_ref().map_or_else(|| "motion".to_string(), |[a, b]| format!("{a} / {b}"));
    let (kind, value, limit) = match f.reason {
        FailureReason::Collision => (ViolationKind::Collision, f.clearance.as_ref().map(|c| c.distance), Some(margin)),
        FailureReason::Margin => (ViolationKind::Margin, f.clearance.as_ref().map(|c| c.distance), Some(margin)),
        FailureReason::Allowance => {
            (ViolationKind::Allowance, f.clearance.as_ref().map(|c| c.allowed_slack), Some(0.0))
        }
        FailureReason::Unproven => (ViolationKind::UnprovenClearance, None, Some(margin)),
    };
    Violation { rows: None, t, t_end: Some(t1), kind, what, value, limit, pair }
}
