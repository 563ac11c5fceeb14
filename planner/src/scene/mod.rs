//! Scene files: the YAML format, its loader and the parametric head model.
//!
//! Where to look:
//! - [`file`](mod@file): the file's top level (robot, base, stage, start, margin, sections);
//! - [`load`]: [`load_scene`] / [`parse_scene`] and the resulting [`Scene`];
//! - [`head`]: the parametric head, its named regions and landmarks (corridor, targets);
//!   [`measured`]: a measured head file (`--head FILE`) that replaces the scene's head;
//! - [`swab`], [`holder`], [`tube`], [`furniture`]: the procedure's objects;
//! - [`shapes`]: obstacle shapes and the convex-piece builders; [`mesh`]: OBJ/STL reading;
//! - [`task`]: the task model (typed steps, their kinds and parameters), read with the scene;
//!   [`schema`]: the JSON Schema.
//!
//! The format is documented field by field in scenes/README.md. Units: mm, and degrees in the
//! file where a field's name ends in `_deg` (radians once loaded).

pub mod file;
pub mod furniture;
pub mod head;
pub mod holder;
pub mod load;
pub mod measured;
pub mod mesh;
pub mod paths;
pub mod schema;
pub mod shapes;
pub mod swab;
pub mod task;
pub mod tube;

pub use file::{SceneFile, DEFAULT_MARGIN};
pub use furniture::{DiscardBinGeometry, TableGeometry};
pub use head::{HeadLandmarks, HeadModel, SamplingTarget, HEAD_MESH_GROUP, HEAD_REGIONS};
pub use holder::HolderGeometry;
pub use load::{load_scene, load_scene_with_head, parse_scene, parse_scene_with_head, Scene, Stage};
pub use measured::{head_json_schema, load_head_file, HeadSource, MeasuredHead};
pub use schema::scene_json_schema;
pub use swab::SwabGeometry;
pub use task::{Region, Step, StepKind, TaskError, TaskStep};
pub use tube::{TubeGeometry, TUBE_WALL_PIECES};
