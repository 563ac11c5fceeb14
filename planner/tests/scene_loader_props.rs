//! The short property-based version of the `scene_loader` fuzz target (fuzz/): every shipped
//! scene, mutated (bytes flipped, lines deleted or repeated, values replaced by odd ones: `.nan`,
//! `-1e308`, `~`, `[]`, very long strings, deep nesting...), loads or fails with an error located
//! as `FILE:LINE:COLUMN`, and neither loading nor building the collision world panics.

mod support;

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use proptest::prelude::*;

/// Values that a YAML scalar position may be replaced with.
const ODD_VALUES: &[&str] = &[
    ".nan",
    "-.inf",
    ".inf",
    "-1e308",
    "1e308",
    "1e400",
    "-0",
    "0",
    "5e-324",
    "~",
    "[]",
    "{}",
    "\"\"",
    "[.nan, .nan, .nan]",
    "[1e308, -1e308, 1e308]",
    "[0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]",
    "-9223372036854775809",
    "18446744073709551616",
    "0x7fffffffffffffff",
    "!!binary AAAA",
    "!custom 3",
    "*undefined_alias",
    "&anchor 1",
    "yes",
    "'\\u0000'",
    "\"\\u0000\\uFFFF\"",
    "|\n  block",
    "robots/cruciform.yaml",
    "meshes/cube.obj",
    "meshes/tetra.stl",
    "../../../../../dev/null",
    "/",
];

/// The shipped scenes, read once: (path, text).
fn scenes() -> &'static [(PathBuf, String)] {
    static SCENES: OnceLock<Vec<(PathBuf, String)>> = OnceLock::new();
    SCENES.get_or_init(|| {
        support::shipped_scenes()
            .into_iter()
            .map(|p| {
                let text = std::fs::read_to_string(&p).expect("scene");
                (p, text)
            })
            .collect()
    })
}

/// An odd value: one of [`ODD_VALUES`], or a long string or deep nesting.
fn odd_value(i: usize) -> String {
    match i.checked_sub(ODD_VALUES.len()) {
        None => ODD_VALUES[i].to_string(),
        Some(0) => "x".repeat(20_000),
        Some(1) => format!("{}{}", "[".repeat(300), "]".repeat(300)),
        Some(2) => format!("{}1{}", "{a: ".repeat(200), "}".repeat(200)),
        _ => format!("[{}]", vec!["1e308"; 2_000].join(", ")),
    }
}

const ODD_COUNT: usize = ODD_VALUES.len() + 4;

#[derive(Clone, Debug)]
enum Edit {
    /// XOR the byte at this (wrapped) index with a non-zero mask.
    FlipByte(usize, u8),
    DeleteLine(usize),
    RepeatLine(usize),
    /// Replace the value after the first `: ` (or `- `) of a line holding one.
    ReplaceValue(usize, usize),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        1 => (any::<usize>(), 1u8..=255).prop_map(|(i, m)| Edit::FlipByte(i, m)),
        1 => any::<usize>().prop_map(Edit::DeleteLine),
        1 => any::<usize>().prop_map(Edit::RepeatLine),
        3 => (any::<usize>(), 0..ODD_COUNT).prop_map(|(i, v)| Edit::ReplaceValue(i, v)),
    ]
}

fn apply(text: Vec<u8>, edit: &Edit) -> Vec<u8> {
    let mut lines: Vec<Vec<u8>> = text.split(|&b| b == b'\n').map(<[u8]>::to_vec).collect();
    match *edit {
        Edit::FlipByte(i, mask) => {
            let mut text = text;
            if !text.is_empty() {
                let i = i % text.len();
                text[i] ^= mask;
            }
            return text;
        }
        Edit::DeleteLine(i) => {
            let i = i % lines.len();
            lines.remove(i);
        }
        Edit::RepeatLine(i) => {
            let i = i % lines.len();
            let line = lines[i].clone();
            lines.insert(i, line);
        }
        Edit::ReplaceValue(i, v) => {
            let value_at = |l: &[u8]| {
                let colon = l.windows(2).position(|w| w == b": ").map(|p| p + 2);
                let dash = l.windows(2).position(|w| w == b"- ").map(|p| p + 2);
                colon.or(dash)
            };
            let candidates: Vec<usize> = (0..lines.len()).filter(|&k| value_at(&lines[k]).is_some()).collect();
            if let Some(&k) = candidates.get(i % candidates.len().max(1)) {
                let at = value_at(&lines[k]).expect("a value");
                lines[k].truncate(at);
                lines[k].extend_from_slice(odd_value(v).as_bytes());
            }
        }
    }
    lines.join(&b'\n')
}

/// Loads `text` as the scene file `path`; any error must be located and, printed, start with
/// `FILE:LINE:COLUMN: `.
fn check(text: &str, path: &Path) -> Result<(), TestCaseError> {
    match planner::scene::parse_scene(text, path) {
        Ok(scene) => {
            let _ = planner::collision::SceneCollision::new(&scene);
        }
        Err(e) => {
            let shown = e.to_string();
            // Found by this test: a check on a field the file leaves at its default, and a
            // solid with non-finite geometry, came without a line and column.
            let Some((line, column)) = e.location else {
                prop_assert!(false, "an error without its line and column: {shown}");
                return Ok(());
            };
            prop_assert!(line >= 1 && column >= 1, "{shown}");
            let prefix = format!("{}:{line}:{column}: ", e.file.display());
            prop_assert!(shown.starts_with(&prefix), "`{shown}` does not start with `{prefix}`");
            prop_assert!(!e.message.is_empty(), "{shown}");
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn mutated_shipped_scenes_load_or_fail_located_without_panicking(
        scene in any::<prop::sample::Index>(),
        edits in prop::collection::vec(edit(), 1..5),
    ) {
        let (path, text) = scene.get(scenes());
        let mut bytes = text.clone().into_bytes();
        for e in &edits {
            bytes = apply(bytes, e);
        }
        check(&String::from_utf8_lossy(&bytes), path)?;
    }
}

#[test]
fn the_shipped_scenes_themselves_load() {
    assert!(scenes().len() >= 8, "clinic and its variants");
    for (path, text) in scenes() {
        let scene = planner::scene::parse_scene(text, path).unwrap_or_else(|e| panic!("{e}"));
        planner::collision::SceneCollision::new(&scene).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    }
}

#[test]
fn every_odd_value_in_every_field_of_the_clinic_scene_fails_located_or_loads() {
    // Exhaustive over the clinic scene's value positions for a few of the odd values.
    let (path, text) = scenes().iter().find(|(p, _)| p.ends_with("clinic.yaml")).expect("clinic");
    let positions = text.lines().filter(|l| l.contains(": ") || l.contains("- ")).count();
    for v in [0, 3, 9, 10, ODD_VALUES.len(), ODD_VALUES.len() + 1] {
        for i in 0..positions {
            let bytes = apply(text.clone().into_bytes(), &Edit::ReplaceValue(i, v));
            if let Err(e) = check(&String::from_utf8_lossy(&bytes), path) {
                panic!("value {:?} at position {i}: {e}", odd_value(v).chars().take(40).collect::<String>());
            }
        }
    }
}
