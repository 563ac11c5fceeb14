//! Shortcutting and QP smoothing in box worlds: obstacles are axis-aligned boxes in configuration
//! space, clearance is the exact weighted-L1 distance to them (so `free_radius` is sound), and
//! `motion_is_valid` is exact (the distance along a segment is convex and piecewise linear in t,
//! so its minimum is at an end or a breakpoint).

use planner::smoothing::{
    acceleration_cost, build_regions, knot_bounds, resample_path, shortcut, smooth_knots, smooth_path, FallbackReason,
    KnotQp, QpError, QpSettings, SegmentRegion, ShortcutSettings, ShortcutStrategy, SmoothingError, SmoothingOutcome,
    SmoothingSettings,
};
use planner::space::{Config, PlanningSpace, Validity};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

struct BoxWorld {
    weights: Vec<f64>,
    obstacles: Vec<(Vec<f64>, Vec<f64>)>,
    margin: f64,
    /// Factor applied to the free radius: 1 is honest, > 1 overstates clearance (a broken
    /// certificate, to exercise the re-check).
    lie: f64,
}

impl BoxWorld {
    fn distance_to(&self, q: &[f64], (lo, hi): &(Vec<f64>, Vec<f64>)) -> f64 {
        q.iter().zip(lo).zip(hi).zip(&self.weights).map(|(((x, l), h), w)| w * (l - x).max(x - h).max(0.0)).sum()
    }
    fn clearance(&self, q: &[f64]) -> f64 {
        self.obstacles.iter().map(|o| self.distance_to(q, o)).fold(f64::INFINITY, f64::min)
    }
}

impl Validity for BoxWorld {
    fn is_valid(&self, q: &[f64]) -> bool {
        self.clearance(q) >= self.margin
    }
    fn free_radius(&self, q: &[f64]) -> f64 {
        ((self.clearance(q) - self.margin) * self.lie).clamp(0.0, 1e6)
    }
    fn motion_is_valid(&self, a: &[f64], b: &[f64]) -> bool {
        self.obstacles.iter().all(|o| {
            let mut ts = vec![0.0, 1.0];
            for j in 0..a.len() {
                let d = b[j] - a[j];
                if d != 0.0 {
                    for edge in [o.0[j], o.1[j]] {
                        let t = (edge - a[j]) / d;
                        if (0.0..=1.0).contains(&t) {
                            ts.push(t);
                        }
                    }
                }
            }
            ts.iter().all(|&t| {
                let q: Vec<f64> = a.iter().zip(b).map(|(x, y)| x + (y - x) * t).collect();
                self.distance_to(&q, o) >= self.margin
            })
        })
    }
}

/// Two angles (rad, lever arm 100 mm/rad) and a stage (mm).
fn space() -> PlanningSpace {
    PlanningSpace { lower: vec![-1.4, -1.4, 0.0], upper: vec![1.4, 1.4, 100.0], weights: vec![100.0, 100.0, 1.0] }
}

fn world(obstacles: Vec<(Vec<f64>, Vec<f64>)>, lie: f64) -> BoxWorld {
    BoxWorld { weights: space().weights, obstacles, margin: 2.0, lie }
}

/// Far away: the free world.
fn far_obstacle() -> (Vec<f64>, Vec<f64>) {
    (vec![1.3, 1.3, 95.0], vec![1.4, 1.4, 100.0])
}

/// A zig-zag from (−1, −1, 10) to (1, 1, 60), alternating ±`amp` across the diagonal.
fn zigzag(amp: f64, teeth: usize) -> Vec<Config> {
    (0..=teeth)
        .map(|k| {
            let t = k as f64 / teeth as f64;
            let side = if k == 0 || k == teeth {
                0.0
            } else if k % 2 == 0 {
                amp
            } else {
                -amp
            };
            vec![-1.0 + 2.0 * t + side, -1.0 + 2.0 * t - side, 10.0 + 50.0 * t]
        })
        .collect()
}

fn assert_certified(world: &BoxWorld, path: &[Config]) {
    for (i, w) in path.windows(2).enumerate() {
        assert!(world.motion_is_valid(&w[0], &w[1]), "segment {i} fails the exact motion check");
    }
}

fn no_shortcut() -> SmoothingSettings {
    SmoothingSettings { shortcut: ShortcutSettings { max_attempts: 0, ..Default::default() }, ..Default::default() }
}

