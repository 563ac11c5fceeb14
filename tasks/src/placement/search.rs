//! The search: each candidate in turn on the one [`Planner`] (re-posed, never rebuilt): the
//! refusal check (a riding solid within the margin of the room or the patient), then the full
//! plan; the first that plans and certifies wins. A broken invariant of the sequencer
//! ([`SequenceError::Internal`]) during a candidate's plan is not a property of that candidate:
//! the search ends with it ([`PlacementError::Internal`]).

use planner::collision::RidingContact;
use planner::scene::Placement;
use thiserror::Error;

use super::aim::{candidates, Candidate};
use crate::planner::{Planner, PlannerError};
use crate::sequencer::{step_clearances, Procedure, SequenceError, SequenceOptions, StepClearance};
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
    /// Per step of the plan, its smallest clearance over the timed samples (the dry run's
    /// `min_clearance` and `closest`), measured once here for whoever needs it.
    pub clearances: Vec<StepClearance>,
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
    /// Planning a candidate broke an invariant of the sequencer (the failure kind `internal`):
    /// not a property of that placement, so no other candidate is tried.
    #[error("placing the platform: planning at {}: {source}", candidate.origin)]
    Internal {
        candidate: Box<Candidate>,
        #[source]
        source: SequenceError,
    },
}

impl PlacementError {
    pub fn failure_kind(&self) -> FailureKind {
        match self {
            PlacementError::NoPlacement { .. } => FailureKind::NoPlacement,
            PlacementError::Planner(_) | PlacementError::Internal { .. } => FailureKind::Internal,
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
                let clearances = step_clearances(planner.scene(), planner.collision(), &procedure.steps);
                let in_mouth_clearance = procedure
                    .steps
                    .iter()
                    .zip(&clearances)
                    .filter(|(m, _)| IN_MOUTH.contains(&m.plan.step.kind().name()))
                    .filter_map(|(_, c)| c.min)
                    .reduce(f64::min);
                let placement = candidate.placement;
                tried.push(Tried { candidate: candidate.clone(), outcome: Outcome::Planned });
                return Ok(Placed {
                    placement,
                    weighted_travel: placement.weighted_travel(),
                    chosen: candidate,
                    procedure,
                    in_mouth_clearance,
                    clearances,
                    tried,
                });
            }
            Err(f) => match f.error {
                SequenceError::Step { index, kind, failure, reason } => {
                    let outcome = Outcome::Failed { index, step: kind.to_string(), kind: failure, reason };
                    tried.push(Tried { candidate, outcome });
                }
                internal @ SequenceError::Internal(_) => {
                    if let Some(p) = start {
                        planner.set_placement(&p)?;
                    }
                    return Err(PlacementError::Internal { candidate: Box::new(candidate), source: internal });
                }
            },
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
