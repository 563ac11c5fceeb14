//! Re-posing the head and the platform of a built `Planner` against a second method: a planner
//! built from a scene file whose text writes the moved poses. Same clearance at a few hundred
//! random states, same planned schedule; moving back gives the original bit for bit; a re-pose
//! rebuilds nothing.

use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Translation3};
use planner::scene::{parse_scene, Scene};
use tasks::schedule::WriteOptions;
use tasks::{Planner, SequenceOptions};

fn clinic_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/clinic.yaml")
}

fn clinic_text() -> String {
    std::fs::read_to_string(clinic_path()).expect("clinic.yaml")
}

/// The clinic scene with `edits` (exact, unique lines of the file) replaced, parsed as if it
/// were the clinic file (relative paths resolve the same).
fn edited(edits: &[(&str, &str)]) -> Scene {
    let mut text = clinic_text();
    for (from, to) in edits {
        assert_eq!(text.matches(from).count(), 1, "`{from}` must occur once in clinic.yaml");
        text = text.replace(from, to);
    }
    parse_scene(&text, &clinic_path()).expect("the edited clinic scene loads")
}

/// A small deterministic generator (splitmix64) for the random states.
struct Mix(u64);

impl Mix {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Clearance (without and with the swab held) at `n` random states, each angle uniform within
/// its limit and the stage uniform over its travel.
fn clearances(p: &Planner, n: usize) -> Vec<(f64, f64)> {
    let scene = p.scene();
    let c = p.collision();
    let travel = scene.stage.as_ref().map_or([0.0, 0.0], |s| s.travel);
    let mut rng = Mix(7);
    (0..n)
        .map(|_| {
            let angles: Vec<f64> = scene.robot.sections().iter().map(|s| (2.0 * rng.unit() - 1.0) * s.limit).collect();
            let stage = travel[0] + rng.unit() * (travel[1] - travel[0]);
            let state = c.model.state(&angles, stage).expect("a state within the limits");
            let bare = c.model.clearance(&state, None, &c.touch_nothing).distance;
            let held = c.model.clearance(&state, Some(&c.swab), &c.touch_nothing).distance;
            (bare, held)
        })
        .collect()
}

fn schedule_csv(p: &Planner) -> String {
    let procedure = p.plan(&SequenceOptions::default()).unwrap_or_else(|f| panic!("the procedure plans: {}", f.error));
    procedure.schedule.to_csv(&WriteOptions::default()).expect("csv")
}

fn assert_close(a: &[(f64, f64)], b: &[(f64, f64)]) {
    assert_eq!(a.len(), b.len());
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!((x.0 - y.0).abs() <= 1e-9 && (x.1 - y.1).abs() <= 1e-9, "state {i}: {x:?} against {y:?}");
    }
}

const STATES: usize = 300;

#[test]
fn a_moved_head_plans_as_a_scene_file_that_writes_the_move() {
    let mut planner = Planner::load(clinic_path()).expect("clinic planner");
    let original_clearances = clearances(&planner, STATES);
    let original_csv = schedule_csv(&planner);
    let addresses = planner.collision().model.world().shape_addresses();
    let solids = planner.collision().model.world().len();

    // The head 6 mm to the patient's left, 3 mm lower, tilted 2 degrees further back.
    let moved = edited(&[
        ("    position: [700, 0, 1200]\n", "    position: [700, 6, 1197]\n"),
        ("  pitch_deg: 10\n", "  pitch_deg: 12\n"),
    ]);
    assert_ne!(moved.head.world_from_head, *planner.head_pose());
    planner.set_head_pose(moved.head.world_from_head).expect("a finite pose");
    let expected = Planner::from_scene(moved).expect("moved planner");

    // The derived geometry the steps plan against follows the head.
    assert_eq!(planner.scene().head.landmarks, expected.scene().head.landmarks);
    assert_eq!(planner.scene().solids, expected.scene().solids);
    let moved_clearances = clearances(&planner, STATES);
    assert_close(&moved_clearances, &clearances(&expected, STATES));
    // The move matters: some state's clearance changed.
    assert!(moved_clearances.iter().zip(&original_clearances).any(|(a, b)| (a.0 - b.0).abs() > 1e-3));
    let moved_csv = schedule_csv(&planner);
    assert_eq!(moved_csv, schedule_csv(&expected), "the re-posed head plans as the edited scene");
    assert_ne!(moved_csv, original_csv);

    // Nothing was rebuilt: same solids, same hull and mesh allocations, one revision per move.
    let world = planner.collision().model.world();
    assert_eq!(world.len(), solids);
    assert_eq!(world.shape_addresses(), addresses);
    assert_eq!(world.revision(), 1);

    // Back to where the file puts it: the original, bit for bit.
    let home = planner.layout().head.world_from_head;
    planner.set_head_pose(home).expect("a finite pose");
    assert_eq!(clearances(&planner, STATES), original_clearances);
    assert_eq!(schedule_csv(&planner), original_csv);
    assert_eq!(planner.scene().head.landmarks, planner.layout().head.landmarks);
}