#[test]
fn qp_lowers_the_acceleration_cost_of_a_zigzag_in_a_free_world() {
    let (space, world) = (space(), world(vec![far_obstacle()], 1.0));
    let path = zigzag(0.15, 8);
    assert_certified(&world, &path);
    let out = smooth_knots(&space, &path, &world, &no_shortcut()).expect("smoothing");
    assert!(matches!(out.outcome, SmoothingOutcome::Smoothed { shrinks: 0, .. }), "{:?}", out.outcome);
    let resampled = resample_path(&space, &path, 40);
    assert!((out.cost_before - acceleration_cost(&space, &out.initial_knots)).abs() < 1e-9);
    assert!(acceleration_cost(&space, &resampled) >= out.cost_before - 1e-9);
    assert!(out.cost_after < 0.2 * out.cost_before, "cost {} -> {}", out.cost_before, out.cost_after);
    assert_eq!(out.path.first(), path.first());
    assert_eq!(out.path.last(), path.last());
    assert_certified(&world, &out.path);
}

#[test]
fn qp_keeps_a_path_around_an_obstacle_certified() {
    // A box across the diagonal; the path detours around it with a zig-zag.
    let obstacle = (vec![-0.3, -0.3, 0.0], vec![0.3, 0.3, 100.0]);
    let (space, world) = (space(), world(vec![obstacle], 1.0));
    let path: Vec<Config> = vec![
        vec![-1.0, -1.0, 10.0],
        vec![-0.6, -0.2, 20.0],
        vec![-0.7, 0.2, 30.0],
        vec![-0.4, 0.45, 40.0],
        vec![-0.1, 0.6, 45.0],
        vec![0.3, 0.5, 50.0],
        vec![0.5, 0.7, 55.0],
        vec![1.0, 1.0, 60.0],
    ];
    assert_certified(&world, &path);
    let out = smooth_knots(&space, &path, &world, &no_shortcut()).expect("smoothing");
    assert!(matches!(out.outcome, SmoothingOutcome::Smoothed { .. }), "{:?}", out.outcome);
    assert!(out.cost_after < out.cost_before, "cost {} -> {}", out.cost_before, out.cost_after);
    assert_certified(&world, &out.path);
    assert!(out.path.iter().all(|q| world.is_valid(q) && space.contains(q)));
}

#[test]
fn full_pipeline_with_shortcuts_is_certified_and_deterministic() {
    let obstacle = (vec![-0.3, -0.3, 0.0], vec![0.3, 0.3, 100.0]);
    let (space, world) = (space(), world(vec![obstacle], 1.0));
    let path: Vec<Config> = vec![
        vec![-1.0, -1.0, 10.0],
        vec![-0.9, 0.6, 25.0],
        vec![-0.2, 0.9, 30.0],
        vec![0.6, 0.8, 50.0],
        vec![1.0, 1.0, 60.0],
    ];
    let run = || smooth_path(&space, &path, &world, &SmoothingSettings::default(), &mut ChaCha8Rng::seed_from_u64(7));
    let (a, b) = (run().expect("first"), run().expect("second"));
    assert_eq!(a, b, "same seed, same result");
    assert!(a.shortcut.length_after <= a.shortcut.length_before);
    assert!(matches!(a.smoothing.outcome, SmoothingOutcome::Smoothed { .. }), "{:?}", a.smoothing.outcome);
    assert_certified(&world, &a.path);
    assert_eq!(a.path.first(), path.first());
    assert_eq!(a.path.last(), path.last());
}

#[test]
fn an_overstated_free_radius_fails_the_recheck_and_the_regions_shrink() {
    // The world claims 25x its real clearance: the first QP result cuts into the obstacle, the
    // exact re-check rejects it, the regions shrink until a result passes (or it falls back).
    let obstacle = (vec![-0.3, -0.3, 0.0], vec![0.3, 0.3, 100.0]);
    let (space, world) = (space(), world(vec![obstacle.clone()], 25.0));
    let path: Vec<Config> = vec![
        vec![-1.0, -1.0, 10.0],
        vec![-0.6, -0.6, 15.0],
        vec![-0.33, -0.6, 20.0],
        vec![-0.33, 0.33, 35.0],
        vec![0.6, 0.33, 50.0],
        vec![0.6, 0.6, 55.0],
        vec![1.0, 1.0, 60.0],
    ];
    assert_certified(&world, &path);
    let settings = SmoothingSettings { max_shrinks: 8, ..no_shortcut() };
    let out = smooth_knots(&space, &path, &world, &settings).expect("smoothing");
    eprintln!("overstated radius: {:?}, {} checks", out.outcome, out.checks);
    // Deterministic: this world needs several shrinks before a result passes.
    assert!(matches!(out.outcome, SmoothingOutcome::Smoothed { shrinks, .. } if shrinks >= 1), "{:?}", out.outcome);
    assert!(out.checks > 1);
    assert_certified(&world, &out.path);
    // With an honest radius the same path smooths at the first try.
    let honest = world_honest(obstacle);
    let first = smooth_knots(&space, &path, &honest, &settings).expect("honest");
    assert!(matches!(first.outcome, SmoothingOutcome::Smoothed { shrinks: 0, .. }), "{:?}", first.outcome);
}

