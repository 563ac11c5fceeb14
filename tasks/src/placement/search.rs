//! The search: each candidate in turn on the one [`Planner`] (re-posed, never rebuilt): the
//! refusal check (a riding solid within the margin of the room or the patient), then the full
//! plan; the first that plans and certifies wins.

use planner::collision::RidingContact;
use planner::scene::Placement;
use thiserror::Error;

use super::aim::{candidates, Candidate};
use crate::planner::{Planner, PlannerError};
use crate::sequencer::{step_reports, Procedure, SequenceError, SequenceOptions};
use crate::steps::FailureKind;

/// What became of one candidate.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// A riding solid meets (or comes within the margin of) a room or patient solid.
    Refused(RidingContact),
    /// The task failed at step `index` (1-based; 0 for the start).
    Failed { index: usize, step: String, kind: FailureKind, reason: String },
    /// The whole task planned and certified.
    Planned,
}

impl Outcome {
    /// How far the task got: 0 refused, then the failed step's index + 1, the most for planned.
    fn progress(&self) -> usize {
        match self {
            Outcome::Refused(_) => 0,
            Outcome::Failed { index, .. } => index + 1,
            Outcome::Planned => usize::MAX,
        }
    }

    /// One line: `refused: ...`, `failed at step 2 (insert, unreachable): ...`, `planned`.
    pub fn describe(&self) -> String {
        match self {
            Outcome::Refused(c) => format!(
                "refused: `{}` ({}) within the margin of `{}` ({}): {:.2} mm",
                c.riding.0, c.riding.1, c.other.0, c.other.1, c.distance
            ),
            Outcome::Failed { index, step, kind, reason } => {
                format!("failed at step {index} ({step}, {kind}): {reason}")
            }
            Outcome::Planned => "planned".into(),
        }
    }
}

/// A candidate and what became of it.
#[derive(Debug, Clone, PartialEq)]
pub struct Tried {
    pub candidate: Candidate,
    pub outcome: Outcome,
}

/// The placement found: the planner is left at it.
#[derive(Debug, Clone)]
pub struct Placed {
    pub placement: Placement,
    pub weighted_travel: f64,
    /// The winning candidate (its range limits: what limited the search).
    pub chosen: Candidate,
    /// The plan at the placement.
    pub procedure: Procedure,
    /// The smallest clearance over the steps inside the mouth (insert, sample, retract; mm).
    pub in_mouth_clearance: Option<f64>,
    /// Every candidate tried, in order, the winner last.
    pub tried: Vec<Tried>,
}

/// Why no placement was found.
#[derive(Debug, Error)]
pub enum PlacementError {
    /// Every candidate was refused or failed; `best` (an index of `tried`) got furthest (then
    /// least weighted travel).
    #[error("no placement of the platform plans the task ({} candidates tried); the best, {}, {}", tried.len(), tried[*best].candidate.origin, tried[*best].outcome.describe())]
    NoPlacement { tried: Vec<Tried>, best: usize },
    /// A candidate could not be applied (outside its ranges, not finite).
    #[error("placing the platform: {0}")]
    Planner(#[from] PlannerError),
}

impl PlacementError {
    pub fn failure_kind(&self) -> FailureKind {
        match self {
            PlacementError::NoPlacement { .. } => FailureKind::NoPlacement,
            PlacementError::Planner(_) => FailureKind::Internal,
        }
    }
}

/// The steps whose clearance is the in-mouth clearance.
const IN_MOUTH: [&str; 3] = ["insert", "sample", "retract"];

/// Searches the scene's placements (see the module documentation): the candidates of
/// [`candidates`] in order, each applied with [`Planner::set_placement`], refused when
/// [`Planner::placement_contact`] finds a pair, else planned with `options`; the first that
/// plans wins and the planner is left there. Without a winner the planner is put back where it
/// was.
pub fn place(planner: &mut Planner, options: &SequenceOptions) -> Result<Placed, PlacementError> {
    let start = planner.placement().copied();
    let list = candidates(planner.layout());
    let mut tried: Vec<Tried> = Vec::with_capacity(list.len());
    for candidate in list {
        planner.set_placement(&candidate.placement)?;
        if let Some(contact) = planner.placement_contact()? {
            tried.push(Tried { candidate, outcome: Outcome::Refused(contact) });
            continue;
        }
        match planner.plan(options) {
            Ok(procedure) => {
                let reports = step_reports(planner.scene(), planner.collision(), &procedure.steps, &[], None);
                let in_mouth_clearance = reports
                    .iter()
                    .filter(|r| IN_MOUTH.contains(&r.step.as_str()))
                    .filter_map(|r| r.min_clearance)
                    .reduce(f64::min);
                let placement = candidate.placement;
                tried.push(Tried { candidate: candidate.clone(), outcome: Outcome::Planned });
                return Ok(Placed {
                    placement,
                    weighted_travel: placement.weighted_travel(),
                    chosen: candidate,
                    procedure,
                    in_mouth_clearance,
                    tried,
                });
            }
            Err(f) => {
                let outcome = match &f.error {
                    SequenceError::Step { index, kind, failure, reason } => Outcome::Failed {
                        index: *index,
                        step: (*kind).to_string(),
                        kind: *failure,
                        reason: reason.clone(),
                    },
                    SequenceError::Internal(m) => Outcome::Failed {
                        index: 0,
                        step: "start".into(),
                        kind: FailureKind::Internal,
                        reason: m.to_string(),
                    },
                };
                tried.push(Tried { candidate, outcome });
            }
        }
    }
    if let Some(p) = start {
        planner.set_placement(&p)?;
    }
    let best = (0..tried.len())
        .max_by(|&a, &b| {
            let (ta, tb) = (&tried[a], &tried[b]);
            ta.outcome.progress().cmp(&tb.outcome.progress()).then(
                // Less travel is better; the earlier candidate on a tie.
                tb.candidate
                    .placement
                    .weighted_travel()
                    .total_cmp(&ta.candidate.placement.weighted_travel())
                    .then(b.cmp(&a)),
            )
        })
        .unwrap_or(0);
    if tried.is_empty() {
        return Err(PlacementError::Planner(PlannerError::Collision(
            planner::collision::CollisionError::BadParameter("no candidate placement".into()),
        )));
    }
    Err(PlacementError::NoPlacement { tried, best })
}
