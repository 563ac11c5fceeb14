//! File references inside a scene: relative to the scene file's folder, checked while the scene
//! is read so that a missing file is reported at the line and column of its name.

use std::cell::RefCell;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Deserializer};

thread_local! {
    // The folder relative paths are resolved against while a scene is being read. A thread-local
    // because serde's `Deserialize` has no context argument; `BaseDirGuard` scopes it.
    static BASE_DIR: RefCell<Option<PathBuf>> = const { RefCell::new(None) };
}

/// Sets the folder relative paths resolve against until the guard is dropped.
pub(crate) struct BaseDirGuard {
    previous: Option<PathBuf>,
}

impl BaseDirGuard {
    pub(crate) fn set(dir: &Path) -> Self {
        let previous = BASE_DIR.with(|b| b.replace(Some(dir.to_path_buf())));
        Self { previous }
    }
}

impl Drop for BaseDirGuard {
    fn drop(&mut self) {
        let previous = self.previous.take();
        BASE_DIR.with(|b| *b.borrow_mut() = previous);
    }
}

/// `path` resolved against the scene's folder (unchanged when absolute).
pub(crate) fn resolve(path: &str) -> PathBuf {
    let p = Path::new(path);
    if p.is_absolute() {
        return p.to_path_buf();
    }
    BASE_DIR.with(|b| match &*b.borrow() {
        Some(dir) => dir.join(p),
        None => p.to_path_buf(),
    })
}

/// A path to an existing file, as written in the scene (`written`) and resolved (`path`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FilePath {
    pub written: String,
    pub path: PathBuf,
}

impl<'de> Deserialize<'de> for FilePath {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let written = String::deserialize(d)?;
        FilePath::existing(&written).map_err(serde::de::Error::custom)
    }
}

/// Why a path written in a scene does not name a file.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum FilePathError {
    #[error("expected a file path, got an empty string")]
    Empty,
    #[error("`{}` is not a file", path.display())]
    NotAFile { path: PathBuf },
    #[error("file `{}` does not exist", path.display())]
    Missing { path: PathBuf },
}

impl FilePath {
    /// Resolves `written` and checks that it names a file.
    pub(crate) fn existing(written: &str) -> Result<Self, FilePathError> {
        if written.is_empty() {
            return Err(FilePathError::Empty);
        }
        let path = resolve(written);
        if path.is_file() {
            Ok(Self { written: written.to_string(), path })
        } else if path.exists() {
            Err(FilePathError::NotAFile { path })
        } else {
            Err(FilePathError::Missing { path })
        }
    }
}

impl schemars::JsonSchema for FilePath {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "FilePath".into()
    }
    fn json_schema(_: &mut schemars::SchemaGenerator) -> schemars::Schema {
        schemars::json_schema!({
            "type": "string", "minLength": 1,
            "description": "a file path, relative to the scene file's folder unless absolute"
        })
    }
}