fn world_honest(obstacle: (Vec<f64>, Vec<f64>)) -> BoxWorld {
    world(vec![obstacle], 1.0)
}

/// Claims a large clearance everywhere but proves only segments lying on the given rails: every
/// QP result fails the re-check.
struct RailWorld {
    rails: Vec<Config>,
}

impl RailWorld {
    fn on_rail(&self, q: &[f64]) -> Option<usize> {
        self.rails.windows(2).position(|w| {
            let t = (q[2] - w[0][2]) / (w[1][2] - w[0][2]);
            (0.0..=1.0).contains(&t) && (0..3).all(|j| (w[0][j] + (w[1][j] - w[0][j]) * t - q[j]).abs() < 1e-9)
        })
    }
}

impl Validity for RailWorld {
    fn is_valid(&self, _: &[f64]) -> bool {
        true
    }
    fn free_radius(&self, _: &[f64]) -> f64 {
        50.0
    }
    fn motion_is_valid(&self, a: &[f64], b: &[f64]) -> bool {
        matches!((self.on_rail(a), self.on_rail(b)), (Some(x), Some(y)) if x == y)
            || self.rails.windows(2).any(|w| w[0] == a && w[1] == b)
    }
}

#[test]
fn when_every_recheck_fails_the_input_path_comes_back() {
    let path = zigzag(0.15, 6);
    let world = RailWorld { rails: path.clone() };
    let settings = SmoothingSettings { max_shrinks: 3, ..no_shortcut() };
    let out = smooth_knots(&space(), &path, &world, &settings).expect("smoothing");
    match &out.outcome {
        SmoothingOutcome::FellBack { attempts, reason } => {
            assert_eq!(*attempts, 4);
            assert!(matches!(reason, FallbackReason::RecheckFailed { .. }), "{reason:?}");
        }
        other => panic!("expected a fall-back, got {other:?}"),
    }
    assert_eq!(out.path, path);
    assert_eq!(out.cost_after, out.cost_before);
}

#[test]
fn regions_contain_their_knots_and_fit_in_the_certified_ball() {
    let obstacle = (vec![-0.3, -0.3, 0.0], vec![0.3, 0.3, 100.0]);
    let (space, world) = (space(), world(vec![obstacle], 1.0));
    let mut knots = resample_path(&space, &zigzag(0.2, 6), 30);
    let before = knots.len();
    let regions = build_regions(&space, &world, &mut knots, 3);
    assert!(knots.len() >= before);
    assert_eq!(regions.len(), knots.len() - 1);
    for shrink in [1.0, 0.5, 0.0] {
        let bounds = knot_bounds(&space, &knots, &regions, shrink);
        for (i, region) in regions.iter().enumerate() {
            let SegmentRegion::Box(b) = region else { continue };
            let h = b.half_widths(&space.weights, shrink);
            let reach: f64 = h.iter().zip(&space.weights).map(|(h, w)| h * w).sum();
            assert!(reach <= b.radius, "box {i} leaves its ball");
            assert!(b.contains(&space.weights, shrink, &knots[i]) && b.contains(&space.weights, shrink, &knots[i + 1]));
        }
        for (q, bnd) in knots.iter().zip(&bounds) {
            assert!(q.iter().zip(&bnd.lower).zip(&bnd.upper).all(|((v, l), u)| l <= v && v <= u));
        }
    }
}

