//! Whole-or-nothing file output: every writer of the crate writes a temporary sibling of its
//! target and renames it over the target (atomic on one file system).
//!
//! The temporary files go through `kinematics::temp_files`, the process-wide registry that the
//! program's watchdog empties when it stops early (time limit, interrupt): see [`write_via_temp`].

use std::fs::{File, OpenOptions};
use std::path::{Path, PathBuf};

use kinematics::temp_files;

/// The name of the temporary sibling of `path`: `.NAME.tmp-PID` in the same directory, so the
/// rename never crosses file systems and two processes writing the same target do not share a
/// temporary.
fn sibling_name(path: &Path) -> std::io::Result<PathBuf> {
    let name = path
        .file_name()
        .ok_or_else(|| std::io::Error::new(std::io::ErrorKind::InvalidInput, "the path names no file"))?;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let mut tmp_name = std::ffi::OsString::from(".");
    tmp_name.push(name);
    tmp_name.push(format!(".tmp-{}", std::process::id()));
    Ok(dir.join(tmp_name))
}

/// Writes `path` whole or not at all: `write` fills the temporary sibling (and syncs it if it
/// wants; the file is closed when `write` drops it), then the sibling is renamed over `path`.
/// The sibling is created and renamed under the lock of `kinematics::temp_files`, and removed
/// on any failure; `io` turns the I/O errors of creating and renaming into the caller's error.
pub(crate) fn write_via_temp<T, E>(
    path: &Path,
    io: impl Fn(std::io::Error) -> E,
    write: impl FnOnce(File) -> Result<T, E>,
) -> Result<T, E> {
    let tmp = sibling_name(path).map_err(&io)?;
    let file = temp_files::create(&tmp, OpenOptions::new().write(true).create(true).truncate(true)).map_err(&io)?;
    let result = write(file).and_then(|value| temp_files::rename(&tmp, path).map(|()| value).map_err(&io));
    if result.is_err() {
        temp_files::discard(&tmp);
    }
    result
}
