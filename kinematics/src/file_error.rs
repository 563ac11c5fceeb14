//! Errors in user files, located as `FILE:LINE:COLUMN: field.path: what was expected`, and the
//! YAML reader that produces them. Shared by robot files and scene files.

use std::fmt;
use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;

/// A problem in a user file, with where it is.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub struct FileError {
    pub file: PathBuf,
    /// 1-based line and column, where the YAML parser knows them.
    pub location: Option<(usize, usize)>,
    /// Dotted path of the offending field (`sections[2].arc_length`), empty for the whole file.
    pub path: String,
    pub message: String,
}

impl fmt::Display for FileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some((line, column)) = self.location {
            write!(f, ":{line}:{column}")?;
        }
        if !self.path.is_empty() {
            write!(f, ": {}", self.path)?;
        }
        write!(f, ": {}", self.message)
    }
}

impl FileError {
    /// An error about the file as a whole or a field whose position is not known.
    pub fn new(file: impl Into<PathBuf>, path: impl Into<String>, message: impl Into<String>) -> Self {
        Self { file: file.into(), location: None, path: path.into(), message: message.into() }
    }
}

/// Parses YAML text into `T`, turning any failure into a located [`FileError`] naming `file`.
pub fn parse_yaml<T: DeserializeOwned>(text: &str, file: &Path) -> Result<T, FileError> {
    let de = serde_yaml::Deserializer::from_str(text);
    serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        let location = inner.location().map(|l| (l.line(), l.column()));
        let mut message = inner.to_string();
        // serde_yaml appends its own " at line L column C" and path prefix; keep the bare text.
        if let Some(i) = message.find(" at line ") {
            message.truncate(i);
        }
        let path = if path == "." { String::new() } else { path };
        if !path.is_empty() {
            if let Some(rest) = message.strip_prefix(&format!("{path}: ")) {
                message = rest.to_string();
            }
        }
        FileError { file: file.to_path_buf(), location, path, message }
    })
}

/// Reads and parses a YAML file.
pub fn load_yaml<T: DeserializeOwned>(file: &Path) -> Result<T, FileError> {
    let bytes = std::fs::read(file).map_err(|e| FileError::new(file, "", format!("cannot read the file: {e}")))?;
    let text = String::from_utf8(bytes).map_err(|e| {
        FileError::new(file, "", format!("the file is not UTF-8 text (byte {})", e.utf8_error().valid_up_to()))
    })?;
    parse_yaml(&text, file)
}
