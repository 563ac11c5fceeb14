//! The distance between a segment and a triangle, in closed form: a head mesh's leaf test (its
//! exact distances are most of a clearance query at 200k triangles), about a third of GJK's
//! cost on the same pair.
//!
//! Two disjoint convex sets are nearest at a pair with a point on the boundary of one of them,
//! or along a direction both are flat in; for a segment and a triangle that is: an end of the
//! segment against the triangle, or the segment against one of the triangle's edges (a
//! segment parallel to the triangle, over its inside, is as near at its ends). When the
//! segment crosses the triangle the distance is 0. Computed in f64 from the f32 inputs
//! (Ericson, *Real-Time Collision Detection*, 5.1.5 and 5.1.9).

use nalgebra::Vector3;
use parry3d::math::Vector;

type DVec3 = Vector3<f64>;

/// An f32 vector in f64.
fn wide(v: Vector) -> DVec3 {
    DVec3::new(f64::from(v.x), f64::from(v.y), f64::from(v.z))
}

/// Distance between segment `p q` and triangle `a b c` (mm), 0 when they meet.
pub(crate) fn segment_triangle_distance(p: Vector, q: Vector, a: Vector, b: Vector, c: Vector) -> f32 {
    let (p, q, a, b, c) = (wide(p), wide(q), wide(a), wide(b), wide(c));
    if crosses(p, q, a, b, c) {
        return 0.0;
    }
    let d2 = point_triangle_distance2(p, a, b, c)
        .min(point_triangle_distance2(q, a, b, c))
        .min(segment_segment_distance2(p, q, a, b))
        .min(segment_segment_distance2(p, q, b, c))
        .min(segment_segment_distance2(p, q, c, a));
    d2.sqrt() as f32
}

/// Whether segment `p q` passes through the triangle's inside (ends on opposite sides of its
/// plane, the crossing within the triangle). A segment that only touches it, or lies in its
/// plane, is left to the distances, which are then 0 or the in-plane gap.
fn crosses(p: DVec3, q: DVec3, a: DVec3, b: DVec3, c: DVec3) -> bool {
    let n = (b - a).cross(&(c - a));
    let (sp, sq) = (n.dot(&(p - a)), n.dot(&(q - a)));
    if !(sp > 0.0 && sq < 0.0 || sp < 0.0 && sq > 0.0) {
        return false;
    }
    let x = p + (q - p) * (sp / (sp - sq));
    // Inside when the crossing is on the inner side of every edge (the side `n`, the
    // triangle's own orientation, points to).
    let side = |u: DVec3, v: DVec3| (v - u).cross(&(x - u)).dot(&n);
    side(a, b) >= 0.0 && side(b, c) >= 0.0 && side(c, a) >= 0.0
}

/// Squared distance from `p` to triangle `a b c` (its Voronoi regions, Ericson 5.1.5).
fn point_triangle_distance2(p: DVec3, a: DVec3, b: DVec3, c: DVec3) -> f64 {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(&ap), ac.dot(&ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return ap.norm_squared();
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(&bp), ac.dot(&bp));
    if d3 >= 0.0 && d4 <= d3 {
        return bp.norm_squared();
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return (p - (a + ab * v)).norm_squared();
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(&cp), ac.dot(&cp));
    if d6 >= 0.0 && d5 <= d6 {
        return cp.norm_squared();
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return (p - (a + ac * w)).norm_squared();
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return (p - (b + (c - b) * w)).norm_squared();
    }
    let denom = va + vb + vc;
    if denom.is_nan() || denom <= 0.0 {
        // A degenerate triangle (its area rounds to 0): its edges, all of it.
        return segment_point_distance2(a, b, p)
            .min(segment_point_distance2(b, c, p))
            .min(segment_point_distance2(c, a, p));
    }
    let (v, w) = (vb / denom, vc / denom);
    (p - (a + ab * v + ac * w)).norm_squared()
}

/// Squared distance from `p` to segment `a b`.
fn segment_point_distance2(a: DVec3, b: DVec3, p: DVec3) -> f64 {
    let ab = b - a;
    let len2 = ab.norm_squared();
    let t = if len2 > 0.0 { ((p - a).dot(&ab) / len2).clamp(0.0, 1.0) } else { 0.0 };
    (p - (a + ab * t)).norm_squared()
}

