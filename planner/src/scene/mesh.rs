//! Triangle meshes from files: Wavefront OBJ (through `tobj`) and STL, ascii or binary (through
//! `stl_io`). Both crates are small and maintained; `stl_io` has no dependencies and `tobj` is
//! used without its default `ahash` feature, so neither widens the build much. Writing our own
//! readers would save nothing and miss format corners (OBJ polygons, negative indices, binary
//! STL) that these handle.

use std::collections::HashMap;
use std::io::{BufReader, Cursor};
use std::path::{Path, PathBuf};

use nalgebra::Point3;
use serde::{Deserialize, Deserializer};

use super::paths::FilePath;

/// Files above this size are refused rather than read: a scene's meshes are small, and a huge
/// file is more likely a mistake than a model.
const MAX_MESH_BYTES: u64 = 64 * 1024 * 1024;

/// Why a mesh file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    #[error("cannot read `{}`: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("`{}` is {size} bytes; meshes above {MAX_MESH_BYTES} bytes are refused", path.display())]
    TooLarge { path: PathBuf, size: u64 },
    #[error("`{}`: expected a mesh file ending in .obj or .stl", path.display())]
    Extension { path: PathBuf },
    #[error("cannot read mesh `{}`: {source}", path.display())]
    Format {
        path: PathBuf,
        #[source]
        source: MeshFormatError,
    },
    #[error("mesh `{}`: {source}", path.display())]
    Defect {
        path: PathBuf,
        #[source]
        source: MeshDefect,
    },
}

/// What the OBJ or STL reader refused.
#[derive(Debug, thiserror::Error)]
pub enum MeshFormatError {
    #[error("{0}")]
    Obj(#[source] tobj::LoadError),
    #[error("{0}")]
    Stl(#[source] std::io::Error),
    #[error("too many vertices")]
    TooManyVertices,
}

/// What is wrong with a mesh that was read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MeshDefect {
    #[error("it has no triangles")]
    NoTriangles,
    #[error("vertex {vertex} is not finite")]
    NotFinite { vertex: Point3<f64> },
    #[error("triangle {triangle:?} refers to a vertex that does not exist ({vertices} vertices)")]
    MissingVertex { triangle: [u32; 3], vertices: usize },
    /// The first open edge (smallest vertex pair) and how many there are.
    #[error(
        "the mesh is not closed: edge between vertices {a} and {b} belongs to {triangles} triangle(s), \
         not 2 ({open_edges} such edges); a mesh obstacle must enclose a solid"
    )]
    NotClosed { a: u32, b: u32, triangles: u32, open_edges: usize },
}

/// A triangle mesh, in the units of its file (mm).
#[derive(Debug, Clone, PartialEq)]
pub struct MeshData {
    pub vertices: Vec<Point3<f64>>,
    pub triangles: Vec<[u32; 3]>,
}

impl MeshData {
    /// `Err` names an edge that is not shared by exactly two triangles: such a mesh does not
    /// enclose a solid.
    pub fn check_closed(&self) -> Result<(), MeshDefect> {
        let mut edges: HashMap<(u32, u32), u32> = HashMap::new();
        for t in &self.triangles {
            for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                *edges.entry((a.min(b), a.max(b))).or_insert(0) += 1;
            }
        }
        let mut open: Vec<_> = edges.into_iter().filter(|&(_, n)| n != 2).collect();
        open.sort_unstable();
        match open.first() {
            None => Ok(()),
            Some(&((a, b), triangles)) => Err(MeshDefect::NotClosed { a, b, triangles, open_edges: open.len() }),
        }
    }
}

