//! Measured head files (`--head FILE`): required fields, located errors, the `assumed` list, and
//! that the file replaces the scene's head rather than being merged into it.

mod support;

use std::path::{Path, PathBuf};

use planner::scene::{anatomy_fields, parse_head_file, Region};
use planner::scene::{load_scene, parse_scene_with_head, HeadSource};
use support::scenes_dir;

fn narrow_tonsils() -> PathBuf {
    scenes_dir().join("regression/narrow_tonsils.yaml")
}

/// The pose of `narrow_tonsils.yaml`'s head, which the scene writes as the clinic's.
const POSE: &str = "pose:\n  position: [700, 0, 1200]\n  rpy_deg: [0, 0, 180]\npitch_deg: 10\n";

fn head(text: &str) -> Result<planner::scene::MeasuredHead, files::FileError> {
    parse_head_file(text, Path::new("patient.yaml"))
}

#[test]
fn the_anatomy_fields_are_the_49_parameters_of_the_head_block() {
    // Counted by hand in head.rs: size 4, mouth 2, oral_depth 1, lips 2, teeth 6, tongue 5, hard
    // palate 3, soft palate 3, uvula 2, cheeks 1, arches 4, tonsils 4, posterior wall 4, nose 3,
    // the tissue's stiffness of the 3 sampled regions (tissue.rs), and the pose's 2 uncertainties
    // (uncertainty.rs: not anatomy, but an assumption when a measurement leaves them out).
    let f = anatomy_fields();
    assert_eq!(f.len(), 49, "{f:?}");
    for name in [
        "tissue.posterior_wall",
        "tissue.tonsil_left",
        "tissue.tonsil_right",
        "uncertainty.position_mm",
        "uncertainty.angle_deg",
    ] {
        assert!(f.iter().any(|x| x == name), "{name} in {f:?}");
    }
    for name in ["oral_depth", "mouth.height", "tonsils.gap", "posterior_wall.palatopharyngeal_gap", "nose.length"] {
        assert!(f.iter().any(|x| x == name), "{name} in {f:?}");
    }
    for not in ["pose", "pitch_deg", "yaw_deg", "mesh", "tonsils"] {
        assert!(!f.iter().any(|x| x == not), "{not} is not an anatomy parameter");
    }
}

#[test]
fn omitted_anatomy_is_listed_as_assumed_and_given_fields_are_not() {
    let h = head(&format!("{POSE}mouth: {{ height: 40 }}\ntonsils: {{ gap: 20, radius: 6 }}\noral_depth: 90\n"))
        .expect("a valid head file");
    assert_eq!(h.assumed.len(), 49 - 4, "{:?}", h.assumed);
    for given in ["mouth.height", "tonsils.gap", "tonsils.radius", "oral_depth"] {
        assert!(!h.assumed.iter().any(|x| x == given), "{given} was measured");
    }
    for defaulted in ["mouth.width", "tonsils.height", "uvula.length"] {
        assert!(h.assumed.iter().any(|x| x == defaulted), "{defaulted} assumed");
    }
    assert_eq!((h.head.mouth.height.0, h.head.tonsils.gap.0, h.head.oral_depth.0), (40.0, 20.0, 90.0));
}

#[test]
fn the_pose_uncertainty_is_read_and_a_negative_one_refused_at_its_place() {
    let h = head(&format!("{POSE}mouth: {{ height: 40 }}\nuncertainty: {{ position_mm: 0.5 }}\n")).expect("valid");
    assert_eq!((h.head.uncertainty.position_mm.0, h.head.uncertainty.angle_deg.0), (0.5, 1.0));
    assert!(!h.assumed.iter().any(|x| x == "uncertainty.position_mm"));
    assert!(h.assumed.iter().any(|x| x == "uncertainty.angle_deg"));
    let e = head(&format!("{POSE}mouth: {{ height: 40 }}\nuncertainty: {{ angle_deg: -1 }}\n")).expect_err("negative");
    let text = e.to_string();
    // Line 6 (four of pose, one of mouth), column 27: where `-1` starts.
    assert!(
        text.starts_with("patient.yaml:6:27:")
            && text.contains("uncertainty.angle_deg")
            && text.contains("from 0 to 10000"),
        "{text}"
    );
}

#[test]
fn tissue_stiffness_is_per_region_with_the_default_assumed() {
    let h =
        head(&format!("{POSE}mouth: {{ height: 40 }}\ntissue: {{ posterior_wall: {{ stiffness_n_per_mm: 0.5 }} }}\n"))
            .expect("a valid head file");
    let t = &h.head.tissue;
    assert_eq!(t.stiffness(Region::PosteriorWall), 0.5);
    // The documented default (scenes/README.md, `head.tissue`).
    assert_eq!((t.stiffness(Region::TonsilLeft), t.stiffness(Region::TonsilRight)), (0.68, 0.68));
    assert_eq!(t.assumed(), [Region::TonsilLeft, Region::TonsilRight]);
    assert!(!h.assumed.iter().any(|x| x == "tissue.posterior_wall"), "{:?}", h.assumed);
    assert!(h.assumed.iter().any(|x| x == "tissue.tonsil_left"), "{:?}", h.assumed);
    let bad = [
        (
            "tissue: { posterior_wall: { stiffness_n_per_mm: 0 } }",
            "patient.yaml:6:49: tissue.posterior_wall.stiffness_n_per_mm",
        ),
        (
            "tissue: { posterior_wall: {} }",
            "patient.yaml:6:27: tissue.posterior_wall: missing field `stiffness_n_per_mm`",
        ),
        ("tissue: { uvula: { stiffness_n_per_mm: 1 } }", "patient.yaml:6:11: tissue.uvula: unknown field `uvula`"),
    ];
    for (line, expected) in bad {
        let e = head(&format!("{POSE}mouth: {{ height: 40 }}\n{line}\n")).map(|_| ()).expect_err(line).to_string();
        assert!(e.starts_with(expected), "{line}: {e}");
    }
}