/// Squared distance between segments `p1 q1` and `p2 q2` (Ericson 5.1.9).
fn segment_segment_distance2(p1: DVec3, q1: DVec3, p2: DVec3, q2: DVec3) -> f64 {
    let (d1, d2, r) = (q1 - p1, q2 - p2, p1 - p2);
    let (a, e, f) = (d1.norm_squared(), d2.norm_squared(), d2.dot(&r));
    if a <= f64::EPSILON && e <= f64::EPSILON {
        return r.norm_squared();
    }
    let (s, t) = if a <= f64::EPSILON {
        (0.0, (f / e).clamp(0.0, 1.0))
    } else {
        let c = d1.dot(&r);
        if e <= f64::EPSILON {
            ((-c / a).clamp(0.0, 1.0), 0.0)
        } else {
            let b = d1.dot(&d2);
            let denom = a * e - b * b;
            let mut s = if denom > 0.0 { ((b * f - c * e) / denom).clamp(0.0, 1.0) } else { 0.0 };
            let mut t = (b * s + f) / e;
            if t < 0.0 {
                t = 0.0;
                s = (-c / a).clamp(0.0, 1.0);
            } else if t > 1.0 {
                t = 1.0;
                s = ((b - c) / a).clamp(0.0, 1.0);
            }
            (s, t)
        }
    };
    ((p1 + d1 * s) - (p2 + d2 * t)).norm_squared()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f32, y: f32, z: f32) -> Vector {
        Vector::new(x, y, z)
    }

    /// Worked by hand: the unit right triangle in z = 0 against segments above its inside,
    /// beside an edge, beyond a corner, through it and lying in its plane.
    #[test]
    fn hand_worked_cases() {
        let (a, b, c) = (v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(0.0, 1.0, 0.0));
        let d = |p: Vector, q: Vector| segment_triangle_distance(p, q, a, b, c);
        // Parallel over the inside, 2 above.
        assert!((d(v(0.1, 0.1, 2.0), v(0.3, 0.2, 2.0)) - 2.0).abs() < 1e-6);
        // Vertical, ending 0.5 above the inside.
        assert!((d(v(0.2, 0.2, 0.5), v(0.2, 0.2, 3.0)) - 0.5).abs() < 1e-6);
        // Through the inside.
        assert_eq!(d(v(0.2, 0.2, -1.0), v(0.2, 0.2, 1.0)), 0.0);
        // Through the plane outside the triangle, beside the hypotenuse x + y = 1: the
        // crossing (1, 1, 0) is √2/2 from it.
        assert!((d(v(1.0, 1.0, -1.0), v(1.0, 1.0, 1.0)) - 0.5f32.sqrt()).abs() < 1e-6);
        // Crossing the edge a-b's line 3 below the triangle's plane, perpendicular to it.
        assert!((d(v(0.5, -1.0, -3.0), v(0.5, 1.0, -3.0)) - 3.0).abs() < 1e-6);
        // Beyond corner b, along x.
        assert!((d(v(2.0, 0.0, 0.0), v(5.0, 0.0, 0.0)) - 1.0).abs() < 1e-6);
        // In the plane, crossing the triangle.
        assert_eq!(d(v(-1.0, 0.25, 0.0), v(2.0, 0.25, 0.0)), 0.0);
        // A point segment over the corner a region.
        assert!((d(v(-3.0, -4.0, 0.0), v(-3.0, -4.0, 0.0)) - 5.0).abs() < 1e-6);
    }

    /// Against parry's GJK on random pairs (the second method), and against sampling: no
    /// sampled pair of points is nearer than the distance.
    #[test]
    fn agrees_with_gjk_on_random_pairs() {
        use parry3d::math::Pose;
        use parry3d::query::details::distance_support_map_support_map;
        use parry3d::shape::{Segment, Triangle};
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(15);
        let mut r = |s: f32| v(rng.random_range(-s..s), rng.random_range(-s..s), rng.random_range(-s..s));
        let mut touching = 0;
        for i in 0..20_000 {
            // Triangles of all shapes, some slivers; segments near and far, some very short.
            let (a, b, c) = (r(10.0), r(10.0), r(10.0));
            let c = if i % 10 == 0 { a + (b - a) * 0.3 + r(0.01) } else { c };
            let p = r(15.0);
            let q = if i % 7 == 0 { p + r(0.001) } else { r(15.0) };
            let ours = segment_triangle_distance(p, q, a, b, c);
            let gjk = distance_support_map_support_map(&Pose::IDENTITY, &Segment::new(p, q), &Triangle::new(a, b, c));
            assert!((ours - gjk).abs() <= 2e-3 * (1.0 + gjk), "case {i}: ours {ours}, GJK {gjk}");
            if ours == 0.0 {
                touching += 1;
            }
            for k in 0..=8 {
                let x = p + (q - p) * (k as f32 / 8.0);
                for (u, w) in [(0.2f32, 0.3f32), (0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (0.5, 0.5), (0.1, 0.8)] {
                    let y = a + (b - a) * u + (c - a) * w;
                    assert!(ours <= (x - y).length() + 1e-4, "case {i}: {ours} above a sampled pair");
                }
            }
        }
        // Some crossings were among them (the 0 branch is tested).
        assert!(touching > 100, "{touching} crossing pairs");
    }
}
