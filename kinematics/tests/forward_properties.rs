//! Properties of the forward kinematics over random configurations.

mod support;

use kinematics::forward;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn point_jacobian_matches_central_differences(q in prop::array::uniform4(-1.48f64..1.48), off in prop::array::uniform3(-30.0f64..30.0)) {
        let robot = support::cruciform();
        let tip_from_point = Isometry3::from_parts(Translation3::new(off[0], off[1], off[2] + 15.0), UnitQuaternion::from_euler_angles(0.3, -0.2, 0.1));
        let jac = forward::point_jacobian(&robot, &q, &tip_from_point).unwrap();
        let h = 1e-6;
        for j in 0..4 {
            let mut qp = q;
            let mut qm = q;
            qp[j] += h;
            qm[j] -= h;
            let fp = forward::base_from_tip(&robot, &qp).unwrap() * tip_from_point;
            let fm = forward::base_from_tip(&robot, &qm).unwrap() * tip_from_point;
            let dp = (fp.translation.vector - fm.translation.vector) / (2.0 * h);
            let du = (fp.rotation * Vector3::z() - fm.rotation * Vector3::z()) / (2.0 * h);
            prop_assert!((jac.position.column(j) - dp).norm() < 1e-5, "position column {}", j);
            prop_assert!((jac.axis.column(j) - du).norm() < 1e-7, "axis column {}", j);
        }
    }

    #[test]
    fn the_tip_is_never_farther_than_the_straight_length(q in prop::array::uniform4(-1.48f64..1.48)) {
        // A chord is never longer than its arc, so |tip| ≤ 248 mm, with equality only straight.
        let robot = support::cruciform();
        let tip = forward::base_from_tip(&robot, &q).unwrap();
        prop_assert!(tip.translation.vector.norm() <= robot.straight_length() + 1e-9);
        prop_assert!((tip.rotation.norm() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn section_frames_chain_to_the_tip_and_backbone_ends_there(q in prop::array::uniform4(-1.48f64..1.48)) {
        let robot = support::cruciform();
        let frames = forward::section_frames(&robot, &q).unwrap();
        let tip = forward::base_from_tip(&robot, &q).unwrap();
        prop_assert!((frames[3].base_from_end.translation.vector - tip.translation.vector).norm() < 1e-9);
        let end = forward::backbone_point(&robot, &q, robot.straight_length()).unwrap();
        prop_assert!((end.coords - tip.translation.vector).norm() < 1e-9);
        for w in frames.windows(2) {
            prop_assert!((w[0].base_from_end.translation.vector - w[1].base_from_start.translation.vector).norm() < 1e-12);
        }
    }

    #[test]
    fn backbone_is_parameterised_by_arc_length(q in prop::array::uniform4(-1.48f64..1.48), s in 0.0f64..247.0) {
        // Unit speed along the backbone: |dp/ds| = 1 everywhere, including connectors.
        let robot = support::cruciform();
        let h = 1e-5;
        let a = forward::backbone_point(&robot, &q, s).unwrap();
        let b = forward::backbone_point(&robot, &q, s + h).unwrap();
        prop_assert!(((b - a).norm() / h - 1.0).abs() < 1e-4);
    }
}

#[test]
fn an_angle_of_each_section_bends_in_its_plane() {
    // Section planes 0°, 90°, 0°, 90°: bending one section alone keeps the tip in that
    // section's plane through the base axis (the chain before it being straight).
    let robot = support::cruciform();
    for j in 0..4 {
        let mut q = [0.0; 4];
        q[j] = 0.8;
        let tip = forward::base_from_tip(&robot, &q).unwrap().translation.vector;
        let plane = robot.sections()[j].plane;
        let normal = Vector3::new(-plane.sin(), plane.cos(), 0.0);
        assert!(tip.dot(&normal).abs() < 1e-9, "section {}", j + 1);
        assert!(tip.dot(&Vector3::new(plane.cos(), plane.sin(), 0.0)) > 1.0);
    }
}
