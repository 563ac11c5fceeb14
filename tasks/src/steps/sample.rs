//! `sample`: wipe each target region with the swab tip.
//!
//! Geometry, per region (target point T on its surface, outward normal n, into the cavity):
//! the swab turns about the mouth centre (a remote centre of motion: the shaft stays in the
//! middle of the mouth opening), its tip capsule's end sphere (radius r) centred at
//! `T + n (r − press_depth) + s u`, `u` the stroke direction in the surface and `s` in
//! [−L/2, L/2] (the window slides by up to 4 mm where a centred one comes too near a
//! neighbour; where no full stroke fits, the stroke adapts, shorter, at less press, turned in
//! the surface: [`super::stroke`]): so the tip presses exactly `press_depth` into a flat surface (less into a
//! convex one). Strokes run across the posterior wall (the head's y axis: under the uvula the
//! corridor has little height) and up and down the tonsils (their height; across them their
//! curvature would lift the tip off). Segments: approach to [`LIFT_GAP`] + the margin off the
//! surface at the stroke window's middle, touching nothing; press there; half a pass to one end
//! of the window, then the passes (length L, alternating, `strokes` of them), half a pass back
//! to the middle; lift off; back to the corridor's end, touching nothing. Press, strokes and
//! lift-off allow only `swab_tip` against that region and, for a tonsil, its pillar (the
//! palatoglossal arch: `Region::wiped_groups`), by the press depth + [`PRESS_TOLERANCE`].
//!
//! Force: the press at a region is the task's `press_depth`, or its `press_force_n` over the
//! region's stiffness (`head.tissue`); a stroke whose expected force (stiffness × press, at the
//! stroke's press and at the deepest state its contact legs reach) is not below the task's
//! `abort_force_n` is refused with that reason, and the ladder goes on to a smaller press.

use nalgebra::{Point3, Vector3};
use planner::collision::{AllowedContact, PartId, State};
use planner::scene::SamplingTarget;

use super::stroke::{self, Stroke, StrokeRecord};
use super::{Context, Holding, Progress, Segment, StepFailure, StepPlan, PRESS_TOLERANCE};
use crate::guided::{pivot_line, Handle, Waypoint};
use planner::collision::AllowedContacts;
use planner::scene::task::{Region, SampleParams, Step};

/// Distance beyond the margin of the tip from the surface before pressing and after (mm).
pub const LIFT_GAP: f64 = 1.5;
/// Shifts of the stroke's middle along the surface tried in turn (mm).
pub const WINDOW_SHIFTS: [f64; 9] = [0.0, 1.0, -1.0, 2.0, -2.0, 3.0, -3.0, 4.0, -4.0];

