//! Robot files: the shipped ones load; bad ones fail with FILE:LINE:COLUMN: path: message.

mod support;

use std::path::Path;

use kinematics::parse_robot;

const GOOD_SECTION: &str = "{ arc_length: 50, connector: 10, plane_deg: 0, limit_deg: 85, sheet_thickness: 0.3, sheet_width: 16, body_radius: 21 }";

fn error_of(text: &str) -> String {
    parse_robot(text, Path::new("r.yaml")).expect_err("must be rejected").to_string()
}

#[test]
fn shipped_robots_load_with_the_papers_numbers() {
    let unit = support::series_unit();
    assert_eq!(unit.dof(), 2);
    assert_eq!(unit.cables().len(), 4);
    assert!((unit.straight_length() - 124.0).abs() < 1e-12);
    let robot = support::cruciform();
    assert_eq!((robot.dof(), robot.cables().len()), (4, 8));
    assert!((robot.straight_length() - 248.0).abs() < 1e-12);
    assert!(robot.tip_from_tool().is_some());
    assert!(robot.cables().iter().all(|c| c.drive.is_some_and(|d| d.steps_per_rev == Some(3200))));
}

#[test]
fn negative_value_is_located_at_the_value() {
    let e = error_of("sections:\n  - arc_length: 50\n    connector: -10\n    plane_deg: 0\ncables: []\n");
    assert!(e.starts_with("r.yaml:3:16: sections[0].connector: expected a number from 0 to 10000"), "{e}");
}

#[test]
fn unknown_field_names_the_field_and_the_choices() {
    let e = error_of("sections:\n  - { arc_length: 5, connecter: 10 }\ncables: []\n");
    assert!(e.starts_with("r.yaml:2:22: sections[0].connecter: unknown field `connecter`, expected one of"), "{e}");
}

#[test]
fn wrong_type_and_missing_field() {
    let e = error_of("sections:\n  - arc_length: 5\n    connector: ten\n");
    assert!(e.starts_with("r.yaml:3:16: sections[0].connector: invalid type: string \"ten\", expected f64"), "{e}");
    let e = error_of("name: x\nsections:\n  - arc_length: 5\n    connector: 10\n");
    assert!(e.starts_with("r.yaml:3:5: sections[0]: missing field"), "{e}");
}

#[test]
fn yaml_syntax_error_is_located() {
    let e = error_of("sections: [\n  {a: 1}\n");
    assert!(e.starts_with("r.yaml:"), "{e}");
    let loc: Vec<&str> = e.splitn(4, ':').collect();
    assert!(loc[1].parse::<usize>().is_ok() && loc[2].parse::<usize>().is_ok(), "{e}");
}

#[test]
fn cross_field_errors_are_located_too() {
    let e = error_of(&format!(
        "sections:\n  - {GOOD_SECTION}\ncables:\n  - {{name: a, section: 3, angle_deg: 0, radius: 15}}\n"
    ));
    assert!(e.starts_with("r.yaml:4:5: cables[0]: cable 1 (a): section 3 does not exist"), "{e}");
    let e = error_of(&format!(
        "sections:\n  - {GOOD_SECTION}\ncables:\n  - {{name: a, section: 1, angle_deg: 90, radius: 15}}\n"
    ));
    assert!(e.contains("sections[0]: section 1: no cable ends on this section off its neutral plane"), "{e}");
}

#[test]
fn limit_out_of_range_and_zero_spans() {
    let e = error_of("sections:\n  - { arc_length: 50, connector: 10, plane_deg: 0, limit_deg: 190, sheet_thickness: 0.3, sheet_width: 16, body_radius: 21 }\ncables: []\n");
    assert!(e.contains("sections[0].limit_deg: expected an angle limit in degrees between 0 and 180"), "{e}");
    let e = error_of("sections:\n  - { arc_length: 50, connector: 10, plane_deg: 0, limit_deg: 85, spans: 0, sheet_thickness: 0.3, sheet_width: 16, body_radius: 21 }\ncables: []\n");
    assert!(e.contains("sections[0].spans: expected a whole number ≥ 1"), "{e}");
}

#[test]
fn missing_file_is_named() {
    let e = kinematics::load_robot(Path::new("/no/such/robot.yaml")).unwrap_err().to_string();
    assert!(e.starts_with("/no/such/robot.yaml: cannot read the file"), "{e}");
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(512))]
    #[test]
    fn any_bytes_give_an_error_or_a_robot_never_a_panic(bytes in proptest::collection::vec(proptest::prelude::any::<u8>(), 0..400)) {
        let text = String::from_utf8_lossy(&bytes);
        let _ = parse_robot(&text, Path::new("fuzz.yaml"));
    }

    #[test]
    fn mutated_robot_files_never_panic(pos in 0usize..2000, byte in proptest::prelude::any::<u8>(), cut in 0usize..2000) {
        let good = std::fs::read_to_string(support::robot_path("cruciform.yaml")).unwrap();
        let mut bytes = good.into_bytes();
        let p = pos % bytes.len();
        bytes[p] = byte;
        bytes.truncate(bytes.len() - cut % bytes.len());
        let text = String::from_utf8_lossy(&bytes);
        if let Err(e) = parse_robot(&text, Path::new("m.yaml")) {
            proptest::prop_assert!(e.to_string().starts_with("m.yaml"));
        }
    }
}
