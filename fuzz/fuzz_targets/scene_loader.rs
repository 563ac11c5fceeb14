//! Fuzz target: any bytes as a scene file. The loader and the planner built from a loaded
//! scene (`tasks::Planner::from_scene`, which builds its collision world) must never panic;
//! errors are fine.
//!
//! The input is parsed as if it were `scenes/fuzz-input.yaml`, so relative paths resolve against
//! `scenes/` and inputs close to the shipped scenes reach the robot file (`robots/...`), the
//! meshes (`meshes/...`) and every post-parse check.

#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;

const SCENE_PATH: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../scenes/fuzz-input.yaml");

fuzz_target!(|data: &[u8]| {
    // Invalid UTF-8 is reported by `load_scene` before parsing; lossy text reaches the parser.
    let text = String::from_utf8_lossy(data);
    if let Ok(scene) = planner::scene::parse_scene(&text, Path::new(SCENE_PATH)) {
        let _ = tasks::Planner::from_scene(scene);
    }
});