#[test]
fn json_is_read_too() {
    let h = head(r#"{"pose": {"position": [700, 0, 1200], "quaternion": [0, 0, 1, 0]}, "mouth": {"height": 38}}"#)
        .expect("JSON is YAML");
    assert_eq!(h.head.mouth.height.0, 38.0);
    assert!(h.assumed.iter().any(|x| x == "mouth.width"));
}

#[test]
fn missing_required_fields_typos_and_nan_are_located_errors() {
    let cases: [(String, &str, &str); 5] = [
        ("mouth: { height: 40 }\n".into(), "patient.yaml:1:1: pose.position: missing", "no pose at all"),
        (
            "pose:\n  position: [700, 0, 1200]\nmouth: { height: 40 }\n".into(),
            "patient.yaml:2:3: pose.rpy_deg: missing",
            "a pose without its rotation is not a measurement",
        ),
        (format!("{POSE}mouth: {{ width: 50 }}\n"), "patient.yaml:5:8: mouth.height: missing", "no opening"),
        (
            format!("{POSE}mouth: {{ height: 40 }}\ntonsils: {{ gapp: 20 }}\n"),
            "patient.yaml:6:12: tonsils.gapp: unknown field `gapp`",
            "a typo'd key",
        ),
        (
            "pose:\n  position: [700, .nan, 1200]\n  rpy_deg: [0, 0, 180]\nmouth: { height: 40 }\n".into(),
            "patient.yaml:2:19: pose.position[1]: expected a number from -10000 to 10000",
            "NaN in the pose",
        ),
    ];
    for (text, expected, what) in cases {
        let e = head(&text).map(|_| ()).expect_err(what).to_string();
        assert!(e.starts_with(expected), "{what}: {e}");
    }
}

#[test]
fn the_head_file_replaces_the_scenes_head_entirely() {
    let path = narrow_tonsils();
    let text = std::fs::read_to_string(&path).expect("scene");
    let scene_own = load_scene(&path).expect("scene");
    assert_eq!(scene_own.head.params.tonsils.gap.0, 11.2);
    assert_eq!(scene_own.head_source, HeadSource::Scene);
    let measured = head(&format!("{POSE}mouth: {{ height: 45 }}\n")).expect("head");
    let scene = parse_scene_with_head(&text, &path, &measured).expect("scene with the head");
    // Not merged: the scene's 11.2 mm is gone, the default (domain.md: 22.4 mm) is assumed.
    assert_eq!(scene.head.params.tonsils.gap.0, 22.4);
    match &scene.head_source {
        HeadSource::Measured { file, assumed } => {
            assert_eq!(file, Path::new("patient.yaml"));
            assert!(assumed.iter().any(|x| x == "tonsils.gap"));
        }
        other => panic!("{other:?}"),
    }
    // Same pose as the scene writes: the same head frame and corridor.
    let d = (scene.head.world_from_head.translation.vector - scene_own.head.world_from_head.translation.vector).norm();
    assert!(d < 1e-9 && scene.head.world_from_head.rotation.angle_to(&scene_own.head.world_from_head.rotation) < 1e-12);
    // Moved in the file: moved in the scene.
    let moved =
        head("pose:\n  position: [700, 30, 1190]\n  rpy_deg: [0, 0, 180]\nmouth: { height: 45 }\n").expect("head");
    let scene = parse_scene_with_head(&text, &path, &moved).expect("scene");
    let c = scene.head.landmarks.mouth_centre;
    assert!((c.x - 700.0).abs() < 1e-9 && (c.y - 30.0).abs() < 1e-9 && (c.z - 1190.0).abs() < 1e-9, "{c:?}");
}

#[test]
fn a_head_too_small_for_the_swab_is_located_in_the_head_file() {
    let path = narrow_tonsils();
    let text = std::fs::read_to_string(&path).expect("scene");
    let measured = head(&format!("{POSE}mouth: {{ height: 10 }}\n")).expect("the file itself is valid");
    let e = parse_scene_with_head(&text, &path, &measured).map(|_| ()).expect_err("no gap under the uvula").to_string();
    // Line 5, column 18: the value of `mouth.height`.
    assert!(e.starts_with("patient.yaml:5:18: mouth.height: the gap between the uvula's tip and the tongue"), "{e}");
}
