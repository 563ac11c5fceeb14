//! Prints a sweep's patients as CSV (index, sex, anatomy, pose changes), so a sweep's failures
//! (their `variants`) can be tabulated by the patient's pose:
//! `cargo run --release -p swabplan-tasks --example sweep_patients -- SEED N [clinic|wide]`.
//!
//! With `head SCENE SEED INDEX [clinic|wide]` it prints patient INDEX of that sweep on SCENE as
//! a measured head file (`--head FILE`), so one patient of a sweep can be planned, placed and
//! looked at on its own: `swabplan place SCENE --head FILE`.

use tasks::sweep::variant::head_params;
use tasks::sweep::{Patient, Spread};

fn spread(arg: Option<&String>) -> Spread {
    if arg.map(String::as_str) == Some("wide") {
        Spread::Wide
    } else {
        Spread::Clinic
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.first().map(String::as_str) == Some("head") {
        let scene_path = args.get(1).ok_or("usage: head SCENE SEED INDEX [clinic|wide]")?;
        let seed: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(0);
        let index: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(0);
        let scene = planner::scene::load_scene(std::path::Path::new(scene_path))?;
        let p = Patient::sample_in(seed, index, spread(args.get(4)));
        print!("{}", head_file(&head_params(&scene.head.params, &p), &p));
        return Ok(());
    }
    let seed: u64 = args.first().and_then(|s| s.parse().ok()).unwrap_or(0);
    let n: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(1000);
    println!("index,sex,head_length,head_breadth,mouth_opening,oral_depth,delta_pitch_deg,delta_yaw_deg,dx,dy,dz");
    for i in 0..n {
        let p = Patient::sample_in(seed, i, spread(args.get(2)));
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
    Ok(())
}

/// The head block's fields a patient changes, as a head file (full precision: the file plans
/// the same head as the sweep).
fn head_file(h: &planner::scene::head::HeadFile, p: &Patient) -> String {
    let pos = h.pose.position.map_or([0.0; 3], |v| [v.0[0].0, v.0[1].0, v.0[2].0]);
    let rpy = h.pose.rpy_deg.map_or([0.0; 3], |v| [v.0[0].0, v.0[1].0, v.0[2].0]);
    format!(
        "# Sweep patient {} ({:?}): pitch {:+.3} deg, yaw {:+.3} deg, moved [{:.3}, {:.3}, {:.3}] mm\n\
         pose:\n  position: [{:?}, {:?}, {:?}]\n  rpy_deg: [{:?}, {:?}, {:?}]\n\
         pitch_deg: {:?}\nyaw_deg: {:?}\n\
         size: {{ length: {:?}, breadth: {:?}, height: {:?}, chin_height: {:?} }}\n\
         mouth: {{ height: {:?} }}\noral_depth: {:?}\n\
         hard_palate: {{ length: {:?} }}\nsoft_palate: {{ length: {:?} }}\n",
        p.index,
        p.sex,
        p.delta_pitch_deg,
        p.delta_yaw_deg,
        p.offset[0],
        p.offset[1],
        p.offset[2],
        pos[0],
        pos[1],
        pos[2],
        rpy[0],
        rpy[1],
        rpy[2],
        h.pitch_deg.0,
        h.yaw_deg.0,
        h.size.length.0,
        h.size.breadth.0,
        h.size.height.0,
        h.size.chin_height.0,
        h.mouth.height.0,
        h.oral_depth.0,
        h.hard_palate.length.0,
        h.soft_palate.length.0,
    )
}
