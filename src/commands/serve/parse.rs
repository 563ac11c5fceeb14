//! One input line to a request, or to the error answer's message: `line N, column C: field:
//! what was expected`.
//!
//! First the line as JSON (syntax, NaN and infinities are refused there: JSON has neither, and
//! a number too large for a float is out of range), so that the `id` of any object is known
//! for its answer; then the line again, as the request of its `type`, which refuses unknown
//! fields, wrong types and values outside their range at their own line and column.

use serde::de::DeserializeOwned;

use super::protocol::{
    AbortRequest, ConfirmRequest, ForceRequest, HeadRequest, HoldRequest, Id, PlanRequest, Request, ResumeRequest,
    ShutdownRequest, TYPES,
};

/// Longest line read (bytes); a longer one is refused whole.
pub const MAX_LINE: usize = 1 << 20;

/// A request read from line `line` (1-based), or why not.
#[derive(Debug, Clone)]
pub struct Parsed {
    pub line: usize,
    pub id: Option<Id>,
    pub request: Result<Request, String>,
}

/// Parses input line `line` (its bytes without the newline; `too_long` when it was cut at
/// [`MAX_LINE`]).
pub fn parse(line: usize, bytes: &[u8], too_long: bool) -> Parsed {
    let fail = |id: Option<Id>, message: String| Parsed { line, id, request: Err(message) };
    if too_long {
        return fail(None, format!("line {line}, column 1: expected a request of at most {MAX_LINE} bytes"));
    }
    let text = match std::str::from_utf8(bytes) {
        Ok(t) => t,
        Err(e) => {
            return fail(None, format!("line {line}, column {}: expected UTF-8 text", e.valid_up_to() + 1));
        }
    };
    if text.trim().is_empty() {
        return fail(None, format!("line {line}, column 1: expected a JSON object, got an empty line"));
    }
    let value: serde_json::Value = match serde_json::from_str(text) {
        Ok(v) => v,
        Err(e) => return fail(None, json_error(line, &e, None)),
    };
    let Some(object) = value.as_object() else {
        return fail(None, format!("line {line}, column 1: expected a JSON object with a `type`"));
    };
    let id = match object.get("id") {
        None | Some(serde_json::Value::Null) => None,
        Some(v) => match serde_json::from_value::<Id>(v.clone()) {
            Ok(id) => Some(id),
            Err(_) => return fail(None, format!("line {line}: id: expected a string or an integer (-2^63 to 2^63-1)")),
        },
    };
    let kind = match object.get("type") {
        Some(serde_json::Value::String(s)) => s.as_str(),
        Some(_) => return fail(id, format!("line {line}: type: expected a string, one of {}", TYPES.join(", "))),
        None => return fail(id, format!("line {line}: type: missing, expected one of {}", TYPES.join(", "))),
    };
    let request = match kind {
        "plan" => typed::<PlanRequest>(line, text).map(|_| Request::Plan),
        "confirm" => typed::<ConfirmRequest>(line, text).map(|_| Request::Confirm),
        "abort" => typed::<AbortRequest>(line, text).map(|r| Request::Abort { t: r.t.0 }),
        "force" => typed::<ForceRequest>(line, text).map(|r| Request::Force { t: r.t.0, force_n: r.force_n.0 }),
        "hold" => typed::<HoldRequest>(line, text).map(|r| Request::Hold { t: r.t.0 }),
        "resume" => typed::<ResumeRequest>(line, text).map(|_| Request::Resume),
        "head" => typed::<HeadRequest>(line, text).map(Request::Head),
        "shutdown" => typed::<ShutdownRequest>(line, text).map(|_| Request::Shutdown),
        other => {
            Err(format!("line {line}: type: unknown request type `{other}`, expected one of {}", TYPES.join(", ")))
        }
    };
    Parsed { line, id, request }
}

/// The line as the request type `T`, its errors with their field path.
fn typed<T: DeserializeOwned>(line: usize, text: &str) -> Result<T, String> {
    let mut de = serde_json::Deserializer::from_str(text);
    let value = serde_path_to_error::deserialize::<_, T>(&mut de).map_err(|e| {
        let path = e.path().to_string();
        json_error(line, e.inner(), Some(&path))
    })?;
    de.end().map_err(|e| json_error(line, &e, None))?;
    Ok(value)
}

/// `line N, column C: [path: ]what` from a serde_json error of the line's text (line 1 of it).
fn json_error(line: usize, e: &serde_json::Error, path: Option<&str>) -> String {
    let text = e.to_string();
    // serde_json appends " at line L column C": the position is given in front instead.
    let what = match text.rfind(" at line ") {
        Some(i) => &text[..i],
        None => text.as_str(),
    };
    let field = match path {
        Some(p) if !p.is_empty() && p != "." => format!("{p}: "),
        _ => String::new(),
    };
    format!("line {line}, column {}: {field}{what}", e.column().max(1))
}
