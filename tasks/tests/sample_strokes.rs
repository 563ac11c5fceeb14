//! Small mouths: the sampling stroke adapts (shorter, turned, less press) down to the task's
//! `min_stroke_length`, in a fixed order; the report marks the stroke achieved; below the
//! minimum the step is infeasible naming the region and the limiting gap.

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use planner::collision::SceneCollision;
use planner::geometry::{Shape, Solid};
use planner::scene::task::{Region, SampleParams, Step};
use planner::scene::{load_scene, Scene};
use tasks::guided::GuideOptions;
use tasks::steps::sample::WINDOW_SHIFTS;
use tasks::steps::stroke::{directions, ladder, lengths, presses, MIN_PRESS_DEPTH};
use tasks::steps::{plan_steps, Context, StepFailure};

const CLINIC: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../scenes/clinic.yaml");

fn params(stroke_length: f64, min_stroke_length: f64, press_depth: f64) -> SampleParams {
    SampleParams { stroke_length, min_stroke_length, press_depth, ..SampleParams::default() }
}

#[test]
fn the_ladder_starts_with_todays_full_stroke_and_its_windows() {
    let p = SampleParams::default();
    let l = ladder(&p);
    for (k, o) in l.iter().zip(WINDOW_SHIFTS) {
        assert_eq!((k.length, k.direction_deg, k.press_depth, k.window), (10.0, 0.0, 1.0, o));
    }
    // 5 lengths × 2 presses × 12 directions × 9 windows, every one distinct.
    assert_eq!(l.len(), 5 * 2 * 12 * 9);
    let last = l.last().expect("strokes");
    assert_eq!((last.length, last.direction_deg, last.press_depth), (6.0, 90.0, MIN_PRESS_DEPTH));
    // Longest first: never a longer stroke after a shorter one.
    assert!(l.windows(2).all(|w| w[1].length <= w[0].length));
}

#[test]
fn lengths_presses_and_directions() {
    assert_eq!(lengths(&params(10.0, 6.0, 1.0)), [10.0, 9.0, 8.0, 7.0, 6.0]);
    assert_eq!(lengths(&params(8.5, 6.0, 1.0)), [8.5, 7.5, 6.5, 6.0]);
    assert_eq!(lengths(&params(5.0, 5.0, 1.0)), [5.0]);
    assert_eq!(presses(&params(10.0, 6.0, 1.0)), [1.0, 0.5]);
    assert_eq!(presses(&params(10.0, 6.0, 0.3)), [0.3]);
    assert_eq!(directions(), [0.0, 15.0, -15.0, 30.0, -30.0, 45.0, -45.0, 60.0, -60.0, 75.0, -75.0, 90.0]);
}

/// Inner radius of the ring of boxes in `ring_scene` and their height off the wall (mm).
const RING_HEIGHT: f64 = 1.0;
const RING_SIDES: usize = 36;

/// The clinic with a ring of thin boxes standing on the posterior wall around its sampling
/// target, inner radius `a` (a 36-gon: every face's inner side at `a`), `RING_HEIGHT` tall,
/// and a task that wipes only the posterior wall.
///
/// Hand-worked: the tip's end sphere (radius r = 1.5) runs centred on the target, its centre
/// r − press = 0.5 mm off the wall, so inside the ring's height; a stroke of length L keeps
/// a − L/2 − r from the ring's face ahead of it (exactly at the faces along the region's own
/// direction, at most 0.4 % of L/2 more in between: cos 5°). With the 2 mm margin it fits when
/// L ≤ 2 (a − 3.5); sliding the window brings one end nearer, turning the stroke meets another
/// face at the same distance, and less press leaves the sphere at the same distance laterally.
fn ring_scene(a: f64) -> Scene {
    let mut scene = load_scene(CLINIC).unwrap_or_else(|e| panic!("{e}"));
    let t = scene.head.landmarks.posterior_wall;
    let n = t.normal.into_inner();
    let along = scene.head.world_from_head.rotation * Vector3::y();
    let u0 = (along - n * along.dot(&n)).normalize();
    let w0 = n.cross(&u0);
    let half_width = a * (std::f64::consts::PI / RING_SIDES as f64).tan() + 0.3;
    for i in 0..RING_SIDES {
        let th = (360.0 / RING_SIDES as f64 * i as f64).to_radians();
        let d = u0 * th.cos() + w0 * th.sin();
        let side = n.cross(&d);
        let rot = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[
            d, side, n,
        ])));
        let centre = t.point + d * (a + 0.5) + n * (0.5 * RING_HEIGHT);
        let pose = Isometry3::from_parts(Translation3::from(centre.coords), rot);
        let shape = Shape::Cuboid { half_extents: Vector3::new(0.5, half_width, 0.5 * RING_HEIGHT) };
        scene.solids.push(Solid::fixed(format!("ring/{i}"), "ring", pose, shape));
    }
    let sample = SampleParams { regions: vec![Region::PosteriorWall], ..SampleParams::default() };
    scene.task = vec![Step::Grasp, Step::Insert(Default::default()), Step::Sample(sample)];
    scene
}

