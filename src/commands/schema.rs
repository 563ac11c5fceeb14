//! `swabplan schema [scene|head|serve]`: the JSON Schema of scene files, of measured head files
//! (`--head FILE`), for YAML editors to validate and complete, or of `serve`'s requests and answers.

use anyhow::Result;

/// Which file format.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum Format {
    /// Scene files.
    Scene,
    /// Measured head files (`run`/`dry-run --head FILE`).
    Head,
    /// The requests and answers of `swabplan serve`.
    Serve,
}

#[derive(clap::Args)]
pub struct Args {
    /// The file format whose schema to print.
    #[arg(value_enum, default_value = "scene")]
    format: Format,
}

pub fn run(args: &Args) -> Result<()> {
    // A JSON Schema document, not a tool report: it keeps the schema's own `$schema` key and
    // carries the project's `schema_version` as an extra top-level key that validators ignore.
    let mut schema = match args.format {
        Format::Scene => planner::scene::scene_json_schema(),
        Format::Head => planner::scene::head_json_schema(),
        Format::Serve => super::serve::protocol::json_schema(),
    };
    if let Some(object) = schema.as_object_mut() {
        object.insert("schema_version".into(), crate::output::SCHEMA_VERSION.into());
    }
    crate::output::print_line(&serde_json::to_string_pretty(&schema)?)
}