#[test]
fn the_qp_matches_the_dense_least_squares_solution() {
    // One coordinate, free interior knots, wide bounds: the QP optimum is the unconstrained least
    // squares solution, which needs the full (off-diagonal) P; a dropped lower triangle or a
    // wrong assembly would show.
    let space = PlanningSpace { lower: vec![-10.0], upper: vec![10.0], weights: vec![1.0] };
    let knots: Vec<Config> = [0.0, 0.9, -0.4, 2.0, 1.0].iter().map(|v| vec![*v]).collect();
    let bounds: Vec<_> =
        knots.iter().map(|_| planner::smoothing::KnotBounds { lower: vec![-10.0], upper: vec![10.0] }).collect();
    let qp = KnotQp::new(&space, &knots, &bounds, &QpSettings::default()).expect("assemble");
    assert_eq!(qp.variable_count(), 3);
    let solution = qp.solve().expect("solve");
    // Dense: extended x = [0, 0, x1, x2, x3, 1, 1]; rows of second differences.
    let n = 7;
    let mut a = nalgebra::DMatrix::<f64>::zeros(n - 2, 3);
    let mut rhs = nalgebra::DVector::<f64>::zeros(n - 2);
    let fixed = |e: usize| {
        if e <= 1 {
            Some(0.0)
        } else if e >= 5 {
            Some(1.0)
        } else {
            None
        }
    };
    for r in 0..n - 2 {
        for (k, c) in [1.0, -2.0, 1.0].iter().enumerate() {
            match fixed(r + k) {
                Some(v) => rhs[r] -= c * v,
                None => a[(r, r + k - 2)] += c,
            }
        }
    }
    let expected = (a.transpose() * &a).lu().solve(&(a.transpose() * rhs)).expect("dense");
    for k in 0..3 {
        assert!(
            (solution.knots[k + 1][0] - expected[k]).abs() < 1e-6,
            "knot {k}: {} vs {}",
            solution.knots[k + 1][0],
            expected[k]
        );
    }
    assert_eq!(solution.knots[0], knots[0]);
    assert_eq!(solution.knots[4], knots[4]);
}

#[test]
fn an_unfinished_qp_is_a_failure_not_a_solution() {
    let space = space();
    let knots = resample_path(&space, &zigzag(0.15, 8), 40);
    let bounds: Vec<_> = knots
        .iter()
        .map(|_| planner::smoothing::KnotBounds { lower: space.lower.clone(), upper: space.upper.clone() })
        .collect();
    let settings = QpSettings::builder().max_iter(1).build().expect("settings");
    let result = KnotQp::new(&space, &knots, &bounds, &settings).expect("assemble").solve();
    assert!(matches!(result, Err(QpError::Status(_))), "{result:?}");
    assert!(QpSettings::builder().accel_weight(0.0).build().is_err());
    assert!(QpSettings::builder().jerk_weight(0.5).build().is_ok());
}

#[test]
fn jerk_weight_still_gives_a_certified_smoother_path() {
    let (space, world) = (space(), world(vec![far_obstacle()], 1.0));
    let path = zigzag(0.15, 8);
    let settings =
        SmoothingSettings { qp: QpSettings::builder().jerk_weight(1.0).build().expect("qp"), ..no_shortcut() };
    let out = smooth_knots(&space, &path, &world, &settings).expect("smoothing");
    assert!(out.cost_after < out.cost_before);
    assert_certified(&world, &out.path);
}

#[test]
fn shortcutting_is_bounded_deterministic_and_proven() {
    let obstacle = (vec![-0.3, -0.3, 0.0], vec![0.3, 0.3, 100.0]);
    let (space, world) = (space(), world(vec![obstacle], 1.0));
    let path: Vec<Config> = vec![
        vec![-1.0, -1.0, 10.0],
        vec![-0.9, 0.6, 25.0],
        vec![-0.5, 0.5, 28.0],
        vec![-0.2, 0.9, 30.0],
        vec![0.6, 0.8, 50.0],
        vec![0.7, 1.2, 52.0],
        vec![1.0, 1.0, 60.0],
    ];
    assert_certified(&world, &path);
    let settings = ShortcutSettings { max_attempts: 50, ..Default::default() };
    let a = shortcut(&space, &path, &world, &settings, &mut ChaCha8Rng::seed_from_u64(3)).expect("a");
    let b = shortcut(&space, &path, &world, &settings, &mut ChaCha8Rng::seed_from_u64(3)).expect("b");
    assert_eq!(a, b);
    assert!(a.attempts <= 50 && a.checks <= a.attempts);
    assert!(a.accepted > 0 && a.length_after < a.length_before);
    assert_certified(&world, &a.path);
    assert_eq!(a.path.first(), path.first());
    assert_eq!(a.path.last(), path.last());

    let sweep = ShortcutSettings { strategy: ShortcutStrategy::Sweep, ..settings };
    let s = shortcut(&space, &path, &world, &sweep, &mut ChaCha8Rng::seed_from_u64(0)).expect("sweep");
    assert!(s.length_after < s.length_before);
    assert_certified(&world, &s.path);

    let none = ShortcutSettings { max_attempts: 0, ..Default::default() };
    let n = shortcut(&space, &path, &world, &none, &mut ChaCha8Rng::seed_from_u64(0)).expect("none");
    assert_eq!(n.path, path);
}

