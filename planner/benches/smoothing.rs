//! Path post-processing and time scaling: the knot QP (40 knots, 3 coordinates) in a free box
//! world, and the time scaling of a 61-knot smooth path and a 5-vertex cornered path on the
//! cruciform robot.
//!
//! Run: `cargo bench -p swabplan-planner --bench smoothing -- --warm-up-time 1 --measurement-time 3`

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use kinematics::forward::lever_arms;
use kinematics::load_robot;
use planner::smoothing::{smooth_knots, ShortcutSettings, SmoothingSettings};
use planner::space::{Config, PlanningSpace, Validity};
use planner::timing::{time_scale, TimingLimits, TimingSettings};

/// Free space with a clearance of 30 mm everywhere: the QP's regions are boxes of that size.
struct Open;

impl Validity for Open {
    fn is_valid(&self, _: &[f64]) -> bool {
        true
    }
    fn free_radius(&self, _: &[f64]) -> f64 {
        30.0
    }
    fn motion_is_valid(&self, _: &[f64], _: &[f64]) -> bool {
        true
    }
}

fn zigzag() -> Vec<Config> {
    (0..=8)
        .map(|k| {
            let t = k as f64 / 8.0;
            let side = if k == 0 || k == 8 {
                0.0
            } else if k % 2 == 0 {
                0.15
            } else {
                -0.15
            };
            vec![-1.0 + 2.0 * t + side, -1.0 + 2.0 * t - side, 10.0 + 50.0 * t]
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let space =
        PlanningSpace { lower: vec![-1.4, -1.4, 0.0], upper: vec![1.4, 1.4, 100.0], weights: vec![100.0, 100.0, 1.0] };
    let settings = SmoothingSettings {
        shortcut: ShortcutSettings { max_attempts: 0, ..Default::default() },
        ..Default::default()
    };
    let path = zigzag();
    c.bench_function("smooth_knots_40", |b| {
        b.iter(|| smooth_knots(&space, black_box(&path), &Open, &settings).expect("smooth"))
    });

    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/robots/cruciform.yaml");
    let robot = load_robot(&file).expect("robot");
    let limit = 85f64.to_radians();
    let space = PlanningSpace { lower: vec![-limit; 4], upper: vec![limit; 4], weights: lever_arms(&robot, 150.0) };
    let limits = TimingLimits::from_robot(&robot).expect("limits");
    let curve: Vec<Config> = (0..=60)
        .map(|k| {
            let t = k as f64 / 60.0 * std::f64::consts::PI;
            vec![0.5 * t.sin(), 0.4 * (1.0 - t.cos()), -0.3 * (2.0 * t).sin(), 0.2 * t]
        })
        .collect();
    let corners: Vec<Config> = vec![
        vec![0.0, 0.0, 0.0, 0.0],
        vec![0.4, -0.2, 0.3, 0.1],
        vec![0.1, 0.5, -0.4, 0.6],
        vec![-0.5, 0.2, 0.2, -0.3],
        vec![-0.2, -0.4, 0.6, 0.2],
    ];
    let timing = TimingSettings::default();
    c.bench_function("time_scale_curve_61", |b| {
        b.iter(|| time_scale(&space, black_box(&curve), &limits, &timing).expect("timing"))
    });
    c.bench_function("time_scale_corners_5", |b| {
        b.iter(|| time_scale(&space, black_box(&corners), &limits, &timing).expect("timing"))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
