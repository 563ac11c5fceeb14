//! Reading a scene: the file's types turned into the [`Scene`] the planner uses, every check
//! reported as a located [`FileError`].

use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Translation3, Unit, Vector3};

use files::error::{parse_yaml, read_text};
use files::FileError;
use kinematics::Robot;

use super::file::{RobotRef, SceneFile};
use super::furniture::{DiscardBinError, DiscardBinGeometry, TableGeometry};
use super::head::{HeadError, HeadModel};
use super::holder::{HolderError, HolderGeometry};
use super::measured::{load_head_file, HeadSource, MeasuredHead};
use super::paths::BaseDirGuard;
use super::platform::{build_platform, Placement, Platform, PlatformError};
use super::swab::{SwabError, SwabGeometry};
use super::task::{parse_task, Step};
use super::tube::{TubeError, TubeGeometry};
use crate::geometry::{Rides, Rig, RigPoses, Shape, Solid};

/// The insertion stage.
#[derive(Debug, Clone, PartialEq)]
pub struct Stage {
    /// Unit direction in the base frame.
    pub direction: Unit<Vector3<f64>>,
    /// `[min, max]` (mm).
    pub travel: [f64; 2],
    pub max_speed: f64,
    pub max_accel: f64,
}

/// A loaded scene. Units: mm and radians; poses map the named frames (`world_from_base`).
#[derive(Debug, Clone)]
pub struct Scene {
    /// The scene file.
    pub source: PathBuf,
    pub robot: Robot,
    /// The robot file, when the robot is not inline.
    pub robot_source: Option<PathBuf>,
    /// The base at stage position 0 (`rigs.world_from_platform()` · the file's `base`).
    pub world_from_base: Isometry3<f64>,
    /// Where the platform and the head are. As loaded: the platform at the file's
    /// `platform.applied` placement (the identity, the file's layout, without one) and the head
    /// where the file puts it; [`Scene::posed`] moves them.
    pub rigs: RigPoses,
    /// The platform's adjustments (the `platform` block; nothing adjustable without one).
    pub platform: Platform,
    /// The platform's objects in the file's layout (the identity placement): what every
    /// re-pose starts from.
    pub layout: PlatformLayout,
    pub stage: Option<Stage>,
    /// Start angle of each section (rad).
    pub start: Vec<f64>,
    /// Start stage position (mm; 0 without a stage).
    pub start_stage: f64,
    pub margin: f64,
    /// Every obstacle solid: the head's regions, holder, tube, rack, table, bin and `obstacles`.
    pub solids: Vec<Solid>,
    pub swab: SwabGeometry,
    pub holder: HolderGeometry,
    pub tube: TubeGeometry,
    pub table: Option<TableGeometry>,
    pub discard_bin: Option<DiscardBinGeometry>,
    pub head: HeadModel,
    /// Where the head came from: the scene file's `head`, or a measured head file that replaced
    /// it (with the anatomy it left at the defaults).
    pub head_source: HeadSource,
    /// The task's steps, typed, with their defaults.
    pub task: Vec<Step>,
    /// The file's `expect` block (a regression expectation, read by `tasks::regression`), as
    /// YAML.
    pub expect: Option<serde_yaml::Value>,
}

/// The objects that ride the platform, as the file writes them (the platform rigs at the
/// identity).
#[derive(Debug, Clone)]
pub struct PlatformLayout {
    pub world_from_base: Isometry3<f64>,
    pub holder: HolderGeometry,
    pub tube: TubeGeometry,
    pub table: Option<TableGeometry>,
    pub discard_bin: Option<DiscardBinGeometry>,
}

impl Scene {
    /// The base frame with the stage at `position` mm (the parked base when there is no stage).
    pub fn world_from_base_at(&self, position: f64) -> Isometry3<f64> {
        match &self.stage {
            Some(s) => {
                self.world_from_base
                    * Isometry3::from_parts(Translation3::from(s.direction.into_inner() * position), Default::default())
            }
            None => self.world_from_base,
        }
    }

