//! How far a point travels along a piecewise-linear path in configuration space: the length of
//! the curve the point traces (forward kinematics along each straight segment), in mm.
//!
//! Each segment's curve is measured by chord sums over 2, 4, 8, ... equal parts, until two
//! successive sums agree to `rel_tol` of the longer. The chord sum of a smooth curve converges
//! from below with an error ∝ 1/n², so the stopping difference is about three times the
//! remaining error: the result is short of the true length by about `rel_tol / 3` (relative).

use nalgebra::Point3;

/// The most halvings of one segment (2^20 parts); reached only by a curve that is not smooth.
const MAX_HALVINGS: u32 = 20;

/// The length (mm) of the curve `point` traces as the configuration moves along `path`
/// (straight from each configuration to the next), each segment converged to `rel_tol`.
pub fn point_travel<Q, F>(path: &[Q], rel_tol: f64, mut point: F) -> f64
where
    Q: AsRef<[f64]>,
    F: FnMut(&[f64]) -> Point3<f64>,
{
    let mut q = Vec::new();
    path.windows(2).map(|w| segment_travel(w[0].as_ref(), w[1].as_ref(), rel_tol, &mut q, &mut point)).sum()
}

fn segment_travel<F: FnMut(&[f64]) -> Point3<f64>>(
    a: &[f64],
    b: &[f64],
    rel_tol: f64,
    q: &mut Vec<f64>,
    point: &mut F,
) -> f64 {
    let mut at = |t: f64| {
        q.clear();
        q.extend(a.iter().zip(b).map(|(x, y)| x + t * (y - x)));
        point(q)
    };
    let chords = |n: usize, at: &mut dyn FnMut(f64) -> Point3<f64>| {
        let mut prev = at(0.0);
        let mut sum = 0.0;
        for k in 1..=n {
            let p = at(k as f64 / n as f64);
            sum += (p - prev).norm();
            prev = p;
        }
        sum
    };
    let mut n = 2;
    let mut last = chords(n, &mut at);
    for _ in 1..MAX_HALVINGS {
        n *= 2;
        let next = chords(n, &mut at);
        if (next - last).abs() <= rel_tol * next.max(f64::MIN_POSITIVE) {
            return next;
        }
        last = next;
    }
    last
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_circle_quarter_per_segment_converges_to_its_arc_length() {
        // The point on a unit circle at angle q[0]: a path 0 → π/2 → π traces π.
        let path = [vec![0.0], vec![std::f64::consts::FRAC_PI_2], vec![std::f64::consts::PI]];
        let l = point_travel(&path, 1e-9, |q| Point3::new(q[0].cos(), q[0].sin(), 0.0));
        assert!((l - std::f64::consts::PI).abs() < 1e-8, "{l}");
    }

    #[test]
    fn out_and_back_counts_both_ways() {
        let path = [vec![0.0], vec![2.0], vec![1.0]];
        let l = point_travel(&path, 1e-9, |q| Point3::new(3.0 * q[0], 0.0, 0.0));
        assert!((l - 9.0).abs() < 1e-12, "{l}");
    }
}
