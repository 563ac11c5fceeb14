//! Saving a [`LazyPrm`] to JSON and loading it back, possibly against another world.
//!
//! The file holds the space, the settings, the generator's exact position, the nodes and edges,
//! and the cached check results with the key of the world they belong to. Loading against the
//! same key keeps the cache; against another key (the next patient), or with a space whose
//! bounds or weights differ, every cached result is forgotten and re-checked lazily. Numbers are
//! written in shortest round-trip form and parsed exactly, so a loaded roadmap answers queries
//! exactly as the saved one would have.

use std::fs::File;
use std::io::{BufReader, BufWriter, Read, Write};
use std::path::Path;

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::space::PlanningSpace;

use super::nearest::PointSet;
use super::prm::{Edge, LazyPrm, PrmOptions, Status};
use super::rng::{PlannerRng, RngState};

/// Format name written in every roadmap file.
pub const FORMAT: &str = "swabplan-roadmap";
/// Version of the roadmap file format.
pub const VERSION: u32 = 1;

/// Why a roadmap could not be saved or loaded.
#[derive(Debug, Error)]
pub enum RoadmapError {
    /// Reading or writing the file failed.
    #[error("roadmap file: {0}")]
    Io(#[from] std::io::Error),
    /// The file is not valid JSON of the expected shape.
    #[error("roadmap file: {0}")]
    Json(#[from] serde_json::Error),
    /// Another format or format version.
    #[error("roadmap file: expected format `{FORMAT}` version {VERSION}, found `{format}` version {version}")]
    Format { format: String, version: u32 },
    /// The space's lower bounds, upper bounds and weights differ in length.
    #[error("roadmap file: space bounds and weights differ in length")]
    SpaceLengths,
    /// A node with the wrong number of coordinates, or one that is not finite.
    #[error("roadmap file: node {index} must have {dim} finite coordinates")]
    Node { index: usize, dim: usize },
    /// An edge joining a node to itself or to one the file does not have.
    #[error("roadmap file: edge {id} joins nodes {a} and {b} of {nodes}")]
    Edge { id: usize, a: u32, b: u32, nodes: usize },
    /// A status string (`node_status` or `edge_status`) with a character other than `u`, `v`, `x`.
    #[error("roadmap file: {field}: unknown status `{found}`")]
    Status { field: &'static str, found: char },
    /// A status string whose length is not the number of its nodes or edges.
    #[error("roadmap file: {field}: {found} entries for {expected} items")]
    StatusCount { field: &'static str, found: usize, expected: usize },
    /// The generator's key is not 64 hexadecimal digits.
    #[error("roadmap file: rng key must be 64 hex digits")]
    RngKey,
    /// The generator's word position is not a decimal u128.
    #[error("roadmap file: rng word_pos: {0}")]
    WordPos(#[source] std::num::ParseIntError),
    /// `max_edge` is zero, negative or NaN.
    #[error("roadmap file: max_edge must be positive")]
    MaxEdge,
    /// The file's space has another dimension than the one asked for.
    #[error("roadmap file has dimension {file}, the planning space has {space}")]
    DimensionMismatch {
        /// Dimension in the file.
        file: usize,
        /// Dimension of the space given to `load`.
        space: usize,
    },
}

#[derive(Serialize, Deserialize)]
struct SpaceFile {
    lower: Vec<f64>,
    upper: Vec<f64>,
    weights: Vec<f64>,
}

#[derive(Serialize, Deserialize)]
struct OptionsFile {
    seed: u64,
    neighbors: usize,
    batch: usize,
    max_edge: Option<f64>,
}

#[derive(Serialize, Deserialize)]
struct RngFile {
    /// The 32-byte key, hex.
    key: String,
    stream: u64,
    /// Word position (a u128, written as a decimal string: JSON numbers stop at u64).
    word_pos: String,
}

/// The file's shape. Status strings hold one character per node or edge: `u` unknown,
/// `v` valid, `x` invalid.
#[derive(Serialize, Deserialize)]
struct RoadmapFile {
    format: String,
    version: u32,
    /// The world the cached checks belong to.
    world: Option<String>,
    space: SpaceFile,
    options: OptionsFile,
    rng: RngFile,
    nodes: Vec<Vec<f64>>,
    node_status: String,
    edges: Vec<[u32; 2]>,
    edge_status: String,
}

fn status_char(s: Status) -> char {
    match s {
        Status::Unknown => 'u',
        Status::Valid => 'v',
        Status::Invalid => 'x',
    }
}

fn parse_status(s: &str, n: usize, field: &'static str) -> Result<Vec<Status>, RoadmapError> {
    let out: Vec<Status> = s
        .chars()
        .map(|c| match c {
            'u' => Ok(Status::Unknown),
            'v' => Ok(Status::Valid),
            'x' => Ok(Status::Invalid),
            found => Err(RoadmapError::Status { field, found }),
        })
        .collect::<Result<_, _>>()?;
    if out.len() != n {
        return Err(RoadmapError::StatusCount { field, found: out.len(), expected: n });
    }
    Ok(out)
}

impl LazyPrm {
    /// Writes the roadmap as JSON.
    pub fn save(&self, writer: impl Write) -> Result<(), RoadmapError> {
        let st = self.rng.state();
        let file = RoadmapFile {
            format: FORMAT.into(),
            version: VERSION,
            world: self.world.clone(),
            space: SpaceFile {
                lower: self.space.lower.clone(),
                upper: self.space.upper.clone(),
                weights: self.space.weights.clone(),
            },
            options: OptionsFile {
                seed: self.options.seed,
                neighbors: self.options.neighbors,
                batch: self.options.batch,
                max_edge: self.options.max_edge,
            },
            rng: RngFile {
                key: st.seed.iter().map(|b| format!("{b:02x}")).collect(),
                stream: st.stream,
                word_pos: st.word_pos.to_string(),
            },
            nodes: (0..self.node_count()).map(|i| self.points.get(i).to_vec()).collect(),
            node_status: self.node_status.iter().map(|&s| status_char(s)).collect(),
            edges: self.edges.iter().map(|e| [e.a, e.b]).collect(),
            edge_status: self.edges.iter().map(|e| status_char(e.status)).collect(),
        };
        let mut w = BufWriter::new(writer);
        serde_json::to_writer(&mut w, &file)?;
        w.flush()?;
        Ok(())
    }

    /// Writes the roadmap to a JSON file, whole or not at all (`files::atomic`: a registered
    /// temporary sibling, which the program removes when it stops early, synced and renamed
    /// over `path`).
    pub fn save_file(&self, path: impl AsRef<Path>) -> Result<(), RoadmapError> {
        let mut file = files::TempFile::create(path.as_ref())?;
        self.save(&mut file)?;
        Ok(file.commit()?)
    }

    /// Reads a roadmap for `space` and the world named `world`.
    ///
    /// The space must have the file's dimension. If the file's cache belongs to another world,
    /// or its bounds or weights differ from `space`, every cached check is forgotten (edge
    /// lengths are recomputed in the new metric; nodes outside the new bounds become invalid).
    pub fn load(reader: impl Read, space: &PlanningSpace, world: &str) -> Result<Self, RoadmapError> {
        let file: RoadmapFile = serde_json::from_reader(BufReader::new(reader))?;
        if file.format != FORMAT || file.version != VERSION {
            return Err(RoadmapError::Format { format: file.format, version: file.version });
        }
        let dim = file.space.lower.len();
        if file.space.upper.len() != dim || file.space.weights.len() != dim {
            return Err(RoadmapError::SpaceLengths);
        }
        if dim != space.dim() {
            return Err(RoadmapError::DimensionMismatch { file: dim, space: space.dim() });
        }
        let n = file.nodes.len();
        let mut points = PointSet::with_capacity(dim, n);
        for (i, q) in file.nodes.iter().enumerate() {
            if q.len() != dim || !q.iter().all(|v| v.is_finite()) {
                return Err(RoadmapError::Node { index: i, dim });
            }
            points.push(q);
        }
        let node_status = parse_status(&file.node_status, n, "node_status")?;
        let edge_status = parse_status(&file.edge_status, file.edges.len(), "edge_status")?;
        let mut adjacency = vec![Vec::new(); n];
        let mut edges = Vec::with_capacity(file.edges.len());
        for (id, (&[a, b], &status)) in file.edges.iter().zip(&edge_status).enumerate() {
            let (ua, ub) = (a as usize, b as usize);
            if ua >= n || ub >= n || ua == ub {
                return Err(RoadmapError::Edge { id, a, b, nodes: n });
            }
            let length = space.distance(points.get(ua), points.get(ub));
            edges.push(Edge { a, b, length, status });
            adjacency[ua].push(id as u32);
            adjacency[ub].push(id as u32);
        }
        let key = parse_key(&file.rng.key)?;
        let word_pos = file.rng.word_pos.parse::<u128>().map_err(RoadmapError::WordPos)?;
        let o = &file.options;
        if o.max_edge.is_some_and(|m| m.is_nan() || m <= 0.0) {
            return Err(RoadmapError::MaxEdge);
        }
        let options = PrmOptions { seed: o.seed, neighbors: o.neighbors, batch: o.batch, max_edge: o.max_edge };
        let same_space =
            file.space.lower == space.lower && file.space.upper == space.upper && file.space.weights == space.weights;
        let mut prm = LazyPrm {
            space: space.clone(),
            options,
            rng: PlannerRng::from_state(&RngState { seed: key, stream: file.rng.stream, word_pos }),
            points,
            node_status,
            edges,
            adjacency,
            world: file.world,
        };
        if !same_space {
            // Another metric or other bounds: nothing cached can be trusted.
            prm.world = None;
        }
        prm.set_world(world);
        Ok(prm)
    }

    /// Reads a roadmap from a JSON file (see [`LazyPrm::load`]).
    pub fn load_file(path: impl AsRef<Path>, space: &PlanningSpace, world: &str) -> Result<Self, RoadmapError> {
        Self::load(File::open(path)?, space, world)
    }
}

fn parse_key(hex: &str) -> Result<[u8; 32], RoadmapError> {
    let bad = || RoadmapError::RngKey;
    if hex.len() != 64 || !hex.is_ascii() {
        return Err(bad());
    }
    let mut key = [0u8; 32];
    for (i, k) in key.iter_mut().enumerate() {
        *k = u8::from_str_radix(&hex[2 * i..2 * i + 2], 16).map_err(|_| bad())?;
    }
    Ok(key)
}
