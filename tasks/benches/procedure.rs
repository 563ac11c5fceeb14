//! The whole clinic procedure planned, smoothed and time scaled (`plan_procedure`), as `run`
//! does it, without writing files.

use std::hint::black_box;
use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};
use planner::collision::SceneCollision;
use tasks::sequencer::{plan_procedure, SequenceOptions};

fn bench(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/clinic.yaml");
    let scene = planner::scene::load_scene(&path).expect("clinic.yaml");
    let collision = SceneCollision::new(&scene).expect("collision model");
    let options = SequenceOptions::default();
    // The procedure must succeed before it is timed.
    plan_procedure(&scene, &collision, &options, &mut |_, _, _| {}).expect("the clinic procedure plans");
    let mut group = c.benchmark_group("clinic");
    group.sample_size(10);
    group.bench_function("whole_procedure", |b| {
        b.iter(|| plan_procedure(black_box(&scene), &collision, &options, &mut |_, _, _| {}).is_ok())
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
