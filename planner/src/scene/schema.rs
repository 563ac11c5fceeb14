//! The JSON Schema of scene files, derived from the serde types (for `swabplan schema`).

use super::file::SceneFile;

/// The scene file format as a JSON Schema (draft 2020-12) document.
pub fn scene_json_schema() -> serde_json::Value {
    schemars::schema_for!(SceneFile).to_value()
}
