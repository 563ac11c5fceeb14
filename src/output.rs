//! JSON output: one object per line, each with `schema_version` first; [`location`]: where
//! output files go, checked before any work; [`table`]: text tables whose columns line up.

pub mod location;
pub mod table;

use serde::Serialize;

/// The one version of every JSON object printed or written (see [`tasks::SCHEMA_VERSION`]).
pub use tasks::SCHEMA_VERSION;

/// Wraps a payload so that `schema_version` leads the printed object.
#[derive(Serialize)]
struct Versioned<'a, T: Serialize> {
    schema_version: u32,
    #[serde(flatten)]
    payload: &'a T,
}

/// Prints `payload` as one line of JSON with `schema_version`.
pub fn print_json<T: Serialize>(payload: &T) -> anyhow::Result<()> {
    let line = serde_json::to_string(&Versioned { schema_version: SCHEMA_VERSION, payload })?;
    print_line(&line)
}

/// Writes one line to stdout; a closed pipe is an error, not a panic as with `println!`.
pub fn print_line(line: &str) -> anyhow::Result<()> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    writeln!(out, "{line}")?;
    out.flush()?;
    Ok(())
}

/// A frame's origin and z axis, as the commands print it.
#[derive(Serialize)]
pub struct FrameJson {
    pub position: [f64; 3],
    pub axis: [f64; 3],
}

impl From<&nalgebra::Isometry3<f64>> for FrameJson {
    fn from(f: &nalgebra::Isometry3<f64>) -> Self {
        let p = f.translation.vector;
        let z = f.rotation * nalgebra::Vector3::z();
        Self { position: [p.x, p.y, p.z], axis: [z.x, z.y, z.z] }
    }
}
