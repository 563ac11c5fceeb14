//! Scene files: the YAML format, its loader and the parametric head model.
//!
//! Where to look:
//! - `file`: the file's top level (robot, base, stage, start, margin, sections);
//! - `load`: [`load_scene`] / [`parse_scene`] and the resulting [`Scene`];
//! - [`head`]: the parametric head, its named regions and landmarks (corridor, targets);
//!   `measured`: a measured head file (`--head FILE`) that replaces the scene's head;
//! - `swab`, `holder`, `tube`, `furniture`: the procedure's objects;
//! - `shapes`: obstacle shapes and the convex-piece builders; `mesh`: OBJ/STL reading;
//! - `platform`: the platform's adjustments (the `platform` block), [`Placement`] and the
//!   composition that poses the platform's rigs;
//! - [`task`]: the task model (typed steps, their kinds and parameters), read with the scene;
//!   `schema`: the JSON Schema;
//! - `tissue`: the patient's contact stiffness per sampled region (`head.tissue`);
//! - `uncertainty`: the error of a reported head pose (`head.uncertainty`) and the margin it
//!   adds to a certification against the report.
//!
//! The format is documented field by field in scenes/README.md. Units: mm, and degrees in the
//! file where a field's name ends in `_deg` (radians once loaded).

mod file;
mod furniture;
pub mod head;
pub mod head_mesh;
mod holder;
mod load;
mod measured;
mod mesh;
mod paths;
mod platform;
mod schema;
mod shapes;
mod swab;
pub mod task;
mod tissue;
mod tube;
mod uncertainty;

pub use file::{SceneFile, DEFAULT_MARGIN};
pub use furniture::{DiscardBinError, DiscardBinGeometry, TableGeometry};
pub use head::{HeadError, HeadLandmarks, HeadModel, SamplingTarget, HEAD_MESH_GROUP, HEAD_REGIONS};
pub use holder::{HolderError, HolderGeometry};
pub use load::{load_scene, load_scene_with_head, parse_scene, parse_scene_with_head, PlatformLayout, Scene, Stage};
pub use measured::{anatomy_fields, head_json_schema, load_head_file, parse_head_file, HeadSource, MeasuredHead};
pub use mesh::MeshData;
pub use platform::{file_key, Placement, Platform, PlatformError, MM_PER_DEG};
pub use schema::scene_json_schema;
pub use swab::{SwabError, SwabGeometry};
pub use task::{Region, Step, StepKind, TaskError, TaskStep};
pub use tissue::{RegionTissue, TissueFile, DEFAULT_STIFFNESS_N_PER_MM};
pub use tube::{TubeError, TubeGeometry, TUBE_WALL_PIECES};
pub use uncertainty::{PoseUncertainty, DEFAULT_ANGLE_ERROR_DEG, DEFAULT_POSITION_ERROR_MM};
