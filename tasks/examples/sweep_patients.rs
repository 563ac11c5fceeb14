//! Prints a sweep's patients as CSV (index, sex, anatomy, pose changes), so a sweep's failures
//! (their `variants`) can be tabulated by the patient's pose:
//! `cargo run --release -p swabplan-tasks --example sweep_patients -- SEED N [clinic|wide]`.

use tasks::sweep::{patients_in, Spread};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let seed: u64 = args.first().and_then(|s| s.parse().ok()).unwrap_or(0);
    let n: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(1000);
    let spread = if args.get(2).map(String::as_str) == Some("wide") { Spread::Wide } else { Spread::Clinic };
    println!("index,sex,head_length,head_breadth,mouth_opening,oral_depth,delta_pitch_deg,delta_yaw_deg,dx,dy,dz");
    for p in patients_in(seed, n, spread) {
        println!(
            "{},{:?},{:.3},{:.3},{:.3},{:.3},{:.3},{:.3},{:.3},{:.3},{:.3}",
            p.index,
            p.sex,
            p.head_length,
            p.head_breadth,
            p.mouth_opening,
            p.oral_depth,
            p.delta_pitch_deg,
            p.delta_yaw_deg,
            p.offset[0],
            p.offset[1],
            p.offset[2]
        );
    }
}
