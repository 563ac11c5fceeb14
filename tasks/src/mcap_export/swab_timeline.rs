//! Where the swab is at each schedule row, from the suction and break events and the rows'
//! phases.
//!
//! Before the first `suction_on` it stands in the holder; from `suction_on` to `suction_off`
//! it hangs from the tool (the attached interval); after `suction_off` the handle stays at the
//! release point. An event takes effect at the first row at or after its time, and the pose it
//! freezes is the one of the last row at or before its time (rows are a control period apart,
//! and the robot is still at these events).
//!
//! The break is drawn as the planner models it (`steps::break_off`): the lean on the rim moves
//! the whole swab; the bend that follows holds only the handle part ([`Phase::Handle`], the
//! phase of every motion with the handle part attached), the tip part staying where the lean
//! left it, in the tube. So the piece is left at the row where the first handle-only motion
//! starts (the last row before the first `*_handle` row), and from then on only the handle is
//! on the tool; the `break` event, stamped where the bend ends, changes nothing more. A
//! schedule without phases (no `*_handle` rows) can only be drawn from the event: the piece
//! is left at the event's row.

use nalgebra::Isometry3;

use crate::sequencer::{Event, EventKind, Phase};

/// The swab's state at one row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SwabPhase {
    /// Standing in the holder, not yet picked.
    InHolder,
    /// On the tool. `broken`: the world pose of the swab frame when it broke; the tip piece
    /// stays there.
    Held { broken: Option<Isometry3<f64>> },
    /// Let go at `world_from_swab`.
    Released { world_from_swab: Isometry3<f64>, broken: Option<Isometry3<f64>> },
}

impl SwabPhase {
    pub fn attached(&self) -> bool {
        matches!(self, Self::Held { .. })
    }

    pub fn broken(&self) -> Option<&Isometry3<f64>> {
        match self {
            Self::InHolder => None,
            Self::Held { broken } | Self::Released { broken, .. } => broken.as_ref(),
        }
    }
}

/// The swab's phase at every row.
#[derive(Debug, Clone, PartialEq)]
pub struct SwabTimeline {
    phases: Vec<SwabPhase>,
}

impl SwabTimeline {
    /// `row_times` non-decreasing; `row_phases[i]` the phase of row `i` (the motion ending at
    /// it), `None` when the schedule has none; `world_from_held_swab[i]` is where the swab frame
    /// is at row `i` when on the tool; `events` in time order. Events that do not fit the
    /// phase are ignored (a `break` while not attached or already broken, a second
    /// `suction_off`).
    pub fn new(
        row_times: &[f64],
        row_phases: &[Option<Phase>],
        world_from_held_swab: &[Isometry3<f64>],
        events: &[Event],
    ) -> Self {
        let pose_of = |i: usize| world_from_held_swab.get(i).copied().unwrap_or_else(Isometry3::identity);
        let pose_at = |t: f64| pose_of(row_times.partition_point(|&r| r <= t).saturating_sub(1));
        let mut phase = SwabPhase::InHolder;
        let mut next = 0;
        let mut phases = Vec::with_capacity(row_times.len());
        for (i, &t) in row_times.iter().enumerate() {
            while let Some(e) = events.get(next).filter(|e| e.t <= t) {
                phase = apply(phase, e, pose_at(e.t));
                next += 1;
            }
            // The first motion holding only the handle starts at the previous row: the tip part
            // stays there.
            let handle_only = matches!(row_phases.get(i), Some(Some(Phase::Handle(_))));
            if let (true, SwabPhase::Held { broken: None }) = (handle_only, phase) {
                phase = SwabPhase::Held { broken: Some(pose_of(i.saturating_sub(1))) };
            }
            phases.push(phase);
        }
        Self { phases }
    }

    /// The phase at row `row`.
    pub fn phase(&self, row: usize) -> Option<&SwabPhase> {
        self.phases.get(row)
    }

    pub fn phases(&self) -> &[SwabPhase] {
        &self.phases
    }
}

fn apply(phase: SwabPhase, e: &Event, pose: Isometry3<f64>) -> SwabPhase {
    match (e.kind, phase) {
        // A re-grasp after a release picks the handle up again where it lies.
        (EventKind::SuctionOn, SwabPhase::InHolder) => SwabPhase::Held { broken: None },
        (EventKind::SuctionOn, SwabPhase::Released { broken, .. }) => SwabPhase::Held { broken },
        (EventKind::Break, SwabPhase::Held { broken: None }) => SwabPhase::Held { broken: Some(pose) },
        (EventKind::SuctionOff, SwabPhase::Held { broken }) => SwabPhase::Released { world_from_swab: pose, broken },
        _ => phase,
    }
}