pub fn plan(ctx: &Context, p: &mut Progress, index: usize, params: &SampleParams) -> Result<StepPlan, StepFailure> {
    if p.holding != Holding::Swab || p.insertion.is_none() {
        return Err(StepFailure::Precondition("the swab must be inserted first (`insert` before `sample`)".into()));
    }
    let scene = ctx.scene;
    let lm = &scene.head.landmarks;
    let r = scene.swab.tip_radius;
    let pivot = lm.mouth_centre;
    let tip = ctx.swab_tip();
    let step = ctx.guide.options.step;
    // Waypoints of the tip's end-sphere centre along a line, the axis through the pivot.
    let centres = |from: Point3<f64>, to: Point3<f64>| pivot_line(from, to, pivot, r, step);
    let home = ctx.here(&tip, &p.state);
    let home_centre = home.point - home.axis.into_inner() * r;
    let head = scene.head.world_from_head.rotation;
    let mut segments: Vec<Segment> = Vec::new();
    let mut state = p.state.clone();
    let mut push = |seg: Segment, state: &mut State| {
        if let Some(s) = seg.states.last() {
            *state = s.clone();
        }
        segments.push(seg);
    };
    let mut strokes = Vec::with_capacity(params.regions.len());
    let all = params;
    for &region in &all.regions {
        // The press at this region: the task's depth, or its target force over the region's
        // stiffness; the ladder, labels and records below all see this region's depth.
        let stiffness = scene.head.params.tissue.stiffness(region);
        let region_params = SampleParams { press_depth: all.press_depth_in(stiffness), ..all.clone() };
        let params = &region_params;
        let abort_force = params.abort_force_n;
        let t: &SamplingTarget = match region {
            Region::PosteriorWall => &lm.posterior_wall,
            Region::TonsilLeft => &lm.tonsil_left,
            Region::TonsilRight => &lm.tonsil_right,
        };
        let name = region.name();
        let n = t.normal.into_inner();
        let along = match region {
            Region::PosteriorWall => head * Vector3::y(),
            _ => head * Vector3::z(),
        };
        let u0 = (along - n * along.dot(&n)).normalize();
        // The tangent direction a quarter turn from u0 (n ⟂ u0, both unit).
        let w0 = n.cross(&u0);
        let off = r + scene.margin + LIFT_GAP;
        let none = ctx.allowed(Vec::new())?;
        // The legs of stroke `k`. Approach, press and lift at the window's middle: the stroke's
        // ends may lie nearer other parts of the region (the palatopharyngeal folds beside the
        // posterior wall) than the margin.
        let legs = |k: &Stroke| {
            let u = if k.direction_deg == 0.0 {
                u0
            } else {
                let a = k.direction_deg.to_radians();
                u0 * a.cos() + w0 * a.sin()
            };
            let (half, press, o) = (0.5 * k.length, r - k.press_depth, k.window);
            let at = |depth: f64, s: f64| t.point + n * depth + u * (o + s);
            // A slid window or an adapted stroke says so in every label.
            let full =
                k.length == params.stroke_length && k.press_depth == params.press_depth && k.direction_deg == 0.0;
            let name = match (full, o == 0.0) {
                (true, true) => name.to_string(),
                (true, false) => format!("{name} [window {o:+} mm]"),
                (false, _) => format!(
                    "{name} [stroke {} mm turned {:+}°, press {} mm, window {o:+} mm]",
                    k.length, k.direction_deg, k.press_depth
                ),
            };
            let mut legs: Vec<(String, Point3<f64>, Point3<f64>, bool)> = vec![
                (format!("approach {name}"), home_centre, at(off, 0.0), false),
                (format!("press {name}"), at(off, 0.0), at(press, 0.0), true),
            ];
            let mut s = 0.0;
            for k in 1..=params.strokes {
                let to = if k % 2 == 1 { -half } else { half };
                // The first pass starts at the middle: half a pass out, then the full pass.
                if k == 1 {
                    legs.push((format!("stroke {k} {name} (to its start)"), at(press, s), at(press, -to), true));
                    s = -to;
                }
                legs.push((format!("stroke {k} {name}"), at(press, s), at(press, to), true));
                s = to;
            }
            legs.push((format!("stroke end {name}"), at(press, s), at(press, 0.0), true));
            legs.push((format!("lift off {name}"), at(press, 0.0), at(off, 0.0), true));
            legs.push((format!("return from {name}"), at(off, 0.0), home_centre, false));
            legs
        };
        // The region and its pillar (`Region::wiped_groups`); a scanned head may have no
        // triangles of a group, and then nothing of it to touch.
        let world = ctx.collision.model.world();
        let wiped = region.wiped_groups().iter().filter(|g| world.group_index(g).is_some());
        let touch = |k: &Stroke| {
            ctx.allowed(
                wiped
                    .clone()
                    .map(|g| AllowedContact::new(PartId::SwabTip, *g, k.press_depth + PRESS_TOLERANCE))
                    .collect(),
            )
        };
        let run = |k: &Stroke| -> Result<Vec<Segment>, StepFailure> {
            // Every planned contact tick's expected force must be below the abort force: refused
            // before planning at the stroke's press, and after it at the deepest state reached.
            let refuse = |press: f64| {
                StepFailure::Geometry(format!(
                    "{name}: the expected force {} N at a press of {press} mm ({stiffness} N/mm) is not below the \
                     abort force of {abort_force} N",
                    stiffness * press
                ))
            };
            if stiffness * k.press_depth >= abort_force {
                return Err(refuse(k.press_depth));
            }
            let touch = touch(k)?;
            let mut out: Vec<Segment> = Vec::new();
            let mut st = state.clone();
            let mut deepest = 0.0f64;
            for (label, from, to, contact) in legs(k) {
                let allowed = if contact { touch.clone() } else { none.clone() };
                let seg = ctx.segment(label, &tip, &st, &centres(from, to), Holding::Swab, allowed)?;
                st = super::last_state(std::slice::from_ref(&seg), &st);
                if contact {
                    for s in &seg.states {
                        let here = ctx.here(&tip, s);
                        let centre = here.point - here.axis.into_inner() * r;
                        deepest = deepest.max(r - n.dot(&(centre - t.point)));
                    }
                }
                out.push(seg);
            }
            if stiffness * deepest >= abort_force {
                return Err(refuse(deepest));
            }
            Ok(out)
        };
        // The full stroke centred on the target first; where it comes too near a neighbour (the
        // tongue under a tonsil in a small mouth), the window slides along the surface, then the
        // stroke adapts (shorter, less press, turned; see `stroke`).
        let ladder = stroke::ladder(params);
        let mut first_failure = None;
        let mut done = None;
        for k in &ladder {
            match run(k) {
                Ok(segs) => {
                    done = Some((segs, *k));
                    break;
                }
                Err(e) => {
                    first_failure.get_or_insert(e);
                }
            }
        }
        match (done, first_failure) {
            (Some((segs, k)), _) => {
                for seg in segs {
                    push(seg, &mut state);
                }
                strokes.push(StrokeRecord::new(name, &k, params, stiffness));
            }
            (None, first) => {
                // The limiting gap: why the shortest stroke, in the region's own direction,
                // centred and at the full press, does not fit.
                let shortest = Stroke {
                    length: params.min_stroke_length.min(params.stroke_length),
                    direction_deg: 0.0,
                    press_depth: params.press_depth,
                    window: 0.0,
                };
                let gap = touch(&shortest)
                    .ok()
                    .and_then(|touch| limiting_gap(ctx, &tip, &state, &legs(&shortest), &touch, &none, &centres));
                let gap = gap.map_or_else(
                    || match run(&shortest) {
                        Err(e) => format!("the {} mm stroke: {e}", shortest.length),
                        Ok(_) => "none found".into(),
                    },
                    |g| format!("the {} mm stroke centred: {g}", shortest.length),
                );
                let centred = first.map_or_else(|| "nothing tried".into(), |e| e.to_string());
                return Err(StepFailure::Geometry(format!(
                    "{name}: no stroke window fits down to the minimum stroke of {} mm ({} strokes tried: \
                     lengths {}..{} mm, directions turned up to 90° in {}° steps, press {}..{} mm, windows \
                     slid up to {} mm); limiting gap, {gap}; the full stroke centred: {centred}",
                    shortest.length,
                    ladder.len(),
                    params.stroke_length,
                    shortest.length,
                    stroke::DIRECTION_STEP_DEG,
                    params.press_depth,
                    stroke::presses(params).last().copied().unwrap_or(params.press_depth),
                    WINDOW_SHIFTS.iter().fold(0.0f64, |m, x| m.max(x.abs()))
                )));
            }
        }
    }
    let end = super::last_state(&segments, &p.state);
    let plan = StepPlan {
        index,
        step: Step::Sample(params.clone()),
        entry: None,
        segments,
        end: end.clone(),
        holding_before: Holding::Swab,
        holding_after: Holding::Swab,
        left_in_tube: None,
        event_at_end: None,
        strokes,
    };
    p.state = end;
    Ok(plan)
}

