//! The phase of a timed motion: the `step` column of a schedule row.
//!
//! A phase is the step's kind, qualified where the held object is not the step's own, so that the
//! validator's per-phase rules see one attachment per name; what is held comes from the plan
//! (`Piece::holding`), never from the name. Written and read as exactly these strings:
//! the step kinds (`grasp`, `insert`, ..., `dwell`), `grasp_lift`, `<kind>_handle`, `retreat`,
//! `retreat_park`, and `start` (the single row of a procedure without any motion).

use std::fmt;
use std::str::FromStr;

use thiserror::Error;

use planner::scene::task::{StepKind, KINDS};

use crate::steps::Holding;

/// The suffix of a phase while only the handle part is held.
const HANDLE_SUFFIX: &str = "_handle";

/// What a schedule row is doing (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Phase {
    /// A step's motions (free motion to its entry, guided segments) with its own attachment.
    Step(StepKind),
    /// The grasp's lift out of the holder, the swab gripped.
    GraspLift,
    /// A step's motions while only the handle part left after the break is held.
    Handle(StepKind),
    /// An abort's guided legs.
    Retreat,
    /// An abort's free motion to park.
    RetreatPark,
    /// The single row of a procedure that does not move at all.
    Start,
}

impl Phase {
    /// The phase of a motion of a `kind` step with `holding` attached.
    pub fn of(kind: StepKind, holding: Holding) -> Self {
        match (kind, holding) {
            (StepKind::Grasp, Holding::Swab) => Phase::GraspLift,
            (k, Holding::Handle) => Phase::Handle(k),
            (k, _) => Phase::Step(k),
        }
    }

    /// The step kind the phase belongs to (`None` for an abort's legs and `start`).
    pub fn kind(self) -> Option<StepKind> {
        match self {
            Phase::Step(k) | Phase::Handle(k) => Some(k),
            Phase::GraspLift => Some(StepKind::Grasp),
            Phase::Retreat | Phase::RetreatPark | Phase::Start => None,
        }
    }
}

impl fmt::Display for Phase {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Phase::Step(k) => f.write_str(k.name()),
            Phase::GraspLift => f.write_str("grasp_lift"),
            Phase::Handle(k) => write!(f, "{}{HANDLE_SUFFIX}", k.name()),
            Phase::Retreat => f.write_str("retreat"),
            Phase::RetreatPark => f.write_str("retreat_park"),
            Phase::Start => f.write_str("start"),
        }
    }
}

/// A name that is not a phase.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error(
    "unknown phase `{name}`; expected a step kind ({}), grasp_lift, <kind>_handle, retreat, retreat_park or start",
    KINDS.join(", "),
    name = .0
)]
pub struct UnknownPhase(pub String);

impl FromStr for Phase {
    type Err = UnknownPhase;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let unknown = || UnknownPhase(s.to_string());
        match s {
            "grasp_lift" => Ok(Phase::GraspLift),
            "retreat" => Ok(Phase::Retreat),
            "retreat_park" => Ok(Phase::RetreatPark),
            "start" => Ok(Phase::Start),
            _ => match s.strip_suffix(HANDLE_SUFFIX) {
                Some(k) => StepKind::parse(k).map(Phase::Handle).ok_or_else(unknown),
                None => StepKind::parse(s).map(Phase::Step).ok_or_else(unknown),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_phase_prints_and_reads_back() {
        let mut all = vec![Phase::GraspLift, Phase::Retreat, Phase::RetreatPark, Phase::Start];
        for k in StepKind::ALL {
            all.push(Phase::Step(k));
            all.push(Phase::Handle(k));
        }
        for p in all {
            assert_eq!(p.to_string().parse::<Phase>(), Ok(p));
        }
        // The strings the schedules have always carried.
        assert_eq!(Phase::of(StepKind::Grasp, Holding::Swab).to_string(), "grasp_lift");
        assert_eq!(Phase::of(StepKind::Release, Holding::Handle).to_string(), "release_handle");
        assert_eq!(Phase::of(StepKind::Sample, Holding::Swab).to_string(), "sample");
        for bad in ["samply", "", "_handle", "wave_handle", "grasp_lift_handle", "Sample"] {
            assert!(bad.parse::<Phase>().is_err(), "{bad}");
        }
    }
}
