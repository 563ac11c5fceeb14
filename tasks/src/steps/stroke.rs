//! The strokes `sample` tries at a region, in order ([`ladder`]), and the stroke it achieved
//! ([`StrokeRecord`]).
//!
//! Where a full stroke does not fit (a small mouth: the tongue under a tonsil, the tonsils either
//! side of the posterior wall), the stroke adapts, most collecting first:
//! - the full stroke, its window slid along the surface (today's behaviour, tried first and
//!   exactly as before, so a scene that plans with it plans the same);
//! - at each length from the task's `stroke_length` down to its `min_stroke_length` in
//!   [`LENGTH_STEP`] steps (what a stroke collects grows with the tissue it wipes, so length is
//!   given up last): the full press first, then [`MIN_PRESS_DEPTH`]; at each press the
//!   direction turned in the surface's tangent plane by ±[`DIRECTION_STEP_DEG`] steps up to 90°
//!   (the region's own direction first: across the posterior wall, up and down a tonsil); at each
//!   of these the windows slid as for the full stroke.
//!
//! The order is fixed, so the same scene gives the same stroke.

use serde::Serialize;

use planner::scene::task::SampleParams;

use super::sample::WINDOW_SHIFTS;

/// The least press (mm) a reduced stroke keeps. Half the default 1 mm: the sampling contact's
/// allowance over the press is the wipe's 0.5 mm position error ([`super::PRESS_TOLERANCE`]),
/// so a press below it could lift off the tissue; with a force roughly proportional to the
/// press, half the default press also keeps the force near the phantom robot's 0.35 N mean
/// (domain.md: 0.35 N phantom, 0.68 N animal), far under the 2.4 N tolerated.
pub const MIN_PRESS_DEPTH: f64 = 0.5;

/// Steps of the stroke's length below the full one (mm).
pub const LENGTH_STEP: f64 = 1.0;

/// Steps of the stroke's direction in the tangent plane (degrees), up to 90.
pub const DIRECTION_STEP_DEG: f64 = 15.0;

/// One stroke to try at a region.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stroke {
    /// Length of one pass (mm).
    pub length: f64,
    /// Turn of the stroke direction from the region's own, about the surface normal `n`
    /// (degrees, as reported), positive from the region's direction `u` toward `n × u` (on the
    /// posterior wall, from the patient's left toward up).
    pub direction_deg: f64,
    /// Press into the surface (mm).
    pub press_depth: f64,
    /// Shift of the stroke's middle along its direction from the target point (mm).
    pub window: f64,
}

/// The stroke lengths tried, longest first: the full length, then down by [`LENGTH_STEP`] to
/// the minimum (included).
pub fn lengths(params: &SampleParams) -> Vec<f64> {
    let (full, min) = (params.stroke_length, params.min_stroke_length.min(params.stroke_length));
    let mut out = vec![full];
    let mut k = 1.0;
    while full - k * LENGTH_STEP > min + 1e-9 {
        out.push(full - k * LENGTH_STEP);
        k += 1.0;
    }
    if min < full {
        out.push(min);
    }
    out
}

/// The presses tried: the task's, then [`MIN_PRESS_DEPTH`] when that is less. For a press given
/// as a force (`press_force_n`), `params.press_depth` is the region's depth for that force, and
/// the fallback is the same 0.5 mm: less force than asked, never more.
pub fn presses(params: &SampleParams) -> Vec<f64> {
    if params.press_depth > MIN_PRESS_DEPTH {
        vec![params.press_depth, MIN_PRESS_DEPTH]
    } else {
        vec![params.press_depth]
    }
}

/// The direction turns tried (degrees): 0, +15, −15, +30, ... , ±75, 90 (−90 is the same line).
pub fn directions() -> Vec<f64> {
    let mut out = vec![0.0];
    let steps = (90.0 / DIRECTION_STEP_DEG).round() as i32;
    for k in 1..steps {
        let a = f64::from(k) * DIRECTION_STEP_DEG;
        out.extend([a, -a]);
    }
    out.push(90.0);
    out
}

/// Every stroke tried at a region, in order; the first is the full stroke centred.
pub fn ladder(params: &SampleParams) -> Vec<Stroke> {
    let mut out = Vec::new();
    let directions = directions();
    // Today's stroke (full length and press, the region's direction, every window) is the
    // first group, so a scene that plans with it plans exactly as before.
    for length in lengths(params) {
        for press_depth in presses(params) {
            for &direction_deg in &directions {
                for window in WINDOW_SHIFTS {
                    out.push(Stroke { length, direction_deg, press_depth, window });
                }
            }
        }
    }
    out
}

/// The stroke achieved at one region, as the report shows it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StrokeRecord {
    pub region: &'static str,
    /// Length of one pass (mm).
    pub length_mm: f64,
    /// Turn from the region's own stroke direction (degrees, see [`Stroke::direction_deg`]).
    pub direction_deg: f64,
    pub press_depth_mm: f64,
    /// Shift of the stroke's middle from the target point (mm).
    pub window_mm: f64,
    /// Shorter than the task's `stroke_length`: it may collect less.
    pub stroke_reduced: bool,
    /// A press below the task's `press_depth` (at this region, for a press given as a force).
    pub press_reduced: bool,
    /// The region's tissue stiffness (N/mm, `head.tissue`).
    pub stiffness_n_per_mm: f64,
    /// The expected force at the full press: stiffness × press_depth_mm (N).
    pub expected_force_n: f64,
    /// The task's abort force (N); `expected_force_n` is below it.
    pub abort_force_n: f64,
}

impl StrokeRecord {
    /// `params` with the region's own press depth; `stiffness` the region's (N/mm).
    pub fn new(region: &'static str, s: &Stroke, params: &SampleParams, stiffness: f64) -> Self {
        Self {
            region,
            length_mm: s.length,
            direction_deg: s.direction_deg,
            press_depth_mm: s.press_depth,
            window_mm: s.window,
            stroke_reduced: s.length < params.stroke_length,
            press_reduced: s.press_depth < params.press_depth,
            stiffness_n_per_mm: stiffness,
            expected_force_n: stiffness * s.press_depth,
            abort_force_n: params.abort_force_n,
        }
    }
}
