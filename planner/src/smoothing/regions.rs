//! Certified convex regions around the path: axis-aligned boxes inside the weighted-L1 ball that
//! `free_radius` proves free, one per segment of knots, each containing both of its knots.
//!
//! Why boxes: a box `{x : |x_j − c_j| ≤ h_j}` lies inside the ball `{x : Σ w_j |x_j − c_j| ≤ r}`
//! iff `Σ w_j h_j ≤ r` (its farthest corner), so it is all valid; it is convex, so a segment
//! between two of its points stays in it; and boxes intersect into boxes, so "knot i in the
//! regions of both its segments" is a plain bound on each coordinate of the knot.

use crate::space::{Config, PlanningSpace, Validity};

/// Relative safety on the certified radius, so that rounding in the box bounds cannot push a
/// corner past the ball.
const RADIUS_SAFETY: f64 = 1e-9;

/// A box centred on `centre` inside the certified ball of radius `radius` around it.
#[derive(Debug, Clone, PartialEq)]
pub struct CertifiedBox {
    /// Centre of the box and of the certified ball.
    pub centre: Config,
    /// `free_radius(centre)` (mm, metric).
    pub radius: f64,
    /// Half-widths needed to contain both knots of the segment.
    pub need: Vec<f64>,
    /// Metric budget left after `need`: `radius·(1 − 1e-9) − Σ w_j need_j` (≥ 0).
    pub slack: f64,
}

impl CertifiedBox {
    /// Half-widths at `shrink` ∈ [0, 1]: the needed ones plus `shrink` of the slack, shared
    /// equally in metric terms between the coordinates. `Σ w_j h_j = Σ w_j need_j + shrink·slack`,
    /// never more than the radius: the box stays certified and keeps its knots for every shrink.
    pub fn half_widths(&self, weights: &[f64], shrink: f64) -> Vec<f64> {
        let share = shrink.clamp(0.0, 1.0) * self.slack / weights.len().max(1) as f64;
        self.need.iter().zip(weights).map(|(n, w)| n + share / w).collect()
    }

    /// Whether `q` lies in the box at `shrink`.
    pub fn contains(&self, weights: &[f64], shrink: f64, q: &[f64]) -> bool {
        let h = self.half_widths(weights, shrink);
        q.iter().zip(&self.centre).zip(&h).all(|((x, c), h)| (x - c).abs() <= *h)
    }
}

/// The convex region of one segment of knots.
#[derive(Debug, Clone, PartialEq)]
pub enum SegmentRegion {
    /// A certified box containing both knots.
    Box(CertifiedBox),
    /// No certified box contains both knots (clearance too small even after refinement): both
    /// knots stay where they are, so the segment stays the original one, valid because the input
    /// path is.
    Pinned,
}

/// The best certified box containing both `a` and `b`, centred on the midpoint or on one of them
/// (whichever leaves the most slack), or `None` when none contains both. `radius_a`/`radius_b`
/// are the knots' free radii (computed once per knot by the caller).
fn segment_box<V: Validity + ?Sized>(
    space: &PlanningSpace,
    validity: &V,
    a: &[f64],
    b: &[f64],
    radius_a: f64,
    radius_b: f64,
) -> Option<CertifiedBox> {
    let mid = space.interpolate(a, b, 0.5);
    let radius_mid = validity.free_radius(&mid);
    let candidates = [(mid, radius_mid), (a.to_vec(), radius_a), (b.to_vec(), radius_b)];
    let mut best: Option<CertifiedBox> = None;
    for (centre, radius) in candidates {
        // A negative or non-finite radius certifies nothing.
        if !(radius.is_finite() && radius > 0.0) {
            continue;
        }
        let need: Vec<f64> = centre.iter().zip(a).zip(b).map(|((c, x), y)| (x - c).abs().max((y - c).abs())).collect();
        let cost: f64 = need.iter().zip(&space.weights).map(|(n, w)| n * w).sum();
        let slack = radius * (1.0 - RADIUS_SAFETY) - cost;
        if slack >= 0.0 && best.as_ref().is_none_or(|b| slack > b.slack) {
            best = Some(CertifiedBox { centre, radius, need, slack });
        }
    }
    best
}