    /// The scene with its platform and head at `rigs`. Every platform pose is applied to the
    /// file's layout ([`Scene::layout`], whatever the scene's current poses), each object by the
    /// rig it rides, and every derived point (the swab in its holder, the tube's rim, the head's
    /// corridor and targets, the base) is recomputed by the loader's formulas from the new
    /// poses, so the result equals, to rounding, the scene whose file writes the moved poses.
    pub fn posed(&self, rigs: &RigPoses) -> Scene {
        let (l, f) = (&self.layout, &self.platform.furniture);
        Scene {
            world_from_base: rigs.world_from_platform() * l.world_from_base,
            rigs: *rigs,
            solids: self.solids.iter().map(|s| s.posed(&rigs.get(s.rig))).collect(),
            holder: l.holder.transformed(&rigs.platform(f.holder)),
            tube: l.tube.transformed(&rigs.platform(f.tube)),
            table: l.table.as_ref().map(|t| t.transformed(&rigs.platform(f.table))),
            discard_bin: l.discard_bin.as_ref().map(|b| b.transformed(&rigs.platform(f.discard_bin))),
            head: self.head.with_pose(&rigs.world_from_head),
            ..self.clone()
        }
    }

    /// The rig poses of `placement` with the head where it is now.
    pub fn placement_rigs(&self, placement: &Placement) -> RigPoses {
        placement.rig_poses(&self.layout.world_from_base, self.rigs.world_from_head)
    }

    /// The solids of one group (a head region, `holder`, an obstacle's name...).
    pub fn solids_in<'a>(&'a self, group: &'a str) -> impl Iterator<Item = &'a Solid> + 'a {
        self.solids.iter().filter(move |s| s.group == group)
    }
}

/// Reads a scene file.
pub fn load_scene(path: impl AsRef<Path>) -> Result<Scene, FileError> {
    let path = path.as_ref();
    let text = read_text(path)?;
    parse_scene(&text, path)
}

/// Reads a scene file with its head replaced by a measured head file (see
/// [`super::load_head_file`]): the scene's `head` block is not used at all; head errors are located
/// in the head file.
pub fn load_scene_with_head(scene_path: impl AsRef<Path>, head_path: impl AsRef<Path>) -> Result<Scene, FileError> {
    let head = load_head_file(head_path)?;
    let path = scene_path.as_ref();
    let text = read_text(path)?;
    parse_scene_with_head(&text, path, &head)
}

/// As [`parse_scene`], the head replaced by `head`.
pub fn parse_scene_with_head(text: &str, path: &Path, head: &MeasuredHead) -> Result<Scene, FileError> {
    build(parse_file(text, path)?, text, path, Some(head))
}

/// Parses scene text; `path` names the file in errors and relative paths resolve against its
/// folder.
pub fn parse_scene(text: &str, path: &Path) -> Result<Scene, FileError> {
    build(parse_file(text, path)?, text, path, None)
}

/// A scene part's build error that names its field (`head.mouth.height`...).
trait NamesField: std::fmt::Display {
    fn field(&self) -> String;
}

macro_rules! names_field {
    ($($t:ty),*) => {
        $(impl NamesField for $t {
            fn field(&self) -> String {
                <$t>::field(self)
            }
        })*
    };
}
names_field!(SwabError, HeadError, HolderError, TubeError, DiscardBinError, PlatformError);

fn parse_file(text: &str, path: &Path) -> Result<SceneFile, FileError> {
    let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let _guard = BaseDirGuard::set(&dir);
    parse_yaml(text, path)
}

