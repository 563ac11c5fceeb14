//! The platform's placement against hand-worked geometry: the composition
//! `T(x, y, height) · Rz_about(base origin, yaw) · world_from_base · Ry(tilt)` moving points of
//! riding solids, a solid riding a subset, the refusal of a tray pushed into the torso (the
//! boxes' gap by hand), and the closed-form aim against variants/pitch_down_15.yaml's layout.

use std::path::{Path, PathBuf};

use nalgebra::{Point3, Vector3};
use planner::scene::{Placement, Scene};
use tasks::guided::{Guide, GuideOptions, Handle};
use tasks::placement::{closed_form_aim, Origin, Outcome};
use tasks::{Planner, PlannerError};

fn clinic_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/clinic.yaml")
}

/// The world position of solid `name`'s shape frame.
fn origin_of(scene: &Scene, name: &str) -> Point3<f64> {
    let s = scene.solids.iter().find(|s| s.name == name).unwrap_or_else(|| panic!("solid {name}"));
    Point3::from(s.world_from_shape.translation.vector)
}

fn assert_near(a: &Point3<f64>, b: &Point3<f64>, what: &str) {
    assert!((a - b).norm() < 1e-9, "{what}: {a} against {b}");
}

const DEG: f64 = std::f64::consts::PI / 180.0;

#[test]
fn the_composition_moves_riding_solids_as_worked_by_hand() {
    let mut planner = Planner::load(clinic_path()).expect("clinic");
    // clinic.yaml: the base origin o = (198.2, 0, 1320.2); the table slab's centre is 15 mm
    // under its top at (430, 0, 868.4): (430, 0, 853.4), i.e. o + (231.8, 0, −466.8).
    let table = origin_of(planner.scene(), "table");
    assert_near(&table, &Point3::new(430.0, 0.0, 853.4), "the table as the file writes it");
    let column = origin_of(planner.scene(), "platform_column");

    // Yaw 35° about the vertical through o: (231.8, 0, −466.8) → (231.8 cos 35°, 231.8 sin 35°, −466.8).
    planner.set_placement(&Placement { yaw: 35.0 * DEG, ..Placement::NOMINAL }).expect("in range");
    let (c, s) = ((35.0 * DEG).cos(), (35.0 * DEG).sin());
    let want = Point3::new(198.2 + 231.8 * c, 231.8 * s, 853.4);
    assert_near(&origin_of(planner.scene(), "table"), &want, "the table yawed 35°");
    // The column rides the yaw too, about the same vertical: o + Rz(35°)(60 − 198.2, 0, ·).
    let want = Point3::new(198.2 + (column.x - 198.2) * c, (column.x - 198.2) * s, column.z);
    assert_near(&origin_of(planner.scene(), "platform_column"), &want, "the column yawed 35°");

    // Tilt −25° about the base's y axis through o. The file's base is Ry(103.47°), so its y
    // axis is the world's: the table turns by Ry(−25°) about o:
    // (x, z) → (x cos t + z sin t, −x sin t + z cos t).
    let t = -25.0 * DEG;
    planner.set_placement(&Placement { tilt: t, ..Placement::NOMINAL }).expect("in range");
    let (dx, dz) = (231.8, -466.8);
    let want = Point3::new(198.2 + dx * t.cos() + dz * t.sin(), 0.0, 1320.2 - dx * t.sin() + dz * t.cos());
    assert_near(&origin_of(planner.scene(), "table"), &want, "the table tilted −25°");
    // The column does not ride the tilt.
    assert_near(&origin_of(planner.scene(), "platform_column"), &column, "the column stays");
    // The base's z axis (the stage): Ry(103.47° − 25°) e_z = (sin 78.47°, 0, cos 78.47°),
    // variants/pitch_down_15.yaml's base (pitch 78.47°).
    let z = planner.scene().world_from_base.rotation * Vector3::z();
    let want = Vector3::new((78.47 * DEG).sin(), 0.0, (78.47 * DEG).cos());
    assert!((z - want).norm() < 1e-9, "{z} against {want}");
    assert_near(
        &Point3::from(planner.scene().world_from_base.translation.vector),
        &Point3::new(198.2, 0.0, 1320.2),
        "o",
    );

    // All five: T · Rz_o · (Ry about o): the tilted point, yawed about o, then translated.
    let p = Placement { x: 10.0, y: -20.0, height: 30.0, yaw: 35.0 * DEG, tilt: t };
    planner.set_placement(&p).expect("in range");
    let (tx, tz) = (dx * t.cos() + dz * t.sin(), -dx * t.sin() + dz * t.cos());
    let want = Point3::new(198.2 + tx * c + 10.0, tx * s - 20.0, 1320.2 + tz + 30.0);
    assert_near(&origin_of(planner.scene(), "table"), &want, "the table placed");
    // The column rides x, y and yaw only.
    let want = Point3::new(198.2 + (column.x - 198.2) * c + 10.0, (column.x - 198.2) * s - 20.0, column.z);
    assert_near(&origin_of(planner.scene(), "platform_column"), &want, "the column placed");
    // The derived geometry follows: the swab waiting in its holder rides with the holder.
    let holder = planner.scene().holder.world_from_holder.translation.vector;
    let swab = planner.scene().holder.world_from_swab.translation.vector;
    let layout = planner.layout();
    let rel = layout.holder.world_from_swab.translation.vector - layout.holder.world_from_holder.translation.vector;
    assert!(((swab - holder).norm() - rel.norm()).abs() < 1e-9);

    // Back to nominal: the file's layout bit for bit; nothing was rebuilt.
    planner.set_placement(&Placement::NOMINAL).expect("nominal");
    assert_eq!(origin_of(planner.scene(), "table"), table);
    assert_eq!(planner.scene().world_from_base, planner.layout().world_from_base);
}

