//! Writing a file whole or not at all: into a temporary file in the same directory, then a
//! rename over the target (atomic on one file system), so a reader never sees partial output.

use std::io::Write;
use std::path::Path;

use super::ScheduleError;

/// Writes `contents` to `path` via a temporary sibling and a rename.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<(), ScheduleError> {
    let io = |source| ScheduleError::Io { path: path.to_path_buf(), source };
    let tmp = crate::atomic_file::temp_sibling(path).map_err(io)?;
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(contents)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(io(e));
    }
    Ok(())
}