fn build(f: SceneFile, text: &str, path: &Path, measured: Option<&MeasuredHead>) -> Result<Scene, FileError> {
    // Post-parse checks know their field; `located_in` finds its line and column in the text.
    let err = |field: String, message: String| FileError::new(path, field, message).located_in(text);
    let located = |e: &dyn NamesField| err(e.field(), e.to_string());

    let (robot, robot_source) = match f.robot {
        RobotRef::File(file) => (kinematics::load_robot(&file.path)?, Some(file.path)),
        RobotRef::Inline(r) => {
            let robot = r.into_robot(path).map_err(|e| {
                let field = if e.path.is_empty() { "robot".to_string() } else { format!("robot.{}", e.path) };
                err(field, e.message)
            })?;
            (robot, None)
        }
    };
    let world_from_base = f.base.to_isometry().map_err(|m| err("base".into(), m.to_string()))?;

    let stage = match &f.stage {
        None => None,
        Some(s) => {
            let v = s.direction.map_or_else(Vector3::z, |d| d.to_vector());
            let n = v.norm();
            if !(n > 1e-9 && n.is_finite()) {
                return Err(err("stage.direction".into(), "expected a non-zero direction".into()));
            }
            let travel = [s.travel[0].0, s.travel[1].0];
            if travel[0] >= travel[1] {
                return Err(err("stage.travel".into(), "expected [min, max] with min < max".into()));
            }
            Some(Stage {
                direction: Unit::new_normalize(v / n),
                travel,
                max_speed: s.max_speed.0,
                max_accel: s.max_accel.0,
            })
        }
    };

    let start = match &f.start_deg {
        None => vec![0.0; robot.dof()],
        Some(a) => {
            if a.len() != robot.dof() {
                return Err(err(
                    "start_deg".into(),
                    format!("expected {} angles, one per section, got {}", robot.dof(), a.len()),
                ));
            }
            a.iter().map(|d| d.0.to_radians()).collect()
        }
    };
    robot.check_angles(&start).map_err(|e| err("start_deg".into(), e.to_string()))?;
    let start_stage = f.start_stage.map_or(0.0, |s| s.0);
    match &stage {
        Some(s) if !(s.travel[0]..=s.travel[1]).contains(&start_stage) => {
            return Err(err(
                "start_stage".into(),
                format!("expected a position within the stage travel [{}, {}] mm", s.travel[0], s.travel[1]),
            ))
        }
        None if start_stage != 0.0 => {
            return Err(err("start_stage".into(), "the scene has no stage; expected 0 or nothing".into()))
        }
        _ => {}
    }

    let margin = f.margin.0;
    let swab = SwabGeometry::from_file(&f.swab).map_err(|e| located(&e))?;
    // A measured head's errors are about its own file.
    let head_pair = |field: String, message: String| match measured {
        Some(m) => m.error(&field, message),
        None => err(field, message),
    };
    let head_err = |e: HeadError| head_pair(e.field(), e.to_string());
    let head_file = measured.map_or(&f.head, |m| &m.head);
    let (head, mut solids) = HeadModel::build(head_file, swab.tip_radius + margin).map_err(head_err)?;
    let (holder, s) = HolderGeometry::build(&f.holder, &swab, margin).map_err(|e| located(&e))?;
    solids.extend(s);
    let (tube, s) = TubeGeometry::build(&f.tube, &swab, margin).map_err(|e| located(&e))?;
    solids.extend(s);
    let table = match &f.table {
        Some(t) => {
            let (g, s) = TableGeometry::build(t).map_err(|e| err("table.pose".into(), e.to_string()))?;
            solids.extend(s);
            Some(g)
        }
        None => None,
    };
    let discard_bin = match &f.discard_bin {
        Some(b) => {
            let (g, s) = DiscardBinGeometry::build(b).map_err(|e| located(&e))?;
            solids.extend(s);
            Some(g)
        }
        None => None,
    };
    let obstacle_names: Vec<&str> = f.obstacles.iter().map(|o| o.name.as_str()).collect();
    let (platform, riding_obstacles) = match &f.platform {
        None => (Platform::default(), Default::default()),
        Some(p) => build_platform(p, &obstacle_names).map_err(|e| located(&e))?,
    };
    let furniture = platform.furniture;
    for s in &mut solids {
        let rides = match s.group.as_str() {
            "holder" => furniture.holder,
            "tube" | "rack" => furniture.tube,
            "table" => furniture.table,
            "discard_bin" => furniture.discard_bin,
            _ => continue,
        };
        // Built on the whole platform at the identity: rig_from_shape is the layout's pose.
        s.rig = Rig::riding(rides);
    }
    for (i, o) in f.obstacles.iter().enumerate() {
        if o.name.is_empty() {
            return Err(err(format!("obstacles[{i}].name"), "expected a non-empty name".into()));
        }
        if solids.iter().any(|s| s.name == o.name || s.group == o.name) {
            return Err(err(
                format!("obstacles[{i}].name"),
                format!("`{}` is already the name of another solid or group of the scene", o.name),
            ));
        }
        let pose = o.pose.to_isometry().map_err(|m| err(format!("obstacles[{i}].pose"), m.to_string()))?;
        let shape = o.shape.to_shape().map_err(|e| (e.field(), e.to_string())).map_err(|(field, m)| {
            let at = if field.is_empty() {
                format!("obstacles[{i}].shape")
            } else {
                format!("obstacles[{i}].shape.{field}")
            };
            err(at, m)
        })?;
        let rides = riding_obstacles.get(&o.name).copied().unwrap_or(Rides::NONE);
        solids.push(Solid::on_rig(
            o.name.clone(),
            o.name.clone(),
            Rig::riding(rides),
            &Isometry3::identity(),
            pose,
            shape,
        ));
    }
    // Absurd sizes (1e300 mm) pass the per-field checks but overflow; refuse them here rather
    // than hand non-finite geometry to the collision model.
    if let Some(s) = solids.iter().find(|s| !solid_is_finite(s)) {
        // The field the solid comes from: its obstacle entry, the head, or its own section.
        let field = match f.obstacles.iter().position(|o| o.name == s.group) {
            Some(i) => format!("obstacles[{i}]"),
            None if super::HEAD_REGIONS.contains(&s.group.as_str()) || s.group == super::HEAD_MESH_GROUP => {
                "head".into()
            }
            None => s.group.clone(),
        };
        let message = format!("solid `{}` has non-finite geometry: a size or position is far too large", s.name);
        return Err(if field == "head" { head_pair(field, message) } else { err(field, message) });
    }
    for t in head.landmarks.targets() {
        if !t.point.iter().all(|c| c.is_finite()) {
            return Err(head_pair(
                "head".into(),
                "the head's landmarks are not finite: a size is far too large".into(),
            ));
        }
    }
    let head_source = match measured {
        Some(m) => HeadSource::Measured { file: m.source.clone(), assumed: m.assumed.clone() },
        None => HeadSource::Scene,
    };

    let task = parse_task(&f.task).map_err(|e| {
        let located = FileError::new(path, e.path(), e.message());
        if e.at_key() {
            located.located_at_key_in(text)
        } else {
            located.located_in(text)
        }
    })?;

    let layout = PlatformLayout {
        world_from_base,
        holder: holder.clone(),
        tube: tube.clone(),
        table: table.clone(),
        discard_bin: discard_bin.clone(),
    };
    let applied = platform.applied;
    let scene = Scene {
        source: path.to_path_buf(),
        robot,
        robot_source,
        world_from_base,
        rigs: RigPoses::with_head(head.world_from_head),
        platform,
        layout,
        stage,
        start,
        start_stage,
        margin,
        solids,
        swab,
        holder,
        tube,
        table,
        discard_bin,
        head,
        head_source,
        task,
        expect: f.expect,
    };
    // Only a placement that moves something re-poses (the nominal one keeps the file's values
    // bit for bit).
    if applied == Placement::NOMINAL {
        Ok(scene)
    } else {
        let rigs = scene.placement_rigs(&applied);
        Ok(scene.posed(&rigs))
    }
}

fn solid_is_finite(s: &Solid) -> bool {
    let pose = s.world_from_shape.translation.vector.iter().chain(s.world_from_shape.rotation.coords.iter());
    let pose_ok = pose.into_iter().all(|c| c.is_finite());
    let shape_ok = match &s.shape {
        Shape::Cuboid { half_extents } => half_extents.iter().all(|c| c.is_finite()),
        Shape::Ball { radius } => radius.is_finite(),
        Shape::Cylinder { radius, half_height } => radius.is_finite() && half_height.is_finite(),
        Shape::Capsule { radius, half_length } => radius.is_finite() && half_length.is_finite(),
        Shape::ConvexHull { points } => points.iter().all(|p| p.iter().all(|c| c.is_finite())),
        Shape::TriMesh { vertices, .. } => vertices.iter().all(|p| p.iter().all(|c| c.is_finite())),
        Shape::MeshRegion { mesh, grown, .. } => {
            grown.is_finite() && mesh.vertices.iter().all(|p| p.iter().all(|c| c.is_finite()))
        }
        Shape::MeshInterior { mesh } => mesh.vertices.iter().all(|p| p.iter().all(|c| c.is_finite())),
    };
    pose_ok && shape_ok
}
