//! Every public function taking angles refuses any number but one per section, instead of
//! walking the chain over fewer sections (or ignoring the extra angles) without a word.

mod support;

use kinematics::{cable_map, forward, KinematicsError};
use nalgebra::Isometry3;

/// Too few and too many angles for the 4-section robot, with the error each must give.
fn wrong_counts() -> Vec<(Vec<f64>, KinematicsError)> {
    [0, 1, 3, 5, 8].into_iter().map(|n| (vec![0.1; n], KinematicsError::AngleCount { expected: 4, got: n })).collect()
}

#[test]
fn forward_kinematics_refuses_a_wrong_number_of_angles() {
    let robot = support::cruciform();
    let tool = *robot.tip_from_tool().expect("the cruciform file defines a tool");
    for (angles, want) in wrong_counts() {
        let a = angles.as_slice();
        assert_eq!(forward::base_from_tip(&robot, a).err(), Some(want.clone()), "{} angles", a.len());
        assert_eq!(forward::base_from_tool(&robot, a).err(), Some(want.clone()));
        assert_eq!(forward::section_frames(&robot, a).err(), Some(want.clone()));
        assert_eq!(forward::backbone_point(&robot, a, 10.0).err(), Some(want.clone()));
        assert_eq!(forward::base_from_backbone(&robot, a, 10.0).err(), Some(want.clone()));
        assert_eq!(forward::point_jacobian(&robot, a, &tool).err(), Some(want.clone()));
    }
    // One per section is accepted by each.
    let a = [0.1; 4];
    assert!(forward::base_from_tip(&robot, &a).is_ok());
    assert!(forward::base_from_tool(&robot, &a).is_ok());
    assert_eq!(forward::section_frames(&robot, &a).map(|f| f.len()), Ok(4));
    assert!(forward::backbone_point(&robot, &a, 10.0).is_ok());
    assert!(forward::point_jacobian(&robot, &a, &Isometry3::identity()).is_ok());
}

#[test]
fn the_cable_map_refuses_a_wrong_number_of_angles() {
    let robot = support::cruciform();
    for (angles, want) in wrong_counts() {
        let a = angles.as_slice();
        // Cable 1 ends on section 1: its length needs only α1, but the call still wants all four.
        assert_eq!(cable_map::cable_length(&robot, a, 0).err(), Some(want.clone()), "{} angles", a.len());
        let mut out = vec![1.0; 3];
        assert_eq!(cable_map::cable_lengths_into(&robot, a, &mut out), Err(want.clone()));
        assert!(out.is_empty(), "a refused call leaves no stale lengths: {out:?}");
        assert_eq!(cable_map::cable_lengths(&robot, a).err(), Some(want.clone()));
        assert_eq!(cable_map::cable_deltas(&robot, a).err(), Some(want.clone()));
        assert_eq!(cable_map::cable_jacobian(&robot, a).err(), Some(want.clone()));
    }
    let a = [0.1; 4];
    assert_eq!(cable_map::cable_lengths(&robot, &a).map(|l| l.len()), Ok(8));
    assert!(cable_map::cable_jacobian(&robot, &a).is_ok());
}

#[test]
fn the_message_names_expected_and_given_counts() {
    let robot = support::cruciform();
    let e = forward::base_from_tip(&robot, &[1.0, 2.0, 3.0]).expect_err("3 angles for 4 sections");
    assert_eq!(e.to_string(), "expected 4 angles (one per section), got 3");
}

#[test]
fn a_robot_without_a_tool_has_no_tool_frame() {
    let unit = support::series_unit();
    assert_eq!(forward::base_from_tool(&unit, &[0.0, 0.0]), Err(KinematicsError::NoTool));
}
