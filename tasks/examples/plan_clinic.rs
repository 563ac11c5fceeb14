//! Plans the clinic scene's whole procedure and writes its cable-length schedule, the way a
//! controller would: build the planner once, plan, hand the schedule on.
//!
//! `cargo run --release -p swabplan-tasks --example plan_clinic -- OUT.csv [SCENE.yaml]`
//! (default scene: `scenes/clinic.yaml`; default output: `plan_clinic.csv` in the system's
//! temporary folder). Prints the duration and the row count.

use std::path::PathBuf;
use std::process::ExitCode;

use tasks::{Planner, SequenceOptions};

fn main() -> ExitCode {
    let mut args = std::env::args_os().skip(1);
    let out = args.next().map_or_else(|| std::env::temp_dir().join("plan_clinic.csv"), PathBuf::from);
    let scene = args
        .next()
        .map_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenes/clinic.yaml"), PathBuf::from);

    // Built once: the scene, its collision world and the robot on its platform.
    let planner = match Planner::load(&scene) {
        Ok(p) => p,
        Err(e) => {
            eprintln!("plan_clinic: {}: {e}", scene.display());
            return ExitCode::from(2);
        }
    };
    let options = SequenceOptions::default();
    let procedure = match planner.plan_with_progress(&options, &mut |p| {
        eprintln!("plan_clinic: [{}/{}] {}", p.index, p.count, p.kind);
    }) {
        Ok(p) => p,
        Err(f) => {
            eprintln!("plan_clinic: no procedure: {}", f.error);
            return ExitCode::from(3);
        }
    };
    // Written under a temporary name and renamed: a reader never sees half a schedule.
    if let Err(e) = procedure.schedule.write_csv(&out) {
        eprintln!("plan_clinic: {}: {e}", out.display());
        return ExitCode::FAILURE;
    }
    println!(
        "{}: {:.3} s, {} rows, written to {}",
        scene.display(),
        procedure.schedule.duration(),
        procedure.schedule.rows.len(),
        out.display()
    );
    ExitCode::SUCCESS
}