#[test]
fn a_moved_platform_carries_the_base_and_the_tray() {
    let mut planner = Planner::load(clinic_path()).expect("clinic planner");
    let original_clearances = clearances(&planner, STATES);
    let original_csv = schedule_csv(&planner);
    let addresses = planner.collision().model.world().shape_addresses();

    // The platform 4 mm sideways: the base, holder, tube (and rack), table and bin move, the
    // head and the room's obstacles stay. (Sideways because every platform object has y = 0
    // in the file: the moved file's positions are then exactly the composed ones.)
    let dy = 4.0;
    let moved = edited(&[
        ("  position: [198.2, 0, 1320.2]\n", "  position: [198.2, 4, 1320.2]\n"),
        ("  pose: { position: [332.6, 0, 868.4] }\n", "  pose: { position: [332.6, 4, 868.4] }\n"),
        ("  pose: { position: [491.8, 0, 868.4] }\n", "  pose: { position: [491.8, 4, 868.4] }\n"),
        ("  pose: { position: [430, 0, 868.4] }\n", "  pose: { position: [430, 4, 868.4] }\n"),
        ("  pose: { position: [404.3, 0, 868.4] }\n", "  pose: { position: [404.3, 4, 868.4] }\n"),
    ]);
    let world_from_platform = Isometry3::from_parts(Translation3::new(0.0, dy, 0.0), Default::default());
    planner.set_platform_pose(world_from_platform).expect("a finite pose");
    let expected = Planner::from_scene(moved).expect("moved planner");

    let (got, want) = (planner.scene(), expected.scene());
    assert_eq!(got.world_from_base, want.world_from_base);
    assert_eq!(planner.collision().model.config().world_from_base, want.world_from_base);
    assert_eq!(got.holder, want.holder);
    assert_eq!(got.tube, want.tube);
    assert_eq!(got.table, want.table);
    assert_eq!(got.discard_bin, want.discard_bin);
    // In the world frame; their platform-frame poses differ (the file's layout against the
    // moved file's).
    let placed = |s: &Scene| s.solids.iter().map(|s| (s.name.clone(), s.world_from_shape)).collect::<Vec<_>>();
    assert!(placed(got) == placed(want), "the solids are where the moved scene file puts them");
    let moved_clearances = clearances(&planner, STATES);
    assert_close(&moved_clearances, &clearances(&expected, STATES));
    assert!(moved_clearances.iter().zip(&original_clearances).any(|(a, b)| (a.0 - b.0).abs() > 1e-3));
    let moved_csv = schedule_csv(&planner);
    assert_eq!(moved_csv, schedule_csv(&expected), "the re-posed platform plans as the edited scene");
    assert_ne!(moved_csv, original_csv);

    assert_eq!(planner.collision().model.world().shape_addresses(), addresses);
    assert_eq!(planner.collision().model.world().revision(), 1);

    planner.set_platform_pose(Isometry3::identity()).expect("the identity");
    assert_eq!(planner.scene().world_from_base, planner.layout().world_from_base);
    assert_eq!(clearances(&planner, STATES), original_clearances);
    assert_eq!(schedule_csv(&planner), original_csv);
}

#[test]
fn a_turned_platform_agrees_to_rounding() {
    // A yaw does not compose exactly with the file's poses, so the f32 cores may round apart by
    // an ulp (~3e-5 mm at 1 m): the same clearance to 1e-4 mm, not bit for bit.
    let mut planner = Planner::load(clinic_path()).expect("clinic planner");
    let yaw = nalgebra::UnitQuaternion::from_axis_angle(&nalgebra::Vector3::z_axis(), 1f64.to_radians());
    let world_from_platform = Isometry3::from_parts(Translation3::new(1.0, -2.0, 0.5), yaw);
    planner.set_platform_pose(world_from_platform).expect("a finite pose");
    let layout = planner.layout().clone();
    let moved = Planner::from_scene(layout.posed(planner.rig_poses())).expect("moved planner");
    for (a, b) in clearances(&planner, STATES).iter().zip(&clearances(&moved, STATES)) {
        assert!((a.0 - b.0).abs() <= 1e-4 && (a.1 - b.1).abs() <= 1e-4, "{a:?} against {b:?}");
    }
    // The base rides on the platform: its pose relative to the platform is the file's.
    let rel = world_from_platform.inverse() * planner.collision().model.config().world_from_base;
    assert!((rel.translation.vector - layout.world_from_base.translation.vector).norm() < 1e-9);
}

#[test]
fn a_bad_pose_is_refused_and_changes_nothing() {
    let mut planner = Planner::load(clinic_path()).expect("clinic planner");
    let before = *planner.head_pose();
    let bad = Isometry3::from_parts(Translation3::new(f64::NAN, 0.0, 0.0), Default::default());
    assert!(planner.set_head_pose(bad).is_err());
    assert!(planner.set_platform_pose(bad).is_err());
    assert_eq!(*planner.head_pose(), before);
    assert_eq!(*planner.platform_pose(), Isometry3::identity());
    assert_eq!(planner.collision().model.world().revision(), 0);
}
