//! Inverse kinematics on the 4-section cruciform robot: tool position, and tool position with a
//! 5° axis cone, over a fixed set of 64 reachable targets (FK of seeded random angles within
//! the limits). Each iteration solves the next target of the set, so the reported time is per
//! solve, averaged over the set.

use std::hint::black_box;
use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};
use kinematics::forward;
use kinematics::inverse::{solve, IkFrame, IkOptions, IkTarget};

/// SplitMix64: a fixed, dependency-free stream of uniform numbers in [0, 1).
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn targets(robot: &kinematics::Robot, with_axis: bool) -> Vec<IkTarget> {
    let mut rng = SplitMix(0x5EED_0001);
    (0..64)
        .map(|_| {
            let q: Vec<f64> = robot.sections().iter().map(|s| (2.0 * rng.next() - 1.0) * s.limit).collect();
            let f = forward::base_from_tool(robot, &q).expect("the cruciform robot has a tool");
            let t = IkTarget::position(f.translation.vector, IkFrame::Tool);
            if with_axis {
                t.with_axis(forward::z_axis(&f), 5f64.to_radians())
            } else {
                t
            }
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/robots/cruciform.yaml");
    let robot = kinematics::load_robot(&file).expect("cruciform robot file");
    let options = IkOptions::default();
    for (name, with_axis) in [("ik_position_cruciform", false), ("ik_position_axis5deg_cruciform", true)] {
        let set = targets(&robot, with_axis);
        // Every target of the set must be solved, or the timing would flatter failures.
        for (i, t) in set.iter().enumerate() {
            let s = solve(&robot, t, &options).unwrap_or_else(|e| panic!("{name}: target {i}: {e}"));
            assert!(s.position_error <= options.position_tolerance, "{name}: target {i}");
        }
        let mut next = 0;
        c.bench_function(name, |b| {
            b.iter(|| {
                let t = &set[next % set.len()];
                next += 1;
                black_box(solve(&robot, black_box(t), &options)).ok()
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
