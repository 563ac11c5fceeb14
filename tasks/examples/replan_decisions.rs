//! Answers head updates on the clinic plan and prints each decision, its reason and how long it
//! took: the head moved by plain amounts at times in each step.
//!
//! `cargo run --release -p swabplan-tasks --example replan_decisions [scan FROM TO]` (`scan`: the
//! insertion every 0.02 s, the head 60 or 40 mm nearer)

use std::time::Instant;

use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use planner::scene::PoseUncertainty;
use tasks::replan::ReplanSettings;
use tasks::{Planner, SequenceOptions};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/../scenes/clinic.yaml");
    let planner = Planner::load(scene)?;
    let procedure = planner.plan(&SequenceOptions::default()).map_err(|f| f.error)?;
    let home = *planner.head_pose();
    let cases: [(&str, f64, [f64; 3], f64); 8] = [
        ("still, grasp", 1.0, [0.0, 0.0, 0.0], 0.0),
        ("still, insert approach", 8.0, [0.0, 0.0, 0.0], 0.0),
        ("still, in the mouth (sample)", 16.0, [0.0, 0.0, 0.0], 0.0),
        ("40 mm out, insert approach", 8.0, [40.0, 0.0, 0.0], 0.0),
        ("10 mm left, insert approach", 8.0, [0.0, 10.0, 0.0], 0.0),
        ("3 mm left, in the mouth", 16.0, [0.0, 3.0, 0.0], 0.0),
        ("5 deg yaw, in the mouth", 16.0, [0.0, 0.0, 0.0], 5.0),
        ("10 mm up, tube", 33.0, [0.0, 0.0, 10.0], 0.0),
    ];
    if std::env::args().nth(1).as_deref() == Some("scan") {
        let (a, b) = procedure.step_interval(2).expect("insert");
        println!("insert {a}..{b}, sample {:?}", procedure.step_interval(3));
        let settings = ReplanSettings::default();
        let mut t = std::env::args().nth(2).and_then(|s| s.parse().ok()).unwrap_or(a);
        while t < std::env::args().nth(3).and_then(|s| s.parse().ok()).unwrap_or(b) {
            for d in [[60.0, 0.0, 0.0], [40.0, 0.0, 0.0]] {
                let mut p = planner.clone();
                let t0 = Instant::now();
                let r = p.replan(&procedure, t, home * Translation3::new(d[0], d[1], d[2]), &settings);
                let ms = t0.elapsed().as_secs_f64() * 1e3;
                match r {
                    Ok(r) => println!("{t:.2} {d:?}: {} {ms:.1} ms — {}", r.decision, r.reason()),
                    Err(e) => println!("{t:.2} {d:?}: error {ms:.1} ms — {e}"),
                }
            }
            t += 0.02;
        }
        return Ok(());
    }
    for small in [false, true] {
        let settings = ReplanSettings {
            uncertainty: small.then(PoseUncertainty::exact),
            head_speed: if small { 0.0 } else { 30.0 },
            ..ReplanSettings::default()
        };
        println!("--- uncertainty {}", if small { "none, head still" } else { "scene default, 30 mm/s, 43 ms" });
        for (name, at, d, yaw) in cases {
            let mut p = planner.clone();
            let moved = home
                * Isometry3::from_parts(
                    Translation3::new(d[0], d[1], d[2]),
                    UnitQuaternion::from_euler_angles(0.0, 0.0, yaw.to_radians()),
                );
            let t0 = Instant::now();
            let r = p.replan(&procedure, at, moved, &settings);
            let ms = t0.elapsed().as_secs_f64() * 1e3;
            match r {
                Ok(r) => println!("{name} @ {at}: {} in {ms:.1} ms — {}", r.decision, r.reason()),
                Err(e) => println!("{name} @ {at}: error in {ms:.1} ms — {e}"),
            }
        }
    }
    Ok(())
}
