//! `swabplan schema`: the JSON Schema of scene files, for YAML editors to validate and complete.

use anyhow::Result;

#[derive(clap::Args)]
pub struct Args {}

pub fn run(_args: &Args) -> Result<()> {
    // A JSON Schema document, not a tool report: it keeps the schema's own `$schema` key and
    // carries the project's `schema_version` as an extra top-level key that validators ignore.
    let mut schema = planner::scene::scene_json_schema();
    if let Some(object) = schema.as_object_mut() {
        object.insert("schema_version".into(), crate::output::SCHEMA_VERSION.into());
    }
    crate::output::print_line(&serde_json::to_string_pretty(&schema)?)
}
