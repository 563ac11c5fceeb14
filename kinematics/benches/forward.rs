//! Forward kinematics and the cable map on the shipped 4-section robot.

use std::hint::black_box;
use std::path::PathBuf;

use criterion::{criterion_group, criterion_main, Criterion};
use kinematics::{cable_map, forward};

fn configurations() -> Vec<[f64; 4]> {
    // A fixed spread over the angle range (no RNG needed for a benchmark input).
    (0..64)
        .map(|k| {
            let t = k as f64 / 64.0;
            let lim = 85f64.to_radians();
            [lim * (6.1 * t).sin(), lim * (3.7 * t + 1.0).cos(), lim * (9.3 * t).sin(), -lim * (2.3 * t).cos()]
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenes/robots/cruciform.yaml");
    let robot = kinematics::load_robot(&path).expect("cruciform.yaml");
    let qs = configurations();
    let mut lengths = Vec::with_capacity(8);
    let mut i = 0;
    c.bench_function("fk_tip_and_8_cables", |b| {
        b.iter(|| {
            let q = &qs[i % qs.len()];
            i += 1;
            let tip = forward::base_from_tip(&robot, black_box(q)).unwrap();
            cable_map::cable_lengths_into(&robot, black_box(q), &mut lengths).unwrap();
            black_box((tip, lengths[7]))
        })
    });
    c.bench_function("fk_tip_only", |b| b.iter(|| forward::base_from_tip(&robot, black_box(&qs[3])).unwrap()));
    c.bench_function("cable_lengths_8", |b| {
        b.iter(|| {
            cable_map::cable_lengths_into(&robot, black_box(&qs[5]), &mut lengths).unwrap();
            black_box(lengths[7])
        })
    });
    c.bench_function("point_jacobian", |b| {
        let tool = *robot.tip_from_tool().expect("tool");
        b.iter(|| forward::point_jacobian(&robot, black_box(&qs[7]), &tool).unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