#[test]
fn a_placement_outside_its_range_is_refused_and_changes_nothing() {
    let mut planner = Planner::load(clinic_path()).expect("clinic");
    for p in [
        Placement { x: 150.5, ..Placement::NOMINAL },
        Placement { tilt: 26.0 * DEG, ..Placement::NOMINAL },
        Placement { height: f64::NAN, ..Placement::NOMINAL },
    ] {
        assert!(matches!(planner.set_placement(&p), Err(PlannerError::OutOfRange { .. })), "{p:?}");
    }
    assert_eq!(planner.collision().model.world().revision(), 0);
    assert_eq!(planner.placement(), Some(&Placement::NOMINAL));
}

#[test]
fn a_tray_pushed_into_the_torso_is_refused_with_that_reason() {
    // The table's far edge is at x = 430 + 210 = 640, the torso's near face at 840 − 120 = 720
    // (their y and z spans overlap): 80 − x mm apart after moving the platform x mm forward.
    let mut planner = Planner::load(clinic_path()).expect("clinic");
    assert_eq!(planner.placement_contact().expect("measured"), None, "the file's layout is clear");
    planner.set_placement(&Placement { x: 76.0, ..Placement::NOMINAL }).expect("in range");
    assert_eq!(planner.placement_contact().expect("measured"), None, "4 mm apart, beyond the 2 mm margin");
    planner.set_placement(&Placement { x: 79.0, ..Placement::NOMINAL }).expect("in range");
    let c = planner.placement_contact().expect("measured").expect("1 mm apart: within the margin");
    assert_eq!((c.riding.1.as_str(), c.other.1.as_str()), ("table", "patient_torso"));
    assert!((c.distance - 1.0).abs() < 1e-3, "{c:?}");
    planner.set_placement(&Placement { x: 100.0, ..Placement::NOMINAL }).expect("in range");
    let c = planner.placement_contact().expect("measured").expect("overlapping");
    assert_eq!((c.riding.1.as_str(), c.other.1.as_str(), c.distance), ("table", "patient_torso", 0.0));
}

