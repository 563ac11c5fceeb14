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

    /// Fills in the line and column of the error's field from the file's text, for checks made
    /// after parsing (a cable naming a section that does not exist, say). A field the file
    /// leaves at its default is not in the text: then the nearest enclosing field that is
    /// (`tube` for `tube.bottom_thickness`), and the file's start for the whole file.
    pub fn located_in(mut self, text: &str) -> Self {
        let mut path = self.path.as_str();
        while self.location.is_none() && !path.is_empty() {
            self.location = crate::yaml_locate::locate(text, path);
            path = path.rfind(['.', '[']).map_or("", |i| &path[..i]);
        }
        if self.location.is_none() {
            self.location = Some((1, 1));
        }
        self
    }

    /// As [`located_in`](Self::located_in), but at the field's key rather than its value: for a
    /// key that should not be there (a misspelt parameter), whose value is beside the point.
    pub fn located_at_key_in(mut self, text: &str) -> Self {
        self.location = crate::yaml_locate::locate_key(text, &self.path);
        self.located_in(text)
    }
}

/// Parses YAML text into `T`, turning any failure into a located [`FileError`] naming `file`.
pub fn parse_yaml<T: DeserializeOwned>(text: &str, file: &Path) -> Result<T, FileError> {
    let de = serde_yaml::Deserializer::from_str(text);
    serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        let path = if path == "." { String::new() } else { path };
        let inner = e.into_inner();
        // The field's own position when it can be found, else wherever serde_yaml stopped.
        let message = bare_message(&inner.to_string());
        let found = if message.starts_with("unknown field") {
            crate::yaml_locate::locate_key(text, &path)
        } else {
            crate::yaml_locate::locate(text, &path)
        };
        let location = found.or(inner.location().map(|l| (l.line(), l.column())));
        FileError { file: file.to_path_buf(), location, message, path }
    })
}

/// serde_yaml's message without its own position suffix and path prefix, which `FileError`
/// prints in its fixed format instead.
fn bare_message(message: &str) -> String {
    let mut m = message;
    if let Some(i) = m.find(" at line ") {
        m = &m[..i];
    }
    if let Some((head, rest)) = m.split_once(": ") {
        let is_path = !head.is_empty()
            && head.chars().all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '.' | '[' | ']' | '-'));
        if is_path {
            m = rest;
        }
    }
    m.to_string()
}

/// Reads a file as UTF-8 text.
pub fn read_text(file: &Path) -> Result<String, FileError> {
    let bytes = std::fs::read(file).map_err(|e| FileError::new(file, "", format!("cannot read the file: {e}")))?;
    let text = String::from_utf8(bytes).map_err(|e| {
        FileError::new(file, "", format!("the file is not UTF-8 text (byte {})", e.utf8_error().valid_up_to()))
    })?;
    Ok(text)
}

/// Reads and parses a YAML file.
pub fn load_yaml<T: DeserializeOwned>(file: &Path) -> Result<T, FileError> {
    parse_yaml(&read_text(file)?, file)
}
