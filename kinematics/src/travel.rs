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
    let chords = |points: &[Point3<f64>]| {
        let mut sum = 0.0;
        for w in points.windows(2) {
            sum += (w[1] - w[0]).norm();
        }
        sum
    };
    // Each halving keeps the points it has (t = 2k / 2n is k / n exactly, so the sums are those
    // of evaluating every point afresh) and evaluates only the new midpoints.
    let mut points = vec![at(0.0), at(0.5), at(1.0)];
    let mut finer: Vec<Point3<f64>> = Vec::with_capacity(5);
    let mut n = 2;
    let mut last = chords(&points);
    for _ in 1..MAX_HALVINGS {
        finer.clear();
        for (k, p) in points.iter().enumerate().take(n) {
            finer.push(*p);
            finer.push(at((2 * k + 1) as f64 / (2 * n) as f64));
        }
        finer.push(points[n]);
        std::mem::swap(&mut points, &mut finer);
        n *= 2;
        let next = chords(&points);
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

    /// The chord sums as first written: every point of every level evaluated afresh.
    fn fresh_chords(a: &[f64], b: &[f64], rel_tol: f64, point: &dyn Fn(&[f64]) -> Point3<f64>) -> (f64, usize) {
        let at = |t: f64| point(&a.iter().zip(b).map(|(x, y)| x + t * (y - x)).collect::<Vec<_>>());
        let chords = |n: usize| {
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
        let mut last = chords(n);
        let mut evaluations = n + 1;
        for _ in 1..MAX_HALVINGS {
            n *= 2;
            let next = chords(n);
            evaluations += n + 1;
            if (next - last).abs() <= rel_tol * next.max(f64::MIN_POSITIVE) {
                return (next, evaluations);
            }
            last = next;
        }
        (last, evaluations)
    }

    #[test]
    fn reusing_the_coarser_points_gives_the_fresh_sums_bit_for_bit_with_fewer_evaluations() {
        // A curve with no closed-form length: a point on a helix whose radius varies with q.
        let curve = |q: &[f64]| {
            let r = 40.0 + 15.0 * (3.0 * q[1]).sin();
            Point3::new(r * q[0].cos(), r * q[0].sin(), 7.0 * q[0] * q[1])
        };
        let path = [vec![0.1, -0.3], vec![1.7, 0.4], vec![0.2, 1.1], vec![0.2000001, 1.1]];
        for tol in [1e-3, 1e-6, 1e-9] {
            let mut count = 0;
            let reused = point_travel(&path, tol, |q| {
                count += 1;
                curve(q)
            });
            let (fresh, fresh_count): (f64, usize) = path
                .windows(2)
                .map(|w| fresh_chords(&w[0], &w[1], tol, &curve))
                .fold((0.0, 0), |(s, c), (l, n)| (s + l, c + n));
            assert_eq!(reused.to_bits(), fresh.to_bits(), "tol {tol}: {reused} vs {fresh}");
            assert!(count < fresh_count, "tol {tol}: {count} evaluations against {fresh_count}");
        }
    }
}