#[test]
fn bad_input_is_a_typed_error() {
    let obstacle = (vec![-0.3, -0.3, 0.0], vec![0.3, 0.3, 100.0]);
    let (space, world) = (space(), world(vec![obstacle], 1.0));
    let through = vec![vec![-1.0, -1.0, 10.0], vec![1.0, 1.0, 60.0]];
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let settings = SmoothingSettings::default();
    assert_eq!(
        smooth_path(&space, &through, &world, &settings, &mut rng),
        Err(SmoothingError::InvalidSegment { index: 0 })
    );
    assert_eq!(smooth_path(&space, &[], &world, &settings, &mut rng), Err(SmoothingError::EmptyPath));
    let short = vec![vec![0.0, 0.0]];
    assert!(matches!(smooth_path(&space, &short, &world, &settings, &mut rng), Err(SmoothingError::Dimension { .. })));
    let outside = vec![vec![-1.0, -1.0, 10.0], vec![-1.0, -1.0, 500.0]];
    assert!(matches!(
        smooth_path(&space, &outside, &world, &settings, &mut rng),
        Err(SmoothingError::OutOfBounds { index: 1 })
    ));
}

/// A counting wrapper: how many motion checks the smoother asked for.
struct Counting<'a> {
    inner: &'a BoxWorld,
    motions: std::cell::Cell<usize>,
}

impl Validity for Counting<'_> {
    fn is_valid(&self, q: &[f64]) -> bool {
        self.inner.is_valid(q)
    }
    fn free_radius(&self, q: &[f64]) -> f64 {
        self.inner.free_radius(q)
    }
    fn motion_is_valid(&self, a: &[f64], b: &[f64]) -> bool {
        self.motions.set(self.motions.get() + 1);
        self.inner.motion_is_valid(a, b)
    }
}

#[test]
fn a_straight_segment_is_returned_without_a_solve_and_the_qp_would_keep_it_straight() {
    let space = space();
    let far = world(vec![(vec![1.0, 1.0, 80.0], vec![1.3, 1.3, 95.0])], 1.0);
    let (a, b) = (vec![-0.5, 0.2, 10.0], vec![0.6, -0.3, 60.0]);
    // A repeated end point (as a planner's path may have) is dropped like any zero-length piece.
    let path = vec![a.clone(), a.clone(), b.clone()];
    let counting = Counting { inner: &far, motions: std::cell::Cell::new(0) };
    let out = smooth_knots(&space, &path, &counting, &no_shortcut()).expect("smoothing");
    assert_eq!(out.outcome, SmoothingOutcome::Straight);
    assert_eq!(out.path, vec![a.clone(), b.clone()]);
    // The input's own two segments are verified (`verify_input`), and nothing after: no QP
    // result to re-check.
    assert!(no_shortcut().verify_input);
    assert_eq!((out.checks, counting.motions.get()), (0, 2));

    // The reason, by the QP itself (the second method): the straight segment resampled into
    // knots and solved in its certified boxes comes back on the same segment (only re-spaced).
    let mut knots = resample_path(&space, &[a.clone(), b.clone()], 24);
    let regions = build_regions(&space, &far, &mut knots, 3);
    let bounds = knot_bounds(&space, &knots, &regions, 1.0);
    let solved = KnotQp::new(&space, &knots, &bounds, &QpSettings::default()).expect("qp").solve().expect("solved");
    let dir: Vec<f64> = a.iter().zip(&b).map(|(x, y)| y - x).collect();
    let len2: f64 = dir.iter().map(|d| d * d).sum();
    for q in &solved.knots {
        let u = q.iter().zip(&a).zip(&dir).map(|((x, s), d)| (x - s) * d).sum::<f64>() / len2;
        let on: Vec<f64> = a.iter().zip(&dir).map(|(s, d)| s + u.clamp(0.0, 1.0) * d).collect();
        let off = space.distance(q, &on);
        assert!(off < 1e-4, "QP knot {q:?} is {off} mm (metric) off the segment");
    }
}
