//! The swab tip's travel on the clinic scene (robot on its insertion stage): a stage-only
//! motion of the straight robot moves the held swab's tip, and the tool's origin, by exactly the
//! stage distance; a motion out and back travels twice.

use std::path::Path;

use planner::collision::SceneCollision;
use planner::pipeline::tip_travel_mm;
use planner::scene::load_scene;

#[test]
fn a_stage_only_motion_of_the_straight_robot_moves_the_tip_by_the_stage_distance() {
    let scene = load_scene(Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/clinic.yaml")).expect("clinic");
    let collision = SceneCollision::new(&scene).expect("collision model");
    assert!(scene.stage.is_some(), "the clinic robot is on a stage");
    let path = vec![vec![0.0, 0.0, 0.0, 0.0, 0.0], vec![0.0, 0.0, 0.0, 0.0, 70.0]];
    for held in [None, Some(&collision.swab)] {
        let got = tip_travel_mm(&scene, held, &path).unwrap();
        assert!((got - 70.0).abs() < 1e-9, "held {}: {got}", held.is_some());
    }
    let back = vec![vec![0.0; 5], vec![0.0, 0.0, 0.0, 0.0, 70.0], vec![0.0, 0.0, 0.0, 0.0, 20.0]];
    assert!((tip_travel_mm(&scene, Some(&collision.swab), &back).unwrap() - 120.0).abs() < 1e-9);
}

#[test]
fn bending_moves_the_swab_tip_further_than_the_tool() {
    // The held swab reaches past the tool: a bend of section 1 sweeps it on a longer arc.
    let scene = load_scene(Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/clinic.yaml")).expect("clinic");
    let collision = SceneCollision::new(&scene).expect("collision model");
    let path = vec![vec![0.0; 5], vec![0.5, 0.0, 0.0, 0.0, 0.0]];
    let tool = tip_travel_mm(&scene, None, &path).unwrap();
    let swab = tip_travel_mm(&scene, Some(&collision.swab), &path).unwrap();
    assert!(tool > 0.0 && swab > tool, "tool {tool} mm, swab tip {swab} mm");
}
