//! The MCAP export writes the whole file or nothing: a missing directory, a failing rename
//! and rejected inputs leave neither a target nor a temporary file behind.

mod support;

use std::path::Path;

use support::*;
use tasks::mcap_export::{write_mcap, Event, EventKind, McapError, McapOptions};

/// The directory's entries (names).
fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> =
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    v.sort();
    v
}

#[test]
fn a_missing_directory_is_an_io_error_and_creates_nothing() {
    let scene = clinic();
    let dir = temp_dir("missing");
    let path = dir.join("no/such/dir/run.mcap");
    let err = write_mcap(&path, &scene, &schedule(&scene), &events(), &McapOptions::default()).unwrap_err();
    assert!(matches!(err, McapError::Io { .. }), "{err}");
    assert!(err.to_string().contains("run.mcap"), "the error names the file: {err}");
    assert!(!dir.join("no").exists());
    assert!(entries(&dir).is_empty());
}

#[test]
fn a_failing_rename_leaves_the_target_and_no_temporary_file() {
    let scene = clinic();
    let dir = temp_dir("rename");
    // The target is a non-empty directory: the file cannot be renamed over it.
    let path = dir.join("run.mcap");
    std::fs::create_dir(&path).unwrap();
    std::fs::write(path.join("keep"), b"x").unwrap();
    let err = write_mcap(&path, &scene, &schedule(&scene), &events(), &McapOptions::default()).unwrap_err();
    assert!(matches!(err, McapError::Io { .. }), "{err}");
    assert_eq!(entries(&dir), vec!["run.mcap".to_string()]);
    assert_eq!(entries(&path), vec!["keep".to_string()]);
}

#[test]
fn an_existing_file_is_replaced_whole_or_kept() {
    let scene = clinic();
    let dir = temp_dir("replace");
    let path = dir.join("run.mcap");
    std::fs::write(&path, b"old").unwrap();
    // A rejected schedule keeps the old file as it was.
    let mut bad = schedule(&scene);
    bad.rows[3].angles[0] = 2.0; // beyond the 85° limit
    let err = write_mcap(&path, &scene, &bad, &events(), &McapOptions::default()).unwrap_err();
    assert!(matches!(err, McapError::Robot { row: 3, .. }), "{err}");
    assert_eq!(std::fs::read(&path).unwrap(), b"old");
    assert_eq!(entries(&dir), vec!["run.mcap".to_string()]);
    // A good one replaces it.
    write_mcap(&path, &scene, &schedule(&scene), &events(), &McapOptions::default()).unwrap();
    assert!(std::fs::read(&path).unwrap().starts_with(b"\x89MCAP0\r\n"));
    assert_eq!(entries(&dir), vec!["run.mcap".to_string()]);
}

#[test]
fn bad_inputs_are_typed_errors() {
    let scene = clinic();
    let dir = temp_dir("inputs");
    let path = dir.join("run.mcap");
    let opts = McapOptions::default();
    let good = schedule(&scene);

    let mut empty = good.clone();
    empty.rows.clear();
    assert!(matches!(write_mcap(&path, &scene, &empty, &[], &opts), Err(McapError::EmptySchedule)));

    let mut back = good.clone();
    back.rows[2].t = 0.1;
    assert!(matches!(write_mcap(&path, &scene, &back, &[], &opts), Err(McapError::BadRow { row: 2, .. })));

    let mut nan = good.clone();
    nan.rows[1].cables[0] = f64::NAN;
    assert!(matches!(write_mcap(&path, &scene, &nan, &[], &opts), Err(McapError::BadRow { row: 1, .. })));

    let mut short = good.clone();
    short.rows[4].angles.pop();
    assert!(matches!(write_mcap(&path, &scene, &short, &[], &opts), Err(McapError::BadRow { row: 4, .. })));

    let mut stage = good.clone();
    stage.rows[0].stage = Some(-5.0); // outside the stage travel
    assert!(matches!(write_mcap(&path, &scene, &stage, &[], &opts), Err(McapError::Robot { row: 0, .. })));

    let events = [Event::new(EventKind::Break, f64::INFINITY)];
    assert!(matches!(write_mcap(&path, &scene, &good, &events, &opts), Err(McapError::BadEvent { index: 0, .. })));

    let period = McapOptions { static_period: Some(0.0), ..McapOptions::default() };
    assert!(matches!(write_mcap(&path, &scene, &good, &[], &period), Err(McapError::BadOption { .. })));
    for rate in [0.0, -30.0, f64::NAN, f64::INFINITY] {
        let options = McapOptions { display_rate: Some(rate), ..McapOptions::default() };
        assert!(matches!(write_mcap(&path, &scene, &good, &[], &options), Err(McapError::BadOption { .. })), "{rate}");
    }

    assert!(entries(&dir).is_empty());
}
