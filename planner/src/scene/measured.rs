//! A measured head (`--head FILE`): the input a perception pipeline writes for one patient. Its
//! fields are those of the scene's `head` block ([`HeadFile`], the same serde type, so the same
//! names, checks and located errors), at the file's top level; `pose` (with a position and a
//! rotation) and `mouth.height` (the measured opening) are required. It replaces the scene's head
//! entirely: every anatomy parameter the file leaves out takes [`HeadFile`]'s default and is
//! listed in [`MeasuredHead::assumed`] (dotted names, `tonsils.gap`), so the output can say what
//! was not measured.
//!
//! Where to look: [`load_head_file`] / [`parse_head_file`]; [`HeadSource`] (what a [`Scene`]'s
//! head came from); [`head_json_schema`].
//!
//! [`Scene`]: super::Scene

use std::path::{Path, PathBuf};

use serde_json::Value as Json;
use serde_yaml::Value;

use files::error::{parse_yaml, read_text};
use files::FileError;

use super::head::HeadFile;

/// The fields a measurement must give (dotted paths), with what each is.
pub const REQUIRED: [(&str, &str); 3] = [
    ("pose.position", "the head frame's origin in the world (mm): the centre of the mouth opening"),
    ("pose.rpy_deg", "the head frame's orientation in the world (degrees; or `pose.quaternion`)"),
    ("mouth.height", "the measured mouth opening (mm, between the incisal edges)"),
];

/// The top-level [`HeadFile`] fields that are not anatomy: the pose (measured), the extra
/// turns after it (0 unless given: the pose is the measurement) and the optional mesh with its
/// error.
const NOT_ANATOMY: [&str; 5] = ["pose", "pitch_deg", "yaw_deg", "mesh", "mesh_error_mm"];

/// A head file as read: the head's parameters and what was left at its defaults.
#[derive(Debug, Clone)]
pub struct MeasuredHead {
    /// The file, for errors and the output.
    pub source: PathBuf,
    /// Its text: errors found when the head is built are located in it.
    pub text: String,
    pub head: HeadFile,
    /// Every anatomy parameter the file leaves out (so at its default), as a dotted name, in
    /// the order of [`HeadFile`]'s fields.
    pub assumed: Vec<String>,
}

impl MeasuredHead {
    /// An error about `field` of the head (a path inside the head file, or `head.`-prefixed as
    /// the head model names them), located in the file's text.
    pub fn error(&self, field: &str, message: impl Into<String>) -> FileError {
        let field = field.strip_prefix("head.").or_else(|| field.strip_prefix("head")).unwrap_or(field);
        FileError::new(&self.source, field, message).located_in(&self.text)
    }
}

/// Where a scene's head came from.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum HeadSource {
    /// The scene file's `head` block.
    #[default]
    Scene,
    /// A head file that replaced it.
    Measured {
        file: PathBuf,
        /// The anatomy left at its defaults ([`MeasuredHead::assumed`]).
        assumed: Vec<String>,
    },
}

impl HeadSource {
    /// The head file, when the head is a measured one.
    pub fn file(&self) -> Option<&Path> {
        match self {
            HeadSource::Scene => None,
            HeadSource::Measured { file, .. } => Some(file),
        }
    }

    /// The defaulted anatomy of a measured head; `None` for the scene's own head.
    pub fn assumed(&self) -> Option<&[String]> {
        match self {
            HeadSource::Scene => None,
            HeadSource::Measured { assumed, .. } => Some(assumed),
        }
    }
}

/// Reads a head file (YAML or JSON).
pub fn load_head_file(path: impl AsRef<Path>) -> Result<MeasuredHead, FileError> {
    let path = path.as_ref();
    let text = read_text(path)?;
    parse_head_file(&text, path)
}

/// Parses head-file text; `path` names the file in errors.
pub fn parse_head_file(text: &str, path: &Path) -> Result<MeasuredHead, FileError> {
    // The typed read first: a typo'd key, a NaN or a negative size is reported at its place.
    let head: HeadFile = parse_yaml(text, path)?;
    let raw: Value = parse_yaml(text, path)?;
    let given = |dotted: &str| lookup(&raw, dotted).is_some();
    for (field, what) in REQUIRED {
        let present = given(field) || (field == "pose.rpy_deg" && given("pose.quaternion"));
        if !present {
            return Err(FileError::new(path, field, format!("missing: expected {what}")).located_in(text));
        }
    }
    let assumed = anatomy_fields().into_iter().filter(|f| !given(f)).collect();
    Ok(MeasuredHead { source: path.to_path_buf(), text: text.to_string(), head, assumed })
}

/// The value at a dotted path of a YAML mapping.
fn lookup<'a>(v: &'a Value, dotted: &str) -> Option<&'a Value> {
    dotted.split('.').try_fold(v, |v, key| v.as_mapping()?.get(key))
}

/// Every anatomy parameter of [`HeadFile`] as a dotted name (`oral_depth`, `tonsils.gap`), read
/// off its JSON Schema so that the list follows the serde type instead of repeating it.
pub fn anatomy_fields() -> Vec<String> {
    let schema = schemars::schema_for!(HeadFile).to_value();
    let defs = schema.get("$defs");
    let resolve = |s: &Json| -> Option<Json> {
        match s.get("$ref").and_then(Json::as_str) {
            Some(r) => defs?.get(r.rsplit('/').next()?).cloned(),
            None => Some(s.clone()),
        }
    };
    let mut out = Vec::new();
    let Some(props) = schema.get("properties").and_then(Json::as_object) else { return out };
    for (name, s) in props {
        if NOT_ANATOMY.contains(&name.as_str()) {
            continue;
        }
        match resolve(s).as_ref().and_then(|s| s.get("properties")).and_then(Json::as_object) {
            Some(group) => out.extend(group.keys().map(|k| format!("{name}.{k}"))),
            None => out.push(name.clone()),
        }
    }
    out
}

/// The head file format as a JSON Schema (draft 2020-12): the scene's `head` block with the
/// measured fields required.
pub fn head_json_schema() -> Json {
    let mut schema = schemars::schema_for!(HeadFile).to_value();
    if let Some(top) = schema.as_object_mut() {
        top.insert("title".into(), "HeadMeasurement".into());
        top.insert(
            "description".into(),
            "A measured head (`--head FILE`): the scene's `head` block at the top level; `pose` (position and \
             rpy_deg or quaternion) and `mouth.height` required, every other parameter optional (its default \
             is then listed as assumed). It replaces the scene's head."
                .into(),
        );
        top.insert("required".into(), serde_json::json!(["pose", "mouth"]));
    }
    // `pose` and `mouth` are shared definitions of the scene schema too: required here only, by
    // inlining each with its required members.
    for (field, def, required) in [("pose", "PoseFile", vec!["position"]), ("mouth", "Mouth", vec!["height"])] {
        let Some(mut inline) = schema.get("$defs").and_then(|d| d.get(def)).cloned() else { continue };
        if let Some(o) = inline.as_object_mut() {
            o.insert("required".into(), serde_json::json!(required));
            if field == "pose" {
                o.insert(
                    "anyOf".into(),
                    serde_json::json!([{ "required": ["rpy_deg"] }, { "required": ["quaternion"] }]),
                );
            }
        }
        if let Some(p) = schema.get_mut("properties").and_then(|p| p.get_mut(field)) {
            *p = inline;
        }
    }
    schema
}
