//! Where the clinic procedure's time goes: per step and motion, the seconds at each limit
//! (cable, stage, the mouth zone's tip cap, the near-face body cap), in ramps (speeding up,
//! braking, corners) and still, and the stops at rest between motions.
//! `cargo run --release -p swabplan-tasks --example duration_causes [SCENE]`.

use std::path::PathBuf;

use tasks::sequencer::{step_durations, SequenceOptions};
use tasks::Planner;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let scene = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenes/clinic.yaml"));
    let planner = Planner::load(&scene)?;
    let options = SequenceOptions::default();
    let procedure = planner.plan(&options).map_err(|f| f.error.to_string())?;
    let steps = step_durations(planner.scene(), planner.collision(), &options, &procedure)?;
    println!("step | motion | s | cable | stage | mouth zone | near face | ramp | still | bound mm | tip mm");
    let mut total = planner::timing::TimeByCause::default();
    let mut stops = 0;
    for s in &steps {
        for m in &s.motions {
            let c = &m.causes;
            println!(
                "{} {} | {} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.1} | {:.1}",
                s.step,
                s.kind,
                m.label,
                m.duration,
                c.cable_speed,
                c.stage_speed,
                c.zone_speed,
                c.face_speed,
                c.ramp,
                c.still,
                m.displacement_bound_mm,
                m.tip_travel_mm
            );
        }
        let c = &s.causes;
        println!(
            "{} {} | all {} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | |",
            s.step,
            s.kind,
            s.motions.len(),
            s.duration,
            c.cable_speed,
            c.stage_speed,
            c.zone_speed,
            c.face_speed,
            c.ramp,
            c.still
        );
        stops += s.motions.len();
        total.add(c);
    }
    let t = &total;
    println!(
        "total | {stops} motions from rest to rest | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | |",
        procedure.trajectory.duration(),
        t.cable_speed,
        t.stage_speed,
        t.zone_speed,
        t.face_speed,
        t.ramp,
        t.still
    );
    // The stage's travel per motion: its net change and its total variation (a detour when larger).
    println!("step | motion | stage from | to | travelled (mm)");
    for s in &procedure.steps {
        for p in &s.pieces {
            let stage: Vec<f64> = p.trajectory.configs.iter().filter_map(|q| q.last().copied()).collect();
            let travelled: f64 = stage.windows(2).map(|w| (w[1] - w[0]).abs()).sum();
            if let (Some(a), Some(b)) = (stage.first(), stage.last()) {
                if travelled > 1.0 {
                    println!("{} | {} | {a:.1} | {b:.1} | {travelled:.1}", s.plan.step.kind().name(), p.label);
                }
            }
        }
    }
    Ok(())
}
