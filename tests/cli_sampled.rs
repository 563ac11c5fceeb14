//! Per step `sampled` (issue 14): whether the sampling planner's random samples made any of a
//! step's motions, and so whether the seed can change it. On the clinic scene every motion is
//! guided or a proven straight connection: no step samples and a different seed gives the same
//! steps. Around the ball of Fig. 10b the free motions must sample, and another seed changes
//! them.

mod support;

use serde_json::Value;
use support::swabplan;

/// The steps of `dry-run SCENE --json --seed SEED`.
fn steps(scene: &str, seed: &str) -> Vec<Value> {
    let out = swabplan(&["dry-run", scene, "--json", "--seed", seed]);
    assert_eq!(out.status.code(), Some(0), "{scene} seed {seed}: {}", String::from_utf8_lossy(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    assert_eq!(v["seed"], seed.parse::<u64>().unwrap());
    v["steps"].as_array().expect("steps").clone()
}

#[test]
fn the_clinic_steps_sample_nothing_and_do_not_depend_on_the_seed() {
    let (a, b) = std::thread::scope(|s| {
        let a = s.spawn(|| steps("scenes/clinic.yaml", "0"));
        let b = s.spawn(|| steps("scenes/clinic.yaml", "5"));
        (a.join().expect("seed 0"), b.join().expect("seed 5"))
    });
    let names: Vec<&str> = a.iter().map(|s| s["step"].as_str().unwrap()).collect();
    assert_eq!(names, ["grasp", "insert", "sample", "retract", "tube", "break", "release", "park"]);
    for s in &a {
        assert_eq!(s["sampled"], false, "{}: every motion guided or a straight connection", s["step"]);
    }
    // The evidence that `sampled: false` is true: another seed changes nothing at all.
    assert_eq!(a, b, "seed 5 plans the clinic exactly as seed 0");
}

#[test]
fn around_the_ball_the_free_motions_sample_and_another_seed_changes_them() {
    let scene = "scenes/regression/ball_fig10b.yaml";
    let (a, b) = std::thread::scope(|s| {
        let a = s.spawn(|| steps(scene, "0"));
        let b = s.spawn(|| steps(scene, "5"));
        (a.join().expect("seed 0"), b.join().expect("seed 5"))
    });
    assert_eq!(a.len(), 2, "move and park");
    for s in a.iter().chain(&b) {
        assert_eq!(s["result"], "ok", "{s}");
        // The straight crossing is blocked by the ball (its header comment): only samples get round.
        assert_eq!(s["sampled"], true, "{}: the ball blocks the straight connection", s["step"]);
    }
    for (x, y) in a.iter().zip(&b) {
        assert_ne!(
            x["displacement_bound_mm"], y["displacement_bound_mm"],
            "{}: another seed, another sampled path",
            x["step"]
        );
    }
}
