//! What the speed rule near the face costs: each scene's procedure planned with the rule and
//! without it (`SequenceOptions::near_face = None`), in one run, both checked by the independent
//! validator with the rule: duration with and without, the difference, the validator's peak
//! speed near the face and how many `face_speed` violations the plan without the rule has.
//! `cargo run --release -p swabplan-tasks --example near_face_cost [SCENE...]` (default: the
//! clinic and the yaw_left_20 variant).

use std::path::PathBuf;

use tasks::sequencer::{Procedure, SequenceOptions};
use tasks::validate::{validate_with_plan, ValidateOptions, ValidationReport, ViolationKind};
use tasks::Planner;

fn check(planner: &Planner, procedure: &Procedure) -> Result<ValidationReport, Box<dyn std::error::Error>> {
    let options = ValidateOptions::default();
    Ok(validate_with_plan(planner.scene(), planner.collision(), procedure, &procedure.schedule, &options)?)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut scenes: Vec<PathBuf> = std::env::args().skip(1).map(PathBuf::from).collect();
    if scenes.is_empty() {
        scenes = vec![root.join("scenes/clinic.yaml"), root.join("scenes/variants/yaw_left_20.yaml")];
    }
    println!("scene | with rule (s) | without (s) | cost (s) | peak near face with / without (mm/s at the cap) | face_speed violations without");
    for scene in &scenes {
        let planner = Planner::load(scene)?;
        let with = planner.plan(&SequenceOptions::default()).map_err(|f| f.error.to_string())?;
        let off = SequenceOptions { near_face: None, ..SequenceOptions::default() };
        let without = planner.plan(&off).map_err(|f| f.error.to_string())?;
        let (a, b) = (check(&planner, &with)?, check(&planner, &without)?);
        let peak = |r: &ValidationReport| {
            r.summary.peak_face_speed.as_ref().map_or("-".into(), |p| format!("{:.1} at {:.1}", p.value, p.limit))
        };
        let violations = b.violations.iter().filter(|v| v.kind == ViolationKind::FaceSpeed).count();
        let name = scene.file_stem().map_or_else(String::new, |s| s.to_string_lossy().into_owned());
        let (d1, d0) = (with.schedule.duration(), without.schedule.duration());
        println!(
            "{name} | {d1:.2} | {d0:.2} | {:+.2} | {} / {} | {violations} (valid with the rule: {})",
            d1 - d0,
            peak(&a),
            peak(&b),
            a.valid
        );
    }
    Ok(())
}
