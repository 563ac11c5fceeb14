//! `insert`: carry the held swab into the mouth along the corridor, guided, touching nothing.
//!
//! Geometry: the swab's axis on the corridor's direction, its tip end on the corridor's axis.
//! Entry: the tip `standoff` mm before the mouth centre. Segment: the tip end along the axis to
//! the sampling depth, [`WALL_GAP`] mm plus the margin short of the posterior wall. With a
//! stage this is (nearly) a pure stage motion; without one, bending only, and the step fails
//! where the corridor cannot be followed within the axis tolerance. Every distinct entry pose
//! the IK search finds is tried in turn (closest to the current state first); the failure
//! reported is the first pose's.

use super::{Context, Holding, Progress, StepFailure, StepPlan};
use crate::guided::{line, AxisRule, Waypoint};
use planner::scene::task::{InsertParams, Step};

/// Gap beyond the margin between the inserted tip end and the posterior wall (mm). It is the
/// room the insertion's end keeps for a head moving between its reports (the widening of
/// `tasks::replan`): at 2 mm the wall was the nearest thing of the whole corridor (the clinic's
/// is otherwise more than 7 mm beyond the margin) and held less than the 2.3 mm a 30 mm/s head
/// covers in a 30 Hz camera's latency; at 4 mm it exceeds the sampling's own least room (the
/// tip 3.16 mm beyond the margin from the tongue at the tonsils).
pub const WALL_GAP: f64 = 4.0;

pub fn plan(ctx: &Context, p: &mut Progress, index: usize, params: &InsertParams) -> Result<StepPlan, StepFailure> {
    if p.holding != Holding::Swab {
        return Err(StepFailure::Precondition("the tool holds no swab to insert; grasp one first".into()));
    }
    let lm = &ctx.scene.head.landmarks;
    let axis = lm.corridor_direction;
    let depth = lm.corridor_length - ctx.scene.margin - WALL_GAP;
    if depth <= 0.0 {
        return Err(StepFailure::Geometry(format!(
            "the corridor ({:.1} mm) is too short to insert into",
            lm.corridor_length
        )));
    }
    let pre = lm.corridor_point(-params.standoff);
    let tip = ctx.swab_tip();
    let wp = Waypoint { point: pre, axis };
    let out_of_reach = StepFailure::guided(format!(
        "the pre-insertion pose ({} mm before the mouth on the corridor) is out of reach",
        params.standoff
    ));
    // The entry poses to try, in turn: the warm start from the current state, then (only when
    // its corridor fails) every distinct pose of the global search (the IK branches differ in
    // how far the corridor can be followed before a section reaches its limit).
    let free = |s: &planner::collision::State| ctx.free(s, Holding::Swab);
    let waypoints = line(pre, lm.corridor_point(depth), AxisRule::Fixed(axis), ctx.guide.options.step);
    let along = |entry: &planner::collision::State| {
        ctx.segment("insert along the corridor", &tip, entry, &waypoints, Holding::Swab, ctx.allowed(Vec::new())?)
    };
    let mut first_failure = None;
    let mut planned = None;
    if let Some(entry) =
        ctx.guide.pose_near(&tip, &wp, &p.state, &free).map_err(StepFailure::guided("the pre-insertion pose"))?
    {
        match along(&entry) {
            Ok(seg) => planned = Some((entry, seg)),
            Err(e) => first_failure = Some(e),
        }
    }
    if planned.is_none() {
        match ctx.guide.find_poses(&tip, &wp, &p.state, &free) {
            Ok(found) => {
                for entry in found {
                    match along(&entry) {
                        Ok(seg) => {
                            planned = Some((entry, seg));
                            break;
                        }
                        Err(e) => {
                            first_failure.get_or_insert(e);
                        }
                    }
                }
            }
            Err(e) if first_failure.is_none() => return Err(out_of_reach(e)),
            Err(_) => {}
        }
    }
    let (entry, corridor) = match (planned, first_failure) {
        (Some(done), _) => done,
        (None, Some(e)) => return Err(e),
        (None, None) => return Err(StepFailure::Geometry("no pre-insertion pose to start from".into())),
    };
    let end = super::last_state(std::slice::from_ref(&corridor), &entry);
    p.insertion = Some(corridor.states.clone());
    let plan = StepPlan {
        index,
        step: Step::Insert(params.clone()),
        entry: Some(entry),
        segments: vec![corridor],
        end: end.clone(),
        holding_before: Holding::Swab,
        holding_after: Holding::Swab,
        left_in_tube: None,
        event_at_end: None,
        strokes: Vec::new(),
    };
    p.state = end;
    Ok(plan)
}
