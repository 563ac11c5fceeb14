//! Whole-or-nothing file output: every writer of the crate writes a temporary sibling of its
//! target and renames it over the target (atomic on one file system).

use std::path::{Path, PathBuf};

/// The temporary sibling of `path`: `.NAME.tmp-PID` in the same directory, so the rename never
/// crosses file systems and two processes writing the same target do not share a temporary.
pub(crate) fn temp_sibling(path: &Path) -> std::io::Result<PathBuf> {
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