/// One region per segment of `knots`. Where no certified box contains a segment's two knots, the
/// segment is split at its midpoint (the new knot lies on the segment, so the polyline is
/// unchanged) up to `max_refinements` times; what is still uncovered is [`SegmentRegion::Pinned`].
/// `knots` is updated with the inserted knots; `regions.len() == knots.len() − 1`.
pub fn build_regions<V: Validity + ?Sized>(
    space: &PlanningSpace,
    validity: &V,
    knots: &mut Vec<Config>,
    max_refinements: usize,
) -> Vec<SegmentRegion> {
    let mut out_knots: Vec<Config> = Vec::with_capacity(knots.len());
    let mut regions = Vec::with_capacity(knots.len());
    let Some(first) = knots.first() else {
        return regions;
    };
    out_knots.push(first.clone());
    let mut radius_prev = validity.free_radius(first);
    for next in knots.iter().skip(1) {
        let radius_next = validity.free_radius(next);
        // Depth-first subdivision of [prev, next], left to right, so knots stay in path order.
        let mut stack = vec![(next.clone(), radius_next, 0usize)];
        while let Some((b, radius_b, depth)) = stack.pop() {
            let a = out_knots[out_knots.len() - 1].clone();
            match segment_box(space, validity, &a, &b, radius_prev, radius_b) {
                Some(region) => {
                    regions.push(SegmentRegion::Box(region));
                    out_knots.push(b);
                    radius_prev = radius_b;
                }
                None if depth < max_refinements => {
                    let mid = space.interpolate(&a, &b, 0.5);
                    let radius_mid = validity.free_radius(&mid);
                    stack.push((b, radius_b, depth + 1));
                    stack.push((mid, radius_mid, depth + 1));
                }
                None => {
                    regions.push(SegmentRegion::Pinned);
                    out_knots.push(b);
                    radius_prev = radius_b;
                }
            }
        }
    }
    *knots = out_knots;
    regions
}

/// Bounds of one knot: the intersection of its segments' regions and the space's bounds.
#[derive(Debug, Clone, PartialEq)]
pub struct KnotBounds {
    pub lower: Vec<f64>,
    pub upper: Vec<f64>,
}

/// Per-knot bounds at `shrink`: knot i must lie in the region of segment i−1 and of segment i
/// (so every segment's two knots share one certified region), and within the space's bounds.
/// The first and last knots, and both knots of a pinned segment, are fixed at their values. Every
/// original knot satisfies its bounds, so the QP built on them is feasible.
pub fn knot_bounds(space: &PlanningSpace, knots: &[Config], regions: &[SegmentRegion], shrink: f64) -> Vec<KnotBounds> {
    let n = knots.len();
    let mut out: Vec<KnotBounds> =
        knots.iter().map(|_| KnotBounds { lower: space.lower.clone(), upper: space.upper.clone() }).collect();
    let mut fixed = vec![false; n];
    if n > 0 {
        fixed[0] = true;
        fixed[n - 1] = true;
    }
    for (i, region) in regions.iter().enumerate().take(n.saturating_sub(1)) {
        match region {
            SegmentRegion::Pinned => {
                fixed[i] = true;
                fixed[i + 1] = true;
            }
            SegmentRegion::Box(b) => {
                let h = b.half_widths(&space.weights, shrink);
                for k in [i, i + 1] {
                    for (j, (c, h)) in b.centre.iter().zip(&h).enumerate() {
                        out[k].lower[j] = out[k].lower[j].max(c - h);
                        out[k].upper[j] = out[k].upper[j].min(c + h);
                    }
                }
            }
        }
    }
    for (k, (bounds, q)) in out.iter_mut().zip(knots).enumerate() {
        for (j, &v) in q.iter().enumerate() {
            if fixed[k] {
                bounds.lower[j] = v;
                bounds.upper[j] = v;
            } else {
                // Rounding of c ± h must not exclude the knot it was built to contain.
                bounds.lower[j] = bounds.lower[j].min(v);
                bounds.upper[j] = bounds.upper[j].max(v);
            }
        }
    }
    out
}
