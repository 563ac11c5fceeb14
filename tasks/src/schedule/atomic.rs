//! Writing a file whole or not at all: into a temporary file in the same directory, then a
//! rename over the target (atomic on one file system), so a reader never sees partial output.

use std::io::Write;
use std::path::Path;

use super::ScheduleError;

/// Writes `contents` to `path` via a temporary sibling and a rename (registered as a temporary
/// file meanwhile, so a program stopped early removes it: `crate::atomic_file`).
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<(), ScheduleError> {
    let io = |source| ScheduleError::Io { path: path.to_path_buf(), source };
    crate::atomic_file::write_via_temp(path, io, |mut f| {
        f.write_all(contents).map_err(io)?;
        f.sync_all().map_err(io)
    })
}