/// Reads an OBJ or STL file (by extension, case-insensitive).
pub fn read_mesh(path: &Path) -> Result<MeshData, MeshError> {
    let ext = path.extension().map(|e| e.to_string_lossy().to_ascii_lowercase()).unwrap_or_default();
    let io = |source| MeshError::Io { path: path.to_path_buf(), source };
    let size = std::fs::metadata(path).map_err(io)?.len();
    if size > MAX_MESH_BYTES {
        return Err(MeshError::TooLarge { path: path.to_path_buf(), size });
    }
    let bytes = std::fs::read(path).map_err(io)?;
    let mesh = match ext.as_str() {
        "obj" => read_obj(&bytes),
        "stl" => read_stl(&bytes),
        _ => return Err(MeshError::Extension { path: path.to_path_buf() }),
    }
    .map_err(|source| MeshError::Format { path: path.to_path_buf(), source })?;
    validate(&mesh).map_err(|source| MeshError::Defect { path: path.to_path_buf(), source })?;
    Ok(mesh)
}

fn read_obj(bytes: &[u8]) -> Result<MeshData, MeshFormatError> {
    // Indices into positions (single_index off), polygons split into triangles; materials are
    // not needed and not loaded.
    let options = tobj::LoadOptions { triangulate: true, single_index: false, ..Default::default() };
    let mut reader = BufReader::new(Cursor::new(bytes));
    let (models, _) = tobj::load_obj_buf(&mut reader, &options, |_| Err(tobj::LoadError::OpenFileFailed))
        .map_err(MeshFormatError::Obj)?;
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    for m in &models {
        let offset = u32::try_from(vertices.len()).map_err(|_| MeshFormatError::TooManyVertices)?;
        for p in m.mesh.positions.chunks_exact(3) {
            vertices.push(Point3::new(f64::from(p[0]), f64::from(p[1]), f64::from(p[2])));
        }
        for t in m.mesh.indices.chunks_exact(3) {
            let shifted = |i: u32| i.checked_add(offset).ok_or(MeshFormatError::TooManyVertices);
            triangles.push([shifted(t[0])?, shifted(t[1])?, shifted(t[2])?]);
        }
    }
    Ok(MeshData { vertices, triangles })
}

fn read_stl(bytes: &[u8]) -> Result<MeshData, MeshFormatError> {
    let mut cursor = Cursor::new(bytes);
    let mesh = stl_io::read_stl(&mut cursor).map_err(MeshFormatError::Stl)?;
    let vertices =
        mesh.vertices.iter().map(|v| Point3::new(f64::from(v[0]), f64::from(v[1]), f64::from(v[2]))).collect();
    let mut triangles = Vec::with_capacity(mesh.faces.len());
    for f in &mesh.faces {
        let idx = |i: usize| u32::try_from(i).map_err(|_| MeshFormatError::TooManyVertices);
        triangles.push([idx(f.vertices[0])?, idx(f.vertices[1])?, idx(f.vertices[2])?]);
    }
    Ok(MeshData { vertices, triangles })
}

fn validate(mesh: &MeshData) -> Result<(), MeshDefect> {
    if mesh.triangles.is_empty() {
        return Err(MeshDefect::NoTriangles);
    }
    if let Some(p) = mesh.vertices.iter().find(|p| !p.iter().all(|c| c.is_finite())) {
        return Err(MeshDefect::NotFinite { vertex: *p });
    }
    let n = mesh.vertices.len();
    if let Some(t) = mesh.triangles.iter().find(|t| t.iter().any(|&i| i as usize >= n)) {
        return Err(MeshDefect::MissingVertex { triangle: *t, vertices: n });
    }
    Ok(())
}

/// A mesh file named in a scene, read while the scene is read (so an unreadable file is
/// reported at its name's line and column).
#[derive(Debug, Clone, PartialEq)]
pub struct MeshFile {
    pub file: FilePath,
    pub mesh: MeshData,
}

impl<'de> Deserialize<'de> for MeshFile {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let file = FilePath::deserialize(d)?;
        let mesh = read_mesh(&file.path).map_err(serde::de::Error::custom)?;
        Ok(Self { file, mesh })
    }
}

impl schemars::JsonSchema for MeshFile {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "MeshFile".into()
    }
    fn json_schema(_: &mut schemars::SchemaGenerator) -> schemars::Schema {
        schemars::json_schema!({
            "type": "string", "pattern": "(?i)\\.(obj|stl)$",
            "description": "an OBJ or STL mesh file (mm), relative to the scene file's folder unless absolute"
        })
    }
}