#[test]
fn the_closed_form_aim_tilts_the_clinic_base_onto_the_pitched_down_corridor() {
    // variants/pitch_down_15.yaml: with the head pitched −15° the corridor rises 11.53° into
    // the mouth, direction (0.980, 0, 0.200), and its base is the clinic's turned −25° about y.
    let planner = Planner::load(clinic_path()).expect("clinic");
    let base = planner.scene().world_from_base;
    let d = Vector3::new((11.53 * DEG).cos(), 0.0, (11.53 * DEG).sin());
    let (yaw, tilt) = closed_form_aim(&base, &Vector3::z(), &d);
    assert!(yaw.abs() < 1e-9, "{yaw}");
    assert!((tilt - (-25.0 * DEG)).abs() < 1e-9, "{}", tilt.to_degrees());
    // Turned 20° to the side as well: the yaw is that turn, the tilt unchanged.
    let turned = nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), 20.0 * DEG) * d;
    let (yaw, tilt) = closed_form_aim(&base, &Vector3::z(), &turned);
    assert!((yaw - 20.0 * DEG).abs() < 1e-9 && (tilt + 25.0 * DEG).abs() < 1e-9, "{yaw} {tilt}");
}

fn patient_63() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/heads/wide_patient_63.yaml")
}

#[test]
fn a_bent_candidate_puts_the_bent_swab_tip_on_the_pre_insertion_pose() {
    // The wide sweep's patient 63 (face turned 28°, chin 16° further down). For every bent
    // candidate no range clamped, the planner placed there (its own composition,
    // `world_from_rig`, and its collision model's base at the stage) must carry the swab tip,
    // bent as the candidate says, onto the pre-insertion pose with the swab along the corridor.
    // The clinic's own head too: there far more candidates stay within the ranges.
    let planners = [
        Planner::load(clinic_path()).expect("clinic"),
        Planner::load_with_head(clinic_path(), patient_63()).expect("clinic with patient 63"),
    ];
    let mut checked = [0; 2];
    for (mut planner, checked) in planners.into_iter().zip(checked.iter_mut()) {
        let scene = planner.scene().clone();
        let lm = &scene.head.landmarks;
        // clinic.yaml's insert keeps the default standoff, 30 mm before the mouth centre.
        let pre = lm.corridor_point(-30.0);
        // The straight robot (248 mm) + tool (15) + swab (153) = 416 mm along the stage (base z):
        // the stage at which the straight swab's tip is at the pre-insertion depth in the layout.
        let s0 = (scene.world_from_base.inverse() * pre).z - 416.0;
        let tip = Handle {
            tool_from_point: scene.swab.tool_from_swab * nalgebra::Translation3::new(0.0, 0.0, scene.swab.length),
            name: "swab tip",
        };
        let candidates = tasks::placement::bent_candidates(&scene);
        assert!(candidates.len() >= 40, "{} bent candidates", candidates.len());
        for c in candidates.iter().filter(|c| c.clamped.is_empty()) {
            let Origin::Bent { angles_deg } = c.origin else { panic!("{:?}", c.origin) };
            planner.set_placement(&c.placement).expect("within the ranges");
            let guide = Guide::new(&planner.collision().model, GuideOptions::default()).expect("guide");
            let angles: Vec<f64> = angles_deg.iter().map(|a| a * DEG).collect();
            let (point, axis) = guide.pose_of(&tip, &angles, s0);
            // The placement is snapped to the file's 4 decimals: well under 0.01 mm here.
            assert!((point - pre).norm() < 0.01, "{}: tip {point} against {pre}", c.origin);
            assert!(axis.angle(&lm.corridor_direction) < 1e-4, "{}: axis {axis:?}", c.origin);
            *checked += 1;
        }
    }
    assert!(checked[0] >= 10 && checked[1] >= 2, "bent candidates within the ranges: {checked:?}");
}