fn plan_ring(a: f64) -> Result<Vec<tasks::steps::StepPlan>, tasks::steps::StepError> {
    let scene = ring_scene(a);
    let col = SceneCollision::new(&scene).expect("collision model");
    let ctx = Context::new(&scene, &col, GuideOptions::default()).expect("context");
    plan_steps(&ctx, &scene.task)
}

#[test]
fn a_ring_of_7_75_mm_fits_an_8_mm_stroke_not_a_9_mm_one() {
    // 2 (7.75 − 3.5) = 8.5 mm: of the ladder's 10, 9, 8, the 8 mm stroke, in the wall's own
    // direction (the first tried at that length), centred, at the full press.
    let plans = plan_ring(7.75).unwrap_or_else(|e| panic!("{e}"));
    let strokes = &plans[2].strokes;
    assert_eq!(strokes.len(), 1);
    let k = &strokes[0];
    assert_eq!(k.region, "posterior_wall");
    assert_eq!((k.length_mm, k.direction_deg, k.press_depth_mm, k.window_mm), (8.0, 0.0, 1.0, 0.0));
    assert!(k.stroke_reduced && !k.press_reduced);
    // The labels say the stroke was adapted.
    assert!(plans[2]
        .segments
        .iter()
        .any(|s| s.label == "stroke 2 posterior_wall [stroke 8 mm turned +0°, press 1 mm, window +0 mm]"));
}

#[test]
fn a_ring_of_6_9_mm_fits_only_the_6_mm_minimum() {
    // 2 (6.9 − 3.5) = 6.8 mm: 7 does not fit, 6 does.
    let plans = plan_ring(6.9).unwrap_or_else(|e| panic!("{e}"));
    let k = &plans[2].strokes[0];
    assert_eq!((k.length_mm, k.direction_deg, k.press_depth_mm), (6.0, 0.0, 1.0));
    assert!(k.stroke_reduced);
}

#[test]
fn a_ring_of_6_3_mm_is_infeasible_naming_the_region_and_the_gap() {
    // The 6 mm stroke's end keeps 6.3 − 3 − 1.5 = 1.8 mm from the ring: 0.2 mm short.
    let e = plan_ring(6.3).map(|_| ()).expect_err("below the minimum stroke");
    assert_eq!((e.index, e.kind), (3, "sample"));
    let StepFailure::Geometry(why) = &e.reason else { panic!("{e}") };
    assert!(why.starts_with("posterior_wall: no stroke window fits down to the minimum stroke of 6 mm"), "{why}");
    let gap = why.split("limiting gap, ").nth(1).expect("a limiting gap");
    assert!(gap.contains("swab_tip vs ring "), "{gap}");
    let apart: f64 = gap
        .split(" mm apart")
        .next()
        .and_then(|s| s.rsplit(' ').next())
        .and_then(|s| s.parse().ok())
        .expect("a distance");
    assert!((apart - 1.8).abs() <= 0.02, "{apart} mm, hand-worked 1.80: {gap}");
    assert_eq!(e.reason.kind_in(&Step::Sample(SampleParams::default())).name(), "infeasible");
}
