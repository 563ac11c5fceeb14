//! Every head variant under scenes/variants/: insert, sample and retract, starting with the swab
//! held at the scene's start (so that the variant's head, not the grasp, is what is tested),
//! either succeed with certified motions or fail with a clear named reason.

use planner::collision::SceneCollision;
use planner::scene::load_scene;
use planner::scene::task::Step;
use tasks::guided::GuideOptions;
use tasks::steps::{plan_step, Context, Holding, Progress, StepError};

const VARIANTS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../scenes/variants");

/// The outcome of insert, sample, retract on a variant: Ok, or the failing step.
fn run(name: &str) -> Result<(), StepError> {
    let scene = load_scene(format!("{VARIANTS}/{name}.yaml")).unwrap_or_else(|e| panic!("{e}"));
    let col = SceneCollision::new(&scene).expect("collision model");
    let ctx = Context::new(&scene, &col, GuideOptions::default()).expect("context");
    let start = col.start_state(&scene).expect("start");
    let mut p = Progress { state: start, holding: Holding::Swab, insertion: None };
    let steps: &[Step] = &scene.task;
    for (i, s) in steps.iter().enumerate() {
        if matches!(s, Step::Insert(_) | Step::Sample(_) | Step::Retract) {
            let plan = plan_step(&ctx, &mut p, i + 1, s)?;
            for seg in &plan.segments {
                assert!(seg.certificate.motions + 1 == seg.states.len(), "{name}: {} not wholly certified", seg.label);
            }
        }
    }
    Ok(())
}

#[test]
fn every_variant_succeeds_or_names_its_reason() {
    let expected: [(&str, Option<&[&str]>); 9] = [
        ("depth_78", None),
        ("depth_100", None),
        ("mouth_36", None),
        ("mouth_70", None),
        ("pitch_up_15", None),
        // Chin down: the scene's base is re-aimed along this head's corridor (rising 11.53°).
        ("pitch_down_15", None),
        // Face turned 20° either way: the corridor 20° off the stage in the horizontal plane.
        // Pins the entry-pose choice: the IK branch nearest the current state runs section 3
        // into its limit 30 mm into the corridor; another branch follows it to the wall.
        ("yaw_left_20", None),
        ("yaw_right_20", None),
        // No stage: the straight robot already holds the tip 50 mm inside the mouth, and with the
        // base fixed no bending holds the swab on the corridor at another depth (4 bending angles
        // against 4 constraints: tip on the line, axis along it), so no layout can insert.
        ("no_stage", Some(&["step 2 (`insert`)", "out of reach without a stage"])),
    ];
    let mut report = Vec::new();
    for (name, want) in expected {
        let got = run(name).map_err(|e| e.to_string());
        report.push(format!("{name}: {}", got.as_ref().map_or_else(|e| e.clone(), |_| "ok".into())));
        match (want, &got) {
            (None, Ok(())) => {}
            (Some(parts), Err(msg)) => {
                for part in parts {
                    assert!(msg.contains(part), "{name}: {msg:?} should say {part:?}");
                }
            }
            _ => panic!("{name}: expected {}, got {got:?}", if want.is_none() { "success" } else { "a failure" }),
        }
    }
    // The outcomes, for the record (cargo test -- --nocapture).
    for line in report {
        println!("{line}");
    }
}

#[test]
fn without_a_stage_the_corridor_cannot_be_followed_deeper_by_bending() {
    use tasks::guided::{line, AxisRule, GuidedError};
    let scene = load_scene(format!("{VARIANTS}/no_stage.yaml")).unwrap_or_else(|e| panic!("{e}"));
    let col = SceneCollision::new(&scene).expect("collision model");
    let ctx = Context::new(&scene, &col, GuideOptions::default()).expect("context");
    assert!(!ctx.guide.has_stage());
    let start = col.start_state(&scene).expect("start");
    let lm = &scene.head.landmarks;
    let here = ctx.here(&ctx.swab_tip(), &start);
    let depth = (here.point - lm.mouth_centre).dot(&lm.corridor_direction);
    assert!((depth - 50.0).abs() < 1.0, "the straight robot holds the tip {depth:.1} mm inside");
    let path = line(here.point, lm.corridor_point(90.0), AxisRule::Fixed(lm.corridor_direction), 1.0);
    match ctx.guide.follow(&ctx.swab_tip(), &start, &path) {
        Err(e @ GuidedError::OffPath { .. }) => {
            let msg = e.to_string();
            assert!(msg.contains("no insertion stage") && msg.contains("waypoint 2 of"), "{msg}");
        }
        other => panic!("expected the corridor to be unfollowable, got {other:?}"),
    }
}
