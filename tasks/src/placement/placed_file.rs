//! The placed scene file `swabplan place --out` writes: the source scene's YAML with
//! `platform.applied` set to the placement and every relative path (the robot file, mesh
//! files) rewritten relative to the output file's folder, under a header saying where it was
//! placed from; the source's regression `expect` block is left out (it was about the unplaced
//! scene). `run` on it plans what `place` found.

use std::path::{Component, Path, PathBuf};

use planner::geometry::Adjustment;
use planner::scene::file_key;
use planner::scene::Placement;
use serde_yaml::{Mapping, Value};
use thiserror::Error;

/// Why a placed scene could not be written.
#[derive(Debug, Error)]
pub enum PlacedFileError {
    #[error("reading {path} as YAML: {source}")]
    Yaml {
        path: PathBuf,
        #[source]
        source: serde_yaml::Error,
    },
    #[error("resolving {path}: {source}")]
    Path {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{0} has no `platform` block to record the placement in")]
    NoPlatform(PathBuf),
}

/// Decimals kept of a placement value in the file (mm, or degrees for yaw and tilt): the
/// search's candidates are snapped to them ([`snapped`]), so the file's values read back as the
/// very placement found.
const SNAP: f64 = 1e4;

/// The value written for adjustment `a`: its file unit, on the snap grid.
pub fn file_value(p: &Placement, a: Adjustment) -> f64 {
    (p.get_in_file_units(a) * SNAP).round() / SNAP
}

/// `p` with every value on the file's grid (1e-4 mm, 1e-4 deg): what a placed file reads back
/// as, exactly.
pub fn snapped(p: &Placement) -> Placement {
    let mut out = *p;
    for a in Adjustment::ALL {
        let v = file_value(p, a);
        out.set(a, a.from_file_units(v));
    }
    out
}

/// A measured head file (`--head FILE`): its text and path.
#[derive(Debug, Clone, Copy)]
pub struct HeadText<'a> {
    pub text: &'a str,
    pub path: &'a Path,
}

/// The placed scene's text: `text` is the scene file at `source`, the result is to be written
/// at `out`. With a measured `head`, its file's content becomes the placed scene's `head` block
/// (it replaced the scene's head when the placement was searched, so `run` on the placed file
/// plans the same head).
pub fn placed_scene_text(
    text: &str,
    source: &Path,
    out: &Path,
    p: &Placement,
    head: Option<HeadText<'_>>,
) -> Result<String, PlacedFileError> {
    let mut doc: Value =
        serde_yaml::from_str(text).map_err(|e| PlacedFileError::Yaml { path: source.to_path_buf(), source: e })?;
    let from_dir = folder(source)?;
    let to_dir = folder(out)?;
    if let Some(h) = head {
        let mut block: Value = serde_yaml::from_str(h.text)
            .map_err(|e| PlacedFileError::Yaml { path: h.path.to_path_buf(), source: e })?;
        // The head file's mesh is relative to the head file; `finish` rewrites the scene's
        // relative paths from the scene's folder, so make this one relative to that folder.
        let head_dir = folder(h.path)?;
        if let Some(m) = block.get_mut("mesh") {
            rebase(m, &head_dir, &from_dir)?;
        }
        if let Some(map) = doc.as_mapping_mut() {
            map.insert(Value::from("head"), block);
        }
    }
    let Some(platform) = doc.get_mut("platform").and_then(Value::as_mapping_mut) else {
        if *p == Placement::NOMINAL {
            return finish(doc, source, &from_dir, &to_dir);
        }
        return Err(PlacedFileError::NoPlatform(source.to_path_buf()));
    };
    let mut applied = Mapping::new();
    for a in Adjustment::ALL {
        applied.insert(Value::from(file_key(a)), Value::from(file_value(p, a)));
    }
    platform.insert(Value::from("applied"), Value::Mapping(applied));
    finish(doc, source, &from_dir, &to_dir)
}

fn finish(mut doc: Value, source: &Path, from_dir: &Path, to_dir: &Path) -> Result<String, PlacedFileError> {
    // A regression expectation was about the unplaced scene, not this one.
    if let Some(m) = doc.as_mapping_mut() {
        m.remove("expect");
    }
    let fix = |v: &mut Value| rebase(v, from_dir, to_dir);
    if let Some(r) = doc.get_mut("robot") {
        fix(r)?;
    }
    if let Some(m) = doc.get_mut("head").and_then(|h| h.get_mut("mesh")) {
        fix(m)?;
    }
    if let Some(obstacles) = doc.get_mut("obstacles").and_then(Value::as_sequence_mut) {
        for o in obstacles {
            let Some(shape) = o.get_mut("shape") else { continue };
            for key in ["convex_mesh", "mesh"] {
                if let Some(f) = shape.get_mut(key).and_then(|m| m.get_mut("file")) {
                    fix(f)?;
                }
            }
        }
    }
    let body =
        serde_yaml::to_string(&doc).map_err(|e| PlacedFileError::Yaml { path: source.to_path_buf(), source: e })?;
    Ok(format!(
        "# Placed by `swabplan place` from {}: the platform's adjustments are in platform.applied\n\
         # (mm, deg), applied when the scene is loaded; relative paths are relative to this file.\n{body}",
        source.display()
    ))
}

/// A relative path `v` (relative to `from_dir`) made relative to `to_dir`.
fn rebase(v: &mut Value, from_dir: &Path, to_dir: &Path) -> Result<(), PlacedFileError> {
    if let Some(s) = v.as_str() {
        let p = Path::new(s);
        if p.is_relative() {
            let target = from_dir.join(p);
            let target =
                target.canonicalize().map_err(|e| PlacedFileError::Path { path: target.clone(), source: e })?;
            *v = Value::from(relative(to_dir, &target).to_string_lossy().into_owned());
        }
    }
    Ok(())
}

/// The canonical folder of a file (the current folder for a bare name).
fn folder(file: &Path) -> Result<PathBuf, PlacedFileError> {
    let dir = match file.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    dir.canonicalize().map_err(|e| PlacedFileError::Path { path: dir.clone(), source: e })
}

/// `target` relative to `dir` (both absolute and canonical).
fn relative(dir: &Path, target: &Path) -> PathBuf {
    let a: Vec<Component> = dir.components().collect();
    let b: Vec<Component> = target.components().collect();
    let common = a.iter().zip(&b).take_while(|(x, y)| x == y).count();
    let mut out = PathBuf::new();
    for _ in common..a.len() {
        out.push("..");
    }
    for c in &b[common..] {
        out.push(c.as_os_str());
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_paths_climb_and_descend() {
        assert_eq!(relative(Path::new("/a/b/c"), Path::new("/a/x/y.yaml")), PathBuf::from("../../x/y.yaml"));
        assert_eq!(relative(Path::new("/a"), Path::new("/a/y.yaml")), PathBuf::from("y.yaml"));
    }

    #[test]
    fn snapped_values_read_back_exactly() {
        let p = Placement { x: 12.345_678_9, y: -0.1, height: 3.0, yaw: 0.123_456_789, tilt: -25f64.to_radians() };
        let s = snapped(&p);
        for a in Adjustment::ALL {
            let written = file_value(&s, a);
            let read = a.from_file_units(written);
            assert_eq!(read, s.get(a), "{a:?}");
        }
        assert_eq!(s.tilt, -25f64.to_radians());
    }
}