/// Where the legs of a stroke come closest to something they must keep the margin from, as
/// "leg: `a` vs `b` d mm apart, s mm short of the m mm margin" (or an allowed contact pressed
/// beyond its allowance): the legs followed in turn from `start`, the clearance measured at
/// every state (the stroke's ends are states). `None` when the legs cannot be followed (then
/// the failure itself says why) or every state keeps the margin.
fn limiting_gap(
    ctx: &Context,
    tip: &Handle,
    start: &State,
    legs: &[(String, Point3<f64>, Point3<f64>, bool)],
    touch: &AllowedContacts,
    none: &AllowedContacts,
    centres: &dyn Fn(Point3<f64>, Point3<f64>) -> Vec<Waypoint>,
) -> Option<String> {
    let held = ctx.attached(Holding::Swab);
    let pair = |p: Option<&planner::collision::Pair>| {
        p.map(|p| planner::collision::pair_names(p).join(" vs ")).unwrap_or_else(|| "?".into())
    };
    let mut st = start.clone();
    // (how far below the margin or the allowance, what)
    let mut worst: Option<(f64, String)> = None;
    for (label, from, to, contact) in legs {
        let allowed = if *contact { touch } else { none };
        let states = ctx.guide.follow(tip, &st, &centres(*from, *to)).ok()?;
        for s in &states {
            let c = ctx.collision.model.clearance(s, held, allowed);
            let margin = allowed.margin();
            let short = margin - c.distance;
            if short > 0.0 && worst.as_ref().is_none_or(|(w, _)| short > *w) {
                let what = format!(
                    "{label}: {} {:.2} mm apart, {short:.2} mm short of the {margin} mm margin",
                    pair(c.closest.as_ref()),
                    c.distance
                );
                worst = Some((short, what));
            }
            if c.allowed_slack < 0.0 && worst.as_ref().is_none_or(|(w, _)| -c.allowed_slack > *w) {
                let what = format!(
                    "{label}: {} pressed {:.2} mm beyond the allowance",
                    pair(c.allowed_closest.as_ref()),
                    -c.allowed_slack
                );
                worst = Some((-c.allowed_slack, what));
            }
        }
        st = states.last()?.clone();
    }
    worst.map(|(_, what)| what)
}
