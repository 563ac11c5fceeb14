//! One `task` entry as written: a mapping with a `kind` and that kind's parameters, read into a
//! typed [`Step`](super::Step) by the loader (see [`super`] for each kind's parameters).

use std::collections::BTreeMap;

use schemars::{json_schema, JsonSchema, Schema, SchemaGenerator};
use serde::Deserialize;

use super::StepKind;

/// One step of the task, as written.
#[derive(Debug, Clone, PartialEq, Deserialize, JsonSchema)]
pub struct TaskStep {
    /// What the step does.
    #[schemars(schema_with = "kind_schema")]
    pub kind: String,
    /// The kind's parameters (checked by the loader against the kind).
    #[serde(flatten)]
    #[schemars(with = "BTreeMap<String, serde_json::Value>")]
    pub params: BTreeMap<String, serde_yaml::Value>,
}

/// The step kinds as a string enum, for editors.
fn kind_schema(_: &mut SchemaGenerator) -> Schema {
    let kinds: Vec<&str> = StepKind::ALL.iter().map(|k| k.name()).collect();
    json_schema!({
        "description": "What the step does; its parameters: insert { standoff }, sample { regions, strokes, stroke_length, press_depth | press_force_n, min_stroke_length, abort_force_n }, break { angle_deg, direction }, move { to }, dwell { seconds }; the others none.",
        "type": "string",
        "enum": kinds,
    })
}
