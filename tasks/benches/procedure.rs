//! The whole clinic procedure planned, smoothed and time scaled (`Planner::plan`), as `run`
//! does it, without writing files, with and without the speed rule near the face; and what
//! moving the head costs against building a planner.

use std::hint::black_box;
use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{Isometry3, Translation3};
use tasks::{Planner, SequenceOptions};

fn bench(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/clinic.yaml");
    let planner = Planner::load(&path).expect("clinic.yaml");
    let options = SequenceOptions::default();
    // The procedure must succeed before it is timed.
    planner.plan(&options).expect("the clinic procedure plans");
    let mut group = c.benchmark_group("clinic");
    group.sample_size(10);
    group.bench_function("whole_procedure", |b| b.iter(|| black_box(&planner).plan(&options).is_ok()));
    // What the speed rule near the face costs in planning time (its cost in the procedure's
    // duration: `examples/near_face_cost.rs`).
    let off = SequenceOptions { near_face: None, ..SequenceOptions::default() };
    group.bench_function("whole_procedure_without_near_face", |b| b.iter(|| black_box(&planner).plan(&off).is_ok()));
    group.finish();

    let mut group = c.benchmark_group("rigs");
    let scene = planner.layout().clone();
    group.bench_function("build_planner", |b| b.iter(|| Planner::from_scene(black_box(scene.clone())).is_ok()));
    let mut moved = planner.clone();
    let home = *planner.head_pose();
    let mut k = 0u32;
    group.bench_function("set_head_pose", |b| {
        b.iter(|| {
            k += 1;
            let shift = Isometry3::from_parts(Translation3::new(0.0, f64::from(k % 7), 0.0), Default::default());
            moved.set_head_pose(shift * home).is_ok()
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