#[test]
fn a_head_no_straight_aim_reaches_is_placed_with_the_robot_bent() {
    // Patient 63 failed in the wide sweep before the bent candidates: every straight aim of
    // the stage left the pre-insertion pose out of reach or swung the tray into the chest.
    let mut planner = Planner::load_with_head(clinic_path(), patient_63()).expect("clinic with patient 63");
    let placed = tasks::placement::place(&mut planner, &tasks::SequenceOptions::default()).expect("placed");
    assert!(matches!(placed.chosen.origin, Origin::Bent { .. }), "{}", placed.chosen.origin);
    let straight: Vec<_> = placed.tried.iter().filter(|t| !matches!(t.candidate.origin, Origin::Bent { .. })).collect();
    assert!(!straight.is_empty());
    for t in &straight {
        assert!(
            matches!(t.outcome, Outcome::Refused(_) | Outcome::Failed { index: 2, .. }),
            "{}: {}",
            t.candidate.origin,
            t.outcome.describe()
        );
    }
    // The straight candidates after the winner (more travel, not tried by the search): each
    // refused, or planned here and failing.
    for c in tasks::placement::candidates(planner.layout()) {
        if matches!(c.origin, Origin::Bent { .. }) || straight.iter().any(|t| t.candidate == c) {
            continue;
        }
        planner.set_placement(&c.placement).expect("within the ranges");
        if planner.placement_contact().expect("measured").is_none() {
            assert!(planner.plan(&tasks::SequenceOptions::default()).is_err(), "{} plans", c.origin);
        }
    }
}

#[test]
fn a_broken_sequencer_invariant_ends_the_search_with_that_error() {
    // A control period that is not a number: the sequencer's `Internal` (no step planned), the
    // same for every candidate. It is not a property of a placement, so the first candidate
    // that is not refused ends the search with it, instead of a `no_placement` after them all.
    let mut planner = Planner::load(clinic_path()).expect("clinic");
    let start = *planner.placement().expect("the file's placement");
    let options = tasks::SequenceOptions { period: f64::NAN, ..tasks::SequenceOptions::default() };
    let first = tasks::placement::candidates(planner.layout()).remove(0);
    match tasks::placement::place(&mut planner, &options) {
        Err(e @ tasks::placement::PlacementError::Internal { .. }) => {
            assert_eq!(e.failure_kind(), tasks::steps::FailureKind::Internal);
            let tasks::placement::PlacementError::Internal { candidate, source } = e else { unreachable!() };
            assert_eq!(candidate.placement, first.placement, "the first candidate (the file's layout) ends it");
            assert!(
                matches!(source, tasks::SequenceError::Internal(tasks::sequencer::SequenceInternal::ControlPeriod(_))),
                "{source}"
            );
        }
        other => panic!("expected the sequencer's internal error, got {other:?}"),
    }
    assert_eq!(planner.placement(), Some(&start), "the planner is put back where it was");
}

#[test]
fn the_searchs_clearances_are_the_dry_run_reports_per_step() {
    // The search measures each step's smallest clearance once (for `in_mouth_clearance` and
    // the sweep); the dry run's report measures it with the contacts alongside: they agree.
    let mut planner = Planner::load(clinic_path()).expect("clinic");
    let placed = tasks::placement::place(&mut planner, &tasks::SequenceOptions::default()).expect("clinic places");
    let reports =
        tasks::sequencer::step_reports(planner.scene(), planner.collision(), &placed.procedure.steps, &[], None);
    assert_eq!(placed.clearances.len(), reports.len());
    for (c, r) in placed.clearances.iter().zip(&reports) {
        assert_eq!(c.min, r.min_clearance, "step {}", r.step);
        assert_eq!(c.closest, r.closest, "step {}", r.step);
    }
    let in_mouth = reports
        .iter()
        .filter(|r| ["insert", "sample", "retract"].contains(&r.step.as_str()))
        .filter_map(|r| r.min_clearance)
        .reduce(f64::min);
    assert!(in_mouth.is_some());
    assert_eq!(placed.in_mouth_clearance, in_mouth);
}
