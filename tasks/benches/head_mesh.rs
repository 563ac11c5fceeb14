//! Issue 15's scanned heads: the collision queries of the clinic robot, holding the swab in the
//! mouth (the middle of `sample`, the stroke's allowed contacts), against the head as a closed
//! mesh of about 1k, 10k, 100k and 200k triangles (the parametric head triangulated,
//! `HeadModel::triangulate`), and against the parametric head in the same run:
//! - `head_mesh/boolean/N`: `CollisionModel::in_collision` (target ≤ 10 µs at 200k);
//! - `head_mesh/clearance/N`: `CollisionModel::clearance` (target ≤ 60 µs at 200k; at most 2×
//!   from 10k to 200k).
//!
//! The mesh regions are not grown here (`mesh_error_mm` 0): the coarse meshes' errors are tens
//! of mm and would put the state in collision, which would time an early exit, not the query.
//! Each mesh's triangle count and measured error are printed on stderr.

use std::hint::black_box;
use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};
use planner::collision::SceneCollision;
use planner::geometry::Rig;
use planner::scene::{HeadModel, StepKind};
use tasks::sequencer::Phase;
use tasks::{Planner, SequenceOptions};

fn bench(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/clinic.yaml");
    let planner = Planner::load(&path).expect("clinic.yaml");
    let procedure = planner.plan(&SequenceOptions::default()).expect("the clinic procedure plans");
    let sampling: Vec<usize> = (0..procedure.schedule.rows.len())
        .filter(|&k| procedure.phase_at(procedure.period.seconds(k as u64)) == Some(Phase::Step(StepKind::Sample)))
        .collect();
    let row = &procedure.schedule.rows[sampling[sampling.len() / 2]];
    let (holding, allowed) = &procedure.phases[&Phase::Step(StepKind::Sample)];
    let scene = planner.scene();
    let clearance = scene.swab.tip_radius + scene.margin;
    let mut cases = vec![("parametric".to_string(), planner.collision().clone())];
    for target in [1_000usize, 10_000, 100_000, 200_000] {
        // Triangles grow as 1/spacing²: from a guess, one correction.
        let mut spacing = 3.0 * (255_000.0 / target as f64).sqrt();
        let mut t = HeadModel::triangulate(&scene.head.params, clearance, spacing).expect("triangulate");
        spacing *= (t.mesh.triangles.len() as f64 / target as f64).sqrt();
        t = HeadModel::triangulate(&scene.head.params, clearance, spacing).expect("triangulate");
        eprintln!(
            "head_mesh: {} triangles at {spacing:.2} mm spacing, error {} mm (excess {} mm)",
            t.mesh.triangles.len(),
            t.error_mm,
            t.excess_mm
        );
        let mut meshed = scene.clone();
        meshed.solids.retain(|s| s.rig != Rig::Head);
        meshed.solids.extend(scene.head.mesh_solids(&t.mesh, 0.0).expect("mesh solids"));
        cases.push((format!("{}k", target / 1000), SceneCollision::new(&meshed).expect("mesh world")));
    }
    for (name, collision) in &cases {
        let model = &collision.model;
        // A coarse mesh may have no triangle of a sampled region: its allowed contact goes.
        let present = |g: &str| model.world().group_index(g).is_some();
        let entries: Vec<_> = allowed.entries().iter().filter(|e| present(&e.group)).cloned().collect();
        if entries.len() < allowed.entries().len() {
            eprintln!("head_mesh {name}: a sampled region has no triangles; its allowed contact is left out");
        }
        let allowed = model.allowed_contacts(allowed.margin(), entries).expect("allowed");
        let state = model.state(&row.angles, row.stage.unwrap_or(0.0)).expect("state");
        let swab = holding.part(collision);
        let c0 = model.clearance(&state, swab, &allowed);
        eprintln!(
            "head_mesh {name}: clearance {:.3} mm ({:?}), allowed slack {:.3} mm, in collision {}",
            c0.distance,
            c0.closest,
            c0.allowed_slack,
            model.in_collision(&state, swab, &allowed)
        );
        c.bench_function(&format!("head_mesh/boolean/{name}"), |b| {
            b.iter(|| black_box(model.in_collision(black_box(&state), swab, &allowed)))
        });
        c.bench_function(&format!("head_mesh/clearance/{name}"), |b| {
            b.iter(|| black_box(model.clearance(black_box(&state), swab, &allowed)))
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(50);
    targets = bench
}
criterion_main!(benches);
