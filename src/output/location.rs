//! Where a command writes, checked before any work is done, with one rule for every command:
//! a missing directory on the way to an output (the output directory of `run`, the parent of
//! an output file) is created; an output file may not be a directory and an output directory
//! may not be a file; the directory must take a new file (probed with a temporary file that is
//! removed at once). Each failure is one sentence naming the user's path.

use std::path::Path;

use anyhow::Result;

use crate::exit::InvalidInput;

/// Prepares the directory of the output file `path` (given as `flag`).
pub fn output_file(flag: &str, path: &Path) -> Result<()> {
    if path.is_dir() {
        return Err(InvalidInput(format!("{flag} {}: is a directory, not a file", path.display())).into());
    }
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    directory(flag, path, dir)?;
    probe(flag, path, path)
}

/// Prepares the output directory `dir` (given as `flag`) for the files `own`: besides them it
/// must hold nothing, unless `force`.
pub fn output_dir(flag: &str, dir: &Path, own: &[&str], force: bool) -> Result<()> {
    directory(flag, dir, dir)?;
    if !force {
        let entries = std::fs::read_dir(dir).map_err(|e| sentence(flag, dir, "cannot read the directory", &e))?;
        let mut other: Vec<String> = entries
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| !own.contains(&n.as_str()))
            .collect();
        if !other.is_empty() {
            other.sort();
            let shown = other.iter().take(3).cloned().collect::<Vec<_>>().join(", ");
            let more = if other.len() > 3 { format!(" and {} more", other.len() - 3) } else { String::new() };
            return Err(InvalidInput(format!(
                "{flag} {}: the directory holds files that are not this command's ({shown}{more}); give a new or empty directory, or --force to write there anyway",
                dir.display()
            ))
            .into());
        }
    }
    probe(flag, dir, &dir.join(own.first().copied().unwrap_or("output")))
}

/// `dir` exists as a directory afterwards (created with its parents when missing).
fn directory(flag: &str, named: &Path, dir: &Path) -> Result<()> {
    if dir.is_dir() {
        return Ok(());
    }
    if dir.exists() {
        let what = if named == dir { "is a file, not a directory" } else { "its directory is a file" };
        return Err(InvalidInput(format!("{flag} {}: {what}", named.display())).into());
    }
    std::fs::create_dir_all(dir).map_err(|e| sentence(flag, named, "cannot create the directory", &e))
}

/// A temporary file beside `target` can be created (and is removed again).
fn probe(flag: &str, named: &Path, target: &Path) -> Result<()> {
    files::TempFile::create(target).map(drop).map_err(|e| sentence(flag, named, "cannot write there", &e))
}

/// One sentence: the OS's words for `e` without their "(os error N)".
fn sentence(flag: &str, named: &Path, what: &str, e: &std::io::Error) -> anyhow::Error {
    let os = e.to_string();
    let os = os.split(" (os error").next().unwrap_or_default().to_lowercase();
    anyhow::anyhow!("{flag} {}: {what} ({os})", named.display())
}
