//! Finds where a field path (`sections[2].arc_length`) stands in YAML text.
//!
//! serde_yaml reports a value check that fails inside a mapping at the mapping's start, not at
//! the value; this walks the YAML events once more (only when there is an error to report) so
//! the message points at the offending value itself.

use saphyr_parser::{Event, Parser};

enum Frame {
    /// A mapping at `path`; `key` is the key whose value comes next, `None` while a key is due.
    Map {
        path: String,
        key: Option<String>,
    },
    Seq {
        path: String,
        index: usize,
    },
    /// A collection used as a mapping key: skipped, it has no field path.
    Key,
}

/// 1-based line and column of the node at `path` (serde_path_to_error's notation), if any.
pub(crate) fn locate(text: &str, path: &str) -> Option<(usize, usize)> {
    walk(text, path, false)
}

/// 1-based line and column of the mapping key that names the field at `path`, if any: where an
/// unknown field should be pointed at.
pub(crate) fn locate_key(text: &str, path: &str) -> Option<(usize, usize)> {
    walk(text, path, true)
}

fn walk(text: &str, path: &str, want_key: bool) -> Option<(usize, usize)> {
    let mut stack: Vec<Frame> = Vec::new();
    for event in Parser::new_from_str(text) {
        let (event, span) = event.ok()?;
        let here = (span.start.line(), span.start.col() + 1);
        let is_start = matches!(event, Event::MappingStart(..) | Event::SequenceStart(..));
        match event {
            Event::Scalar(..) | Event::Alias(..) | Event::MappingStart(..) | Event::SequenceStart(..) => {
                // A scalar in key position names the next value.
                if let Some(Frame::Map { path: parent, key: key @ None }) = stack.last_mut() {
                    if let Event::Scalar(v, ..) = &event {
                        if want_key && !path.is_empty() {
                            let named = if parent.is_empty() { v.to_string() } else { format!("{parent}.{v}") };
                            if named == path {
                                return Some(here);
                            }
                        }
                        *key = Some(v.to_string());
                    } else if is_start {
                        stack.push(Frame::Key);
                    }
                    continue;
                }
                let node = match stack.last() {
                    None => String::new(),
                    Some(Frame::Map { path: p, key: Some(k) }) if p.is_empty() => k.clone(),
                    Some(Frame::Map { path: p, key: Some(k) }) => format!("{p}.{k}"),
                    Some(Frame::Seq { path: p, index }) => format!("{p}[{index}]"),
                    Some(Frame::Map { key: None, .. }) => unreachable!("handled above"),
                    Some(Frame::Key) => {
                        if is_start {
                            stack.push(Frame::Key);
                        }
                        continue;
                    }
                };
                if node == path && !path.is_empty() && !want_key {
                    return Some(here);
                }
                match event {
                    Event::MappingStart(..) => stack.push(Frame::Map { path: node, key: None }),
                    Event::SequenceStart(..) => stack.push(Frame::Seq { path: node, index: 0 }),
                    _ => advance(&mut stack),
                }
            }
            Event::MappingEnd | Event::SequenceEnd => {
                let was_key = matches!(stack.pop(), Some(Frame::Key));
                if was_key {
                    if let Some(Frame::Map { key, .. }) = stack.last_mut() {
                        // The complex key's value follows; give it a name no path uses.
                        *key = Some("?".into());
                    }
                } else {
                    advance(&mut stack);
                }
            }
            _ => {}
        }
    }
    None
}

/// One value of the innermost collection has been read.
fn advance(stack: &mut [Frame]) {
    match stack.last_mut() {
        Some(Frame::Map { key, .. }) => *key = None,
        Some(Frame::Seq { index, .. }) => *index += 1,
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::locate;

    const TEXT: &str = "name: x\nsections:\n  - arc_length: 5\n    connector: -10\n  - { arc_length: 7, plane_deg: 3 }\ncables: [a, {b: [1, 2]}]\n";

    #[test]
    fn finds_block_and_flow_values() {
        assert_eq!(locate(TEXT, "name"), Some((1, 7)));
        assert_eq!(locate(TEXT, "sections"), Some((3, 3)));
        assert_eq!(locate(TEXT, "sections[0].connector"), Some((4, 16)));
        assert_eq!(locate(TEXT, "sections[1]"), Some((5, 5)));
        assert_eq!(locate(TEXT, "sections[1].plane_deg"), Some((5, 33)));
        assert_eq!(locate(TEXT, "cables[1].b[1]"), Some((6, 21)));
    }

    #[test]
    fn finds_keys() {
        assert_eq!(super::locate_key(TEXT, "sections[1].plane_deg"), Some((5, 22)));
        assert_eq!(super::locate_key(TEXT, "name"), Some((1, 1)));
    }

    #[test]
    fn unknown_paths_and_broken_text_give_none() {
        assert_eq!(locate(TEXT, "sections[2]"), None);
        assert_eq!(locate(TEXT, ""), None);
        assert_eq!(locate("a: [1, 2\n", "a[5]"), None);
    }

    #[test]
    fn complex_keys_do_not_derail_the_walk() {
        let text = "? [1, 2]\n: skipped\nafter: 3\n";
        assert_eq!(locate(text, "after"), Some((3, 8)));
    }
}
