//! `release`: let go of what the tool holds, over the discard bin when the scene has one.
//!
//! Geometry: the held part hanging straight down (the bin's z axis reversed), its lower end
//! (the break point of a handle part, the tip end of a whole swab) above the centre of the
//! bin's opening: the lowest of the margin + [`ABOVE_BIN`] mm, then every
//! [`HEIGHT_STEP`] mm up to [`MAX_ABOVE_BIN`] mm (the lower, the less the part can bounce out)
//! that the warm start from the current state reaches; only when it reaches none, the lowest
//! that a global search reaches. That pose is the step's entry (a
//! free motion reaches it); the release itself does not move. Without a bin the part is
//! released where the tool is.

use nalgebra::{Unit, Vector3};

use planner::collision::State;

use super::{simple, Context, Holding, Progress, StepFailure, StepPlan};
use crate::guided::{GuidedError, Waypoint};
use crate::sequencer::EventKind;
use planner::scene::task::Step;

/// Least height of the held part's lower end above the bin's opening, beyond the margin (mm).
pub const ABOVE_BIN: f64 = 10.0;
/// Greatest height tried (mm).
pub const MAX_ABOVE_BIN: f64 = 250.0;
/// Step between the heights tried (mm).
pub const HEIGHT_STEP: f64 = 10.0;

pub fn plan(ctx: &Context, p: &mut Progress, index: usize) -> Result<StepPlan, StepFailure> {
    let handle = match p.holding {
        Holding::Nothing => return Err(StepFailure::Precondition("the tool holds nothing to release".into())),
        Holding::Handle => ctx.break_point(),
        Holding::Swab => ctx.swab_tip(),
    };
    let Some(bin) = &ctx.scene.discard_bin else {
        return Ok(let_go(simple(index, Step::Release, p, None, Holding::Nothing)));
    };
    let up = bin.world_from_bin.rotation * Vector3::z();
    let axis = Unit::new_normalize(-up);
    let lowest = ctx.scene.margin + ABOVE_BIN;
    let heights: Vec<f64> = std::iter::successors(Some(lowest), |h| Some(h + HEIGHT_STEP))
        .take_while(|h| *h <= MAX_ABOVE_BIN.max(lowest))
        .collect();
    let waypoint = |height: f64| Waypoint { point: bin.opening_centre + up * height, axis };
    let free = |s: &State| ctx.free(s, p.holding);
    let out_of_reach = |e: GuidedError| {
        StepFailure::Guided {
        what: format!(
            "the discard bin is out of reach (the held part above its opening, at every height up to {MAX_ABOVE_BIN} mm)"
        ),
        source: Box::new(e),
    }
    };
    // First the warm start at every height, lowest first (microseconds each), then the global
    // search (tens of milliseconds each where the height is out of reach).
    let mut entry = None;
    for &height in &heights {
        entry = ctx.guide.pose_near(&handle, &waypoint(height), &p.state, &free).map_err(out_of_reach)?;
        if entry.is_some() {
            break;
        }
    }
    let entry = match entry {
        Some(s) => s,
        None => {
            let mut found = ctx.pose(&handle, &waypoint(lowest), &p.state, p.holding);
            for &height in heights.iter().skip(1) {
                if found.is_ok() {
                    break;
                }
                found = ctx.pose(&handle, &waypoint(height), &p.state, p.holding);
            }
            found.map_err(out_of_reach)?
        }
    };
    Ok(let_go(simple(index, Step::Release, p, Some(entry), Holding::Nothing)))
}

/// The release lets go once the tool is at its entry.
fn let_go(plan: StepPlan) -> StepPlan {
    StepPlan { event_at_end: Some(EventKind::SuctionOff), ..plan }
}
