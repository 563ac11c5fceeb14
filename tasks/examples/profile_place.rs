//! `place` per sweep patient, for profilers and for where the time goes: for each of the clinic
//! sweep's patients FROM..TO (seed 0), the time to build the patient's planner, the placement
//! search (candidates tried) and, at the placement found, each step of one more plan there.
//! `cargo run --release -p swabplan-tasks --example profile_place -- FROM TO [wide]`.

use std::path::Path;
use std::time::Instant;

use planner::scene::load_scene;
use tasks::sweep::{patients_in, variant, Spread};
use tasks::{placement, Planner, SequenceOptions};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let from: usize = args.first().and_then(|s| s.parse().ok()).unwrap_or(0);
    let to: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(from + 10);
    let spread = if args.get(2).map(String::as_str) == Some("wide") { Spread::Wide } else { Spread::Clinic };
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/clinic.yaml");
    let scene = load_scene(&path).expect("clinic.yaml");
    let options = SequenceOptions::default();
    let mut totals = Vec::new();
    println!("patient,build_ms,place_ms,tried,placed,steps_ms");
    for patient in patients_in(0, to, spread).iter().skip(from) {
        let t0 = Instant::now();
        let mut planner = Planner::from_scene(variant::apply(&scene, patient).expect("variant")).expect("planner");
        let build = t0.elapsed();
        let t1 = Instant::now();
        let placed = placement::place(&mut planner, &options);
        let search = t1.elapsed();
        let (tried, ok) = match &placed {
            Ok(p) => (p.tried.len(), true),
            Err(placement::PlacementError::NoPlacement { tried, .. }) => (tried.len(), false),
            Err(_) => (0, false),
        };
        let mut steps = Vec::new();
        if ok {
            let mut last = Instant::now();
            let _ = planner.plan_with_progress(&options, &mut |p| {
                let now = Instant::now();
                if p.index > 1 {
                    steps.push(format!("{:.0}", (now - last).as_secs_f64() * 1e3));
                }
                last = now;
            });
            steps.push(format!("{:.0}", last.elapsed().as_secs_f64() * 1e3));
        }
        let ms = |d: std::time::Duration| d.as_secs_f64() * 1e3;
        println!("{},{:.0},{:.0},{tried},{ok},{}", patient.index, ms(build), ms(search), steps.join(" "));
        totals.push(ms(build) + ms(search));
    }
    totals.sort_by(f64::total_cmp);
    if !totals.is_empty() {
        eprintln!("build + place: median {:.0} ms over {} patients", totals[totals.len() / 2], totals.len());
    }
}
