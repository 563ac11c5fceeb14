//! Every shipped scene loads; the head has its fixed regions, a free corridor and reachable
//! sampling targets on their regions' surfaces; the JSON Schema describes the format.

mod support;

use planner::scene::{load_scene, scene_json_schema, Scene, HEAD_REGIONS};
use support::{contains, distance, nearest, shipped_scenes};

fn all() -> Vec<Scene> {
    let paths = shipped_scenes();
    assert!(paths.len() >= 8, "clinic and its variants are shipped: {paths:?}");
    paths.iter().map(|p| load_scene(p).unwrap_or_else(|e| panic!("{e}"))).collect()
}

fn head_solids(scene: &Scene) -> Vec<&planner::geometry::Solid> {
    scene.solids.iter().filter(|s| HEAD_REGIONS.contains(&s.group.as_str())).collect()
}

#[test]
fn every_shipped_scene_loads() {
    for s in all() {
        assert_eq!(s.start.len(), s.robot.dof(), "{}", s.source.display());
        assert!(!s.task.is_empty(), "{}", s.source.display());
        assert!(s.margin > 0.0);
    }
}

#[test]
fn head_regions_are_all_present_and_names_unique() {
    for s in all() {
        for region in HEAD_REGIONS {
            assert!(s.solids_in(region).next().is_some(), "{}: region {region} missing", s.source.display());
        }
        let mut names: Vec<_> = s.solids.iter().map(|x| x.name.as_str()).collect();
        names.sort_unstable();
        let n = names.len();
        names.dedup();
        assert_eq!(names.len(), n, "{}: solid names must be unique", s.source.display());
        // The face is made of several pieces leaving the opening free.
        assert!(s.solids_in("face").count() >= 4);
    }
}

#[test]
fn corridor_is_free_from_the_opening_to_the_posterior_wall() {
    for s in all() {
        let lm = &s.head.landmarks;
        let need = s.swab.tip_radius + s.margin;
        let head = head_solids(&s);
        // Up to just before the wall: a point `need` from the wall plane is closer to it than
        // `need` along the slightly oblique corridor, so stop half a millimetre earlier.
        let end = lm.corridor_length - need - 0.5;
        let steps = 400;
        for i in 0..=steps {
            let depth = end * f64::from(i) / f64::from(steps);
            let p = lm.corridor_point(depth);
            let (d, which) = nearest(head.iter().copied(), &p);
            assert!(
                d >= need,
                "{}: corridor point at depth {depth:.1} mm is {d:.2} mm from {} (needs {need})",
                s.source.display(),
                which.map_or("?", |w| w.name.as_str())
            );
        }
        // ...and the wall is really there at the end.
        let end_point = lm.corridor_point(lm.corridor_length + 0.1);
        assert!(s.solids_in("posterior_wall").any(|w| contains(w, &end_point)));
        // Depth as domain.md describes it: about 85-90 mm from the incisors for the default head.
        assert!(lm.corridor_length > 70.0 && lm.corridor_length < 125.0);
    }
}

#[test]
fn a_point_inside_any_head_part_collides() {
    // Parts are solids: the centre of every part is inside it.
    for s in all().iter().take(1) {
        for solid in head_solids(s) {
            let c = solid.world_from_shape * nalgebra::Point3::origin();
            let centre = match &solid.shape {
                planner::geometry::Shape::ConvexHull { points } => {
                    let sum = points.iter().fold(nalgebra::Vector3::zeros(), |a, p| a + p.coords);
                    solid.world_from_shape * nalgebra::Point3::from(sum / points.len() as f64)
                }
                _ => c,
            };
            assert!(contains(solid, &centre), "{}", solid.name);
        }
    }
}

#[test]
fn sampling_targets_lie_on_their_regions_and_the_tip_reaches_them() {
    for s in all() {
        let need = s.swab.tip_radius;
        for t in s.head.landmarks.targets() {
            let region: Vec<_> = s.solids_in(t.region).collect();
            let n = t.normal.into_inner();
            let on = region.iter().map(|r| distance(r, &t.point)).fold(f64::INFINITY, f64::min);
            assert!(on < 1e-3, "{}: {} target is {on} mm off its region", s.source.display(), t.region);
            let out = region.iter().map(|r| distance(r, &(t.point + n * 0.05))).fold(f64::INFINITY, f64::min);
            assert!(
                (out - 0.05).abs() < 5e-3,
                "{}: {} normal does not point out ({out})",
                s.source.display(),
                t.region
            );
            assert!(region.iter().any(|r| contains(r, &(t.point - n * 0.05))));
            // The tip touching the target (its centre one tip radius out) touches nothing else.
            let tip_centre = t.point + n * need;
            let others = s.solids.iter().filter(|x| x.group != t.region);
            let (d, which) = nearest(others, &tip_centre);
            assert!(
                d >= need,
                "{}: the tip at {} would touch {}",
                s.source.display(),
                t.region,
                which.map_or("?", |w| w.name.as_str())
            );
        }
    }
}

#[test]
fn json_schema_describes_the_format() {
    let schema = scene_json_schema();
    let props = schema["properties"].as_object().expect("properties");
    for key in ["robot", "base", "stage", "start_deg", "margin", "obstacles", "head", "swab", "holder", "tube", "task"]
    {
        assert!(props.contains_key(key), "schema lacks {key}");
    }
    assert_eq!(schema["additionalProperties"], serde_json::Value::Bool(false));
    let text = serde_json::to_string(&schema).expect("serialises");
    assert!(text.contains("palatoglossal_arches") && text.contains("convex_mesh"));
}
