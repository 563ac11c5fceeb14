//! The clinic layout is feasible, roughly, by the robot's forward kinematics: the tool reaches
//! above the holder with the swab standing in it, the straight robot on its stage carries the
//! swab along the mouth corridor, and the tool can hold the swab on the tube's axis and lower
//! it until the break point reaches the rim. (The motions themselves are planned and tested in
//! the tasks crate.)

mod support;

use nalgebra::{Isometry3, Point3, Vector3};
use planner::scene::{load_scene, Scene};
use support::{clinic_path, nearest};

fn clinic() -> Scene {
    load_scene(clinic_path()).unwrap_or_else(|e| panic!("{e}"))
}

fn world_from_swab(s: &Scene, angles_deg: [f64; 4], stage: f64) -> Isometry3<f64> {
    let a: Vec<f64> = angles_deg.iter().map(|d| d.to_radians()).collect();
    s.robot.check_angles(&a).expect("within limits");
    let base_from_tool = kinematics::forward::base_from_tool(&s.robot, &a).expect("tool");
    s.world_from_base_at(stage) * base_from_tool * s.swab.tool_from_swab
}

fn z(frame: &Isometry3<f64>) -> Vector3<f64> {
    frame.rotation * Vector3::z()
}

fn in_travel(s: &Scene, stage: f64) -> bool {
    let t = s.stage.as_ref().expect("clinic has a stage").travel;
    (t[0]..=t[1]).contains(&stage)
}

#[test]
fn start_is_within_limits_and_clear() {
    let s = clinic();
    s.robot.check_angles(&s.start).expect("start within limits");
    // The straight robot's backbone at the start keeps the margin plus its radius from everything.
    let radius = s.robot.max_body_radius();
    for i in 0..=50 {
        let len = s.robot.straight_length() * f64::from(i) / 50.0;
        let p =
            s.world_from_base_at(s.start_stage) * kinematics::forward::backbone_point(&s.robot, &s.start, len).unwrap();
        let (d, w) = nearest(&s.solids, &p);
        assert!(d > radius + s.margin, "backbone at {len:.0} mm is {d:.1} mm from {:?}", w.map(|w| &w.name));
    }
}

#[test]
fn tool_reaches_the_swab_in_its_holder() {
    let s = clinic();
    let at = world_from_swab(&s, [58.27, 0.0, 18.27, 0.0], 70.0);
    let want = s.holder.world_from_swab;
    let off = (at.translation.vector - want.translation.vector).norm();
    let tilt = z(&at).angle(&z(&want)).to_degrees();
    assert!(off < 1.0 && tilt < 0.5, "grip pose off by {off:.2} mm, {tilt:.2} deg");
    assert!(in_travel(&s, 70.0));
}

#[test]
fn straight_robot_on_the_stage_follows_the_mouth_corridor() {
    let s = clinic();
    let lm = &s.head.landmarks;
    let straight = [0.0; 4];
    // The swab's axis is the corridor's axis.
    let swab = world_from_swab(&s, straight, 0.0);
    let angle = z(&swab).angle(&lm.corridor_direction).to_degrees();
    assert!(angle < 0.2, "swab axis {angle:.3} deg off the corridor");
    // The stage position that puts the tip at the mouth centre, then at the wall.
    let tip0 = swab * Point3::new(0.0, 0.0, s.swab.length);
    let to_mouth = (lm.mouth_centre - tip0).dot(&lm.corridor_direction);
    let off_axis = ((lm.mouth_centre - tip0) - lm.corridor_direction.into_inner() * to_mouth).norm();
    assert!(off_axis < 1.0, "the tip passes {off_axis:.2} mm beside the mouth centre");
    assert!(to_mouth > 50.0, "at the start the swab tip must be well clear of the face ({to_mouth:.0} mm)");
    let at_wall = to_mouth + lm.corridor_length - s.swab.tip_radius;
    assert!(in_travel(&s, to_mouth) && in_travel(&s, at_wall), "stage {to_mouth:.0}..{at_wall:.0} mm");
    // The robot body (tip face and the backbone behind it) stays out of the head at full depth.
    let radius = s.robot.max_body_radius();
    for i in 0..=40 {
        let len = s.robot.straight_length() * f64::from(i) / 40.0;
        let p = s.world_from_base_at(at_wall) * kinematics::forward::backbone_point(&s.robot, &straight, len).unwrap();
        let (d, w) = nearest(&s.solids, &p);
        assert!(d > radius, "at full depth the body at {len:.0} mm is {d:.1} mm from {:?}", w.map(|w| &w.name));
    }
}

#[test]
fn swab_can_be_lowered_into_the_tube_until_the_break_point_is_at_the_rim() {
    let s = clinic();
    let tube = &s.tube;
    // Entry: the tip 5 mm above the rim, on the axis, pointing down the tube.
    let entry = world_from_swab(&s, [2.27, 0.0, 74.27, 0.0], 150.0);
    let tip = entry * Point3::new(0.0, 0.0, s.swab.length);
    let axis = tube.axis.into_inner();
    let above = (tip - tube.rim_centre).dot(&axis);
    let beside = ((tip - tube.rim_centre) - axis * above).norm();
    assert!((above - 5.0).abs() < 1.0 && beside < 1.0, "entry tip {above:.2} above, {beside:.2} beside the rim");
    assert!(z(&entry).angle(&-axis).to_degrees() < 0.5);

    // Lowering: keep alpha1 + alpha3 (the tool stays vertical), shift the split and let the
    // stage cancel the horizontal drift. Find how deep the tip gets on the tube axis.
    let d = s.world_from_base_at(0.0).rotation * s.stage.as_ref().expect("stage").direction.into_inner();
    let sum = 2.27 + 74.27;
    let mut deepest = f64::NEG_INFINITY;
    let mut a1 = 2.27_f64;
    while a1 <= 60.0 {
        let angles = [a1, 0.0, sum - a1, 0.0];
        let at0 = world_from_swab(&s, angles, 0.0) * Point3::new(0.0, 0.0, s.swab.length);
        // Stage that brings the tip back onto the tube's (vertical) axis in x.
        let stage = (tube.rim_centre.x - at0.x) / d.x;
        if in_travel(&s, stage) {
            let tip = at0 + d * stage;
            let beside = ((tip - tube.rim_centre) - axis * (tip - tube.rim_centre).dot(&axis)).norm();
            assert!(beside < 1.0, "a1 = {a1}: the tip leaves the axis by {beside:.2} mm");
            deepest = deepest.max((tube.rim_centre - tip).dot(&axis));
        }
        a1 += 0.5;
    }
    let need = s.swab.break_point;
    assert!(deepest >= need, "the tip gets only {deepest:.1} mm below the rim, the break point needs {need} mm");
    assert!(need + tube.bottom_clearance <= tube.inner_depth);
}

#[test]
fn released_handle_hangs_above_the_discard_bin() {
    let s = clinic();
    let bin = s.discard_bin.as_ref().expect("bin");
    let at = world_from_swab(&s, [2.27, 0.0, 74.27, 0.0], 60.0);
    let handle_end = at * Point3::new(0.0, 0.0, s.swab.length - s.swab.break_point);
    let horizontal = (handle_end - bin.opening_centre).xy().norm();
    assert!(horizontal < 5.0, "{horizontal:.1} mm beside the bin opening");
    assert!(handle_end.z > bin.opening_centre.z + s.margin, "the broken handle would hit the bin");
}
