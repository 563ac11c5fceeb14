//! The parametric human head: convex solids for each named region of the mouth and throat, the
//! face and skull around the mouth opening, and the landmarks planning needs (the corridor from
//! the mouth opening to the posterior pharyngeal wall and the sampling targets).
//!
//! Head frame: origin at the centre of the mouth opening, in the plane of the lips' front; x out
//! of the mouth (toward the robot), y to the patient's left, z up. The upper jaw's parts (upper
//! lip and teeth, palate, uvula, arches, tonsils, pharynx) are placed from the upper incisal edge
//! at z = +h/2 and the lower jaw's (lower lip and teeth, tongue, chin) from the lower incisal
//! edge at z = −h/2, h being the mouth opening height: opening the mouth drops the mandible.
//!
//! Corridor: the straight line from the opening centre through the middle of the gap between
//! the uvula's tip and the tongue's dorsum (at the uvula's depth), ending on the posterior wall.
//! Every region is a solid (boxes, capsules, convex hulls), so a point inside any part collides.
//!
//! Sources of the defaults (domain.md unless said): oral depth 88 mm (incisors to posterior wall,
//! mean of men 91.2 and women 84.5); arches 27.0 (palatoglossal) and 15.5 mm (palatopharyngeal)
//! apart, tonsils 22.4 mm apart; uvula 8.0 × 12.5 mm; hard palate 44.9 mm; soft palate 34.4 mm
//! long and 9.0 mm thick; head length 188 and breadth 150 mm (mean of the British men's and
//! women's 50th percentiles); mouth opening 45 mm (between the women's 44.3 and men's 51.3 mm
//! means, a comfortable opening rather than the maximum). The rest are typical adult values
//! (dental and anthropometric textbooks), marked "typical" below; they shape the parts around
//! the corridor and matter less.

use nalgebra::{Isometry3, Point3, Translation3, Unit, UnitQuaternion, Vector3};
use schemars::JsonSchema;
use serde::Deserialize;

use files::values::{AngleDeg, NonNegative, Positive};
use files::PoseFile;

use super::head_mesh::{
    check_landmarks, label, region_solids, triangulate_parts, HeadMeshError, LandmarksInHead, Parametric, Triangulated,
};
use super::mesh::{MeshData, MeshDefect, MeshFile};
use super::shapes::{aabb, capsule, hull, place_on_head, Part};
use super::tissue::TissueFile;
use super::uncertainty::PoseUncertainty;
use crate::geometry::{Shape, Solid};

/// The fixed names of the head's regions (`Solid::group`).
pub const HEAD_REGIONS: [&str; 16] = [
    "lip_upper",
    "lip_lower",
    "teeth_upper",
    "teeth_lower",
    "tongue",
    "hard_palate",
    "soft_palate",
    "uvula",
    "cheek_left",
    "cheek_right",
    "palatoglossal_arch_left",
    "palatoglossal_arch_right",
    "tonsil_left",
    "tonsil_right",
    "posterior_wall",
    "face",
];

/// The group of the inside of a head given as a mesh (`head/mesh/inside`); its surface is
/// split into the regions of [`HEAD_REGIONS`].
pub const HEAD_MESH_GROUP: &str = "head_mesh";

/// A parameter group: every field optional in the file, defaulting to the value given.
macro_rules! params {
    ($(#[$doc:meta])* $name:ident { $($(#[$fdoc:meta])* $field:ident : $ty:ident = $default:expr),* $(,)? }) => {
        $(#[$doc])*
        #[derive(Debug, Clone, PartialEq, Deserialize, JsonSchema)]
        #[serde(deny_unknown_fields, default)]
        pub struct $name {
            $($(#[$fdoc])* pub $field: $ty,)*
        }
        impl Default for $name {
            fn default() -> Self {
                Self { $($field: $ty($default),)* }
            }
        }
    };
}

params!(
    /// Overall head size (mm).
    HeadSize {
        /// Glabella to back of the head; 188 (British 50th percentiles, men 195, women 180).
        length: Positive = 188.0,
        /// Widest breadth; 150 (men 155, women 145).
        breadth: Positive = 150.0,
        /// Chin (menton) to vertex with the mouth closed; 225 (typical).
        height: Positive = 225.0,
        /// Lower incisal edge to the bottom of the chin; 45 (typical).
        chin_height: Positive = 45.0,
    }
);

params!(
    /// The mouth opening (mm).
    Mouth {
        /// Between the corners of the mouth; 50 (typical).
        width: Positive = 50.0,
        /// Between the upper and lower incisal edges; 45 (see the module's sources).
        height: Positive = 45.0,
    }
);

params!(
    /// The lips (mm): each a rounded edge around the opening and a body above/below it.
    Lips {
        /// Front to back: the lips' front is the opening plane, the incisors sit this far behind; 10 (typical).
        thickness: Positive = 10.0,
        /// Height of each lip from the opening's edge (upper: to the nose); 15 (typical philtrum).
        height: Positive = 15.0,
    }
);

params!(
    /// The dental arches (mm), each an incisor block and two molar blocks.
    Teeth {
        /// Crown height; 10 (typical).
        crown_height: Positive = 10.0,
        /// Gum and bone above (upper) or below (lower) the crowns; 8 (typical).
        alveolar_height: Positive = 8.0,
        /// Front-to-back thickness of the incisors; 8 (typical).
        incisor_thickness: Positive = 8.0,
        /// Outer width across the molars; 54 (typical).
        arch_width: Positive = 54.0,
        /// Incisors' front to the back of the last molars; 45 (typical).
        arch_depth: Positive = 45.0,
        /// Width of the molar row; 10 (typical).
        molar_width: Positive = 10.0,
    }
);

params!(
    /// The tongue (mm), a convex hull lying in the lower arch.
    Tongue {
        /// 40 (typical, fits inside the lower molars).
        width: Positive = 40.0,
        /// Dorsum above the lower incisal edge, mouth open and tongue relaxed; 6 (typical).
        dorsum_height: Positive = 6.0,
        /// Dorsum to the floor of the mouth; 35 (typical).
        thickness: Positive = 35.0,
        /// How far the tongue base falls behind the dorsum toward the pharynx; 18 (typical).
        base_drop: Positive = 18.0,
        /// Gap between the fallen tongue base and the posterior wall; 6 (typical oropharyngeal airway).
        base_from_wall: Positive = 6.0,
    }
);

params!(
    /// The hard palate (mm): a slab rising from behind the upper incisors to its back edge.
    HardPalate {
        /// 45 (CT morphometry 44.9 ± 3.8).
        length: Positive = 45.0,
        /// Height of its back edge above the upper incisal edge; 20 (typical palatal height).
        height: Positive = 20.0,
        /// 10 (typical).
        thickness: Positive = 10.0,
    }
);

params!(
    /// The soft palate (mm, degrees), hanging back and down from the hard palate's back edge.
    SoftPalate {
        /// 34 (CT morphometry 34.4 ± 6.1).
        length: Positive = 34.0,
        /// 9 (CT morphometry 9.0 ± 3.3).
        thickness: Positive = 9.0,
        /// Angle below the hard palate's plane: 45 with the palate raised ("ah"), about 50-55 at rest (typical).
        angle_deg: Positive = 45.0,
    }
);

params!(
    /// The uvula (mm), hanging from the soft palate's free edge.
    Uvula {
        /// From the soft palate's edge to its tip; 12.5 (12.5 ± 2.7).
        length: Positive = 12.5,
        /// 8 (8.0 ± 1.2).
        width: Positive = 8.0,
    }
);

params!(
    /// The cheeks (mm): the inner surface starts at the corners of the mouth.
    Cheeks {
        /// 20 (typical).
        thickness: Positive = 20.0,
    }
);

params!(
    /// The palatoglossal arches (anterior pillars, mm): vertical folds either side of the corridor.
    Arches {
        /// Between the arches; 27 (27.0 ± 4.3).
        gap: Positive = 27.0,
        /// Front-to-back thickness; 6 (typical).
        thickness: Positive = 6.0,
        /// Lateral extent from the free edge; 15 (typical).
        depth: Positive = 15.0,
        /// Distance of the arch's centre in front of the posterior wall; 24 (typical).
        from_wall: Positive = 24.0,
    }
);

params!(
    /// The palatine tonsils (mm): vertical capsules between the arches.
    Tonsils {
        /// Between their medial surfaces; 22.4 (22.4 ± 5.6).
        gap: Positive = 22.4,
        /// 7 (typical).
        radius: Positive = 7.0,
        /// Overall height; 24 (typical).
        height: Positive = 24.0,
        /// Distance of their axes in front of the posterior wall; 13 (typical).
        from_wall: Positive = 13.0,
    }
);

params!(
    /// The posterior pharyngeal wall and the palatopharyngeal folds (posterior pillars) before it (mm).
    PosteriorWall {
        /// 20 (typical).
        thickness: Positive = 20.0,
        /// Width of the wall solid; 90 (typical, reaching the cheeks).
        width: Positive = 90.0,
        /// Between the palatopharyngeal folds; 15.5 (15.5 ± 3.4).
        palatopharyngeal_gap: Positive = 15.5,
        /// Front-to-back thickness of the folds; 6 (typical).
        fold_thickness: Positive = 6.0,
    }
);

params!(
    /// The nose (mm), the part of the face that stands out furthest toward the robot.
    Nose {
        /// Tip in front of the lips' plane; 20 (typical).
        protrusion: Positive = 20.0,
        /// Alar width; 34 (typical).
        width: Positive = 34.0,
        /// Base (subnasale) to bridge; 50 (typical).
        length: Positive = 50.0,
    }
);

/// The `head` section: where the head is and its parameters. Every field has a default (an
/// adult median head); `mesh` replaces the parametric solids by one closed mesh (in the head
/// frame), the parameters then only placing the landmarks.
#[derive(Debug, Clone, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct HeadFile {
    /// The head frame in the world (at the mouth opening's centre, x out of the mouth).
    pub pose: PoseFile,
    /// Tilts the head back (chin up) for positive values, about the head frame's y axis through
    /// the mouth opening's centre, after `pose` (degrees).
    pub pitch_deg: AngleDeg,
    /// Turns the face toward the patient's left for positive values, about the head frame's z
    /// axis, after `pose` and before the pitch (degrees).
    pub yaw_deg: AngleDeg,
    pub size: HeadSize,
    pub mouth: Mouth,
    /// Incisors to the posterior pharyngeal wall along the corridor (mm); 88.
    pub oral_depth: Positive,
    pub lips: Lips,
    pub teeth: Teeth,
    pub tongue: Tongue,
    pub hard_palate: HardPalate,
    pub soft_palate: SoftPalate,
    pub uvula: Uvula,
    pub cheeks: Cheeks,
    pub palatoglossal_arches: Arches,
    pub tonsils: Tonsils,
    pub posterior_wall: PosteriorWall,
    pub nose: Nose,
    /// The tissue's contact stiffness per sampled region (N/mm); a missing region takes the
    /// default and is listed as assumed.
    pub tissue: TissueFile,
    /// The error of the reported pose (`super::uncertainty`); assumed when not given.
    pub uncertainty: PoseUncertainty,
    /// A closed mesh of the head (a scan, in the head frame) instead of the parametric solids;
    /// its triangles are labelled by region from the parameters (`super::head_mesh`).
    pub mesh: Option<MeshFile>,
    /// How far the mesh may be from the true surface (mm): the scan's or the triangulation's
    /// error. Required with `mesh`; every region of the mesh counts as grown by it.
    pub mesh_error_mm: Option<NonNegative>,
}

impl Default for HeadFile {
    fn default() -> Self {
        Self {
            pose: PoseFile::default(),
            pitch_deg: AngleDeg(0.0),
            yaw_deg: AngleDeg(0.0),
            size: HeadSize::default(),
            mouth: Mouth::default(),
            oral_depth: Positive(88.0),
            lips: Lips::default(),
            teeth: Teeth::default(),
            tongue: Tongue::default(),
            hard_palate: HardPalate::default(),
            soft_palate: SoftPalate::default(),
            uvula: Uvula::default(),
            cheeks: Cheeks::default(),
            palatoglossal_arches: Arches::default(),
            tonsils: Tonsils::default(),
            posterior_wall: PosteriorWall::default(),
            nose: Nose::default(),
            tissue: TissueFile::default(),
            uncertainty: PoseUncertainty::default(),
            mesh: None,
            mesh_error_mm: None,
        }
    }
}

/// A point to wipe, on a region's surface, with the surface's outward normal (into the cavity).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SamplingTarget {
    pub region: &'static str,
    pub point: Point3<f64>,
    pub normal: Unit<Vector3<f64>>,
}

/// Landmarks in the world frame.
#[derive(Debug, Clone, PartialEq)]
pub struct HeadLandmarks {
    /// Centre of the mouth opening (the head frame's origin); the corridor starts here.
    pub mouth_centre: Point3<f64>,
    /// Unit direction of the corridor, into the mouth.
    pub corridor_direction: Unit<Vector3<f64>>,
    /// From the mouth centre to the posterior wall along the corridor (mm).
    pub corridor_length: f64,
    /// The lowest point of the uvula.
    pub uvula_tip: Point3<f64>,
    /// Where the corridor meets the posterior wall.
    pub posterior_wall: SamplingTarget,
    /// Medial surface of the left tonsil, at the corridor's height.
    pub tonsil_left: SamplingTarget,
    pub tonsil_right: SamplingTarget,
}

impl HeadLandmarks {
    /// The corridor's axis point at `depth` mm from the mouth centre.
    pub fn corridor_point(&self, depth: f64) -> Point3<f64> {
        self.mouth_centre + self.corridor_direction.into_inner() * depth
    }

    pub fn targets(&self) -> [&SamplingTarget; 3] {
        [&self.posterior_wall, &self.tonsil_left, &self.tonsil_right]
    }
}

/// The head as the planner uses it.
#[derive(Debug, Clone)]
pub struct HeadModel {
    pub params: HeadFile,
    /// `pose · Rz(yaw) · Ry(−pitch)`.
    pub world_from_head: Isometry3<f64>,
    pub landmarks: HeadLandmarks,
    /// Head-frame quantities the landmarks are placed from.
    layout: Layout,
}

/// The region of each triangle of a closed head `mesh`, labelled from the parametric solids of
/// `p` (`super::head_mesh`); a mesh that is not closed is refused.
fn mesh_labels(p: &HeadFile, l: &Layout, mesh: &MeshData) -> Result<Vec<usize>, HeadError> {
    mesh.check_closed().map_err(HeadError::Mesh)?;
    let parametric = Parametric::new(head_solids(p, l)).map_err(HeadError::MeshFit)?;
    Ok(label(&parametric, mesh))
}

/// Head-frame quantities the solids and landmarks share.
#[derive(Debug, Clone)]
struct Layout {
    zu: f64,
    zl: f64,
    /// Incisors' front (x).
    xi: f64,
    /// Posterior wall surface (x).
    xw: f64,
    /// Back edge of the hard palate's underside (x, z).
    hp_back: (f64, f64),
    /// Free edge of the soft palate's underside (x, z).
    sp_end: (f64, f64),
    uvula_tip_z: f64,
    dorsum_z: f64,
    /// Corridor's via point height at the uvula's x, and the target on the wall.
    target: Point3<f64>,
}

/// What is wrong with a head's parameters; [`HeadError::field`] names the `head` field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HeadError {
    #[error("{0}")]
    Pose(#[source] files::PoseError),
    #[error("{0}")]
    Mesh(#[source] MeshDefect),
    #[error("expected more than half the lips' thickness")]
    LipsHeight,
    #[error("expected more than the lips' thickness")]
    MouthWidth,
    #[error("two molar rows must fit inside the arch width")]
    MolarWidth,
    #[error("expected at least the teeth's crown height")]
    HardPalateHeight,
    #[error("expected an angle below 90 degrees")]
    SoftPalateAngle,
    #[error("expected more than half the uvula's width")]
    UvulaLength,
    /// The soft palate and uvula reach the posterior wall; `min_depth` is the least oral depth.
    #[error("the soft palate and uvula reach the posterior wall; expected a depth above {min_depth:.1} mm")]
    OralDepth { min_depth: f64 },
    /// The gap under the uvula is narrower than the swab tip with the margin (`needed`).
    #[error("the gap between the uvula's tip and the tongue is {gap:.1} mm; the swab tip with the margin needs {needed:.1} mm")]
    UvulaGap { gap: f64, needed: f64 },
    /// A gap the corridor passes (`field`, under `head`) is narrower than `needed`.
    #[error("{gap} mm is too narrow for the swab tip with the margin ({needed:.1} mm)")]
    Narrow { field: &'static str, gap: f64, needed: f64 },
    #[error("the tongue would not fit in the mouth")]
    TongueBase,
    /// A mesh without its error, or an error without a mesh.
    #[error("{0}")]
    MeshErrorMissing(&'static str),
    /// The mesh and the parameters do not describe the same head.
    #[error("{0}")]
    MeshFit(#[source] HeadMeshError),
}

impl HeadError {
    /// The offending field (`head.mouth.height`, ...).
    pub fn field(&self) -> String {
        let name = match self {
            HeadError::Pose(_) => "pose",
            HeadError::Mesh(_) => "mesh",
            HeadError::LipsHeight => "lips.height",
            HeadError::MouthWidth => "mouth.width",
            HeadError::MolarWidth => "teeth.molar_width",
            HeadError::HardPalateHeight => "hard_palate.height",
            HeadError::SoftPalateAngle => "soft_palate.angle_deg",
            HeadError::UvulaLength => "uvula.length",
            HeadError::OralDepth { .. } => "oral_depth",
            HeadError::UvulaGap { .. } => "mouth.height",
            HeadError::Narrow { field, .. } => field,
            HeadError::TongueBase => "tongue.base_from_wall",
            HeadError::MeshErrorMissing(_) => "mesh_error_mm",
            HeadError::MeshFit(_) => "mesh",
        };
        format!("head.{name}")
    }
}

impl HeadModel {
    /// Builds the model and its solids. `clearance` is the swab tip radius plus the margin: the
    /// gaps the corridor passes must be at least twice that.
    pub fn build(p: &HeadFile, clearance: f64) -> Result<(Self, Vec<Solid>), HeadError> {
        let pose = p.pose.to_isometry().map_err(HeadError::Pose)?;
        let turn = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), p.yaw_deg.0.to_radians())
            * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), -p.pitch_deg.0.to_radians());
        let world_from_head = pose * Isometry3::from_parts(Translation3::identity(), turn);
        let l = layout(p, clearance)?;
        let solids = match (&p.mesh, p.mesh_error_mm) {
            (Some(m), Some(error)) => {
                let labels = mesh_labels(p, &l, &m.mesh)?;
                let at_origin = landmarks(p, &l, &Isometry3::identity());
                let fit = LandmarksInHead {
                    target: at_origin.posterior_wall.point,
                    targets: at_origin.targets().iter().map(|t| (t.region, t.point)).collect(),
                };
                check_landmarks(&m.mesh, &labels, &fit, clearance, error.0).map_err(HeadError::MeshFit)?;
                region_solids(&m.mesh, &labels, error.0, &world_from_head)
            }
            (Some(_), None) => {
                return Err(HeadError::MeshErrorMissing(
                    "a head mesh needs its error: expected `mesh_error_mm`, a number of mm from 0 to 10000",
                ))
            }
            (None, Some(_)) => {
                return Err(HeadError::MeshErrorMissing(
                    "`mesh_error_mm` is the error of `mesh`; expected no value without a mesh",
                ))
            }
            (None, None) => head_solids(p, &l)
                .into_iter()
                .map(|(group, name, part)| place_on_head(format!("{group}/{name}"), group, &world_from_head, part))
                .collect(),
        };
        let landmarks = landmarks(p, &l, &world_from_head);
        Ok((Self { params: p.clone(), world_from_head, landmarks, layout: l }, solids))
    }

    /// The parametric head of `p` (its pose ignored) triangulated in the head frame on a grid of
    /// `spacing` mm ([`head_mesh`](super::head_mesh)): the mesh a scan of this head would give,
    /// with its measured error. `clearance` as in [`HeadModel::build`].
    pub fn triangulate(p: &HeadFile, clearance: f64, spacing: f64) -> Result<Triangulated, HeadError> {
        let l = layout(p, clearance)?;
        triangulate_parts(head_solids(p, &l), spacing).map_err(HeadError::MeshFit)
    }

    /// The solids of a closed head `mesh` (head frame) for this head, as the loader makes them
    /// from `head.mesh` (`super::head_mesh`): its triangles labelled by this head's parametric
    /// regions, one solid per region, grown by `error` mm, placed at this head's pose. Unlike
    /// the loader, it does not check the landmarks against the mesh.
    pub fn mesh_solids(&self, mesh: &MeshData, error: f64) -> Result<Vec<Solid>, HeadError> {
        let labels = mesh_labels(&self.params, &self.layout, mesh)?;
        Ok(region_solids(mesh, &labels, error, &self.world_from_head))
    }

    /// The same head at `world_from_head` (absolute, as [`HeadModel::build`] computes it from
    /// `pose`, `yaw_deg` and `pitch_deg`): its landmarks recomputed by the loader's formulas, so
    /// that they are those of a head loaded at that pose. `params.pose` is left as the file
    /// wrote it; `world_from_head` is what places the head.
    pub fn with_pose(&self, world_from_head: &Isometry3<f64>) -> Self {
        Self {
            params: self.params.clone(),
            world_from_head: *world_from_head,
            landmarks: landmarks(&self.params, &self.layout, world_from_head),
            layout: self.layout.clone(),
        }
    }

    /// The head moved by `world_from_old_world`: at `world_from_old_world · world_from_head`.
    pub fn transformed(&self, world_from_old_world: &Isometry3<f64>) -> Self {
        self.with_pose(&(world_from_old_world * self.world_from_head))
    }
}

/// The landmarks of the head `p` with layout `l` at `world_from_head`.
fn landmarks(p: &HeadFile, l: &Layout, world_from_head: &Isometry3<f64>) -> HeadLandmarks {
    let w = |x: f64, y: f64, z: f64| world_from_head * Point3::new(x, y, z);
    let n = |x: f64, y: f64, z: f64| Unit::new_normalize(world_from_head.rotation * Vector3::new(x, y, z));
    let mouth_centre = w(0.0, 0.0, 0.0);
    let target = world_from_head * l.target;
    let to_target = target - mouth_centre;
    let t = &p.tonsils;
    let tonsil_x = l.xw + t.from_wall.0;
    let tonsil_z = corridor_z_at(l, tonsil_x);
    HeadLandmarks {
        mouth_centre,
        corridor_direction: Unit::new_normalize(to_target),
        corridor_length: to_target.norm(),
        uvula_tip: w(l.sp_end.0, 0.0, l.uvula_tip_z),
        posterior_wall: SamplingTarget { region: "posterior_wall", point: target, normal: n(1.0, 0.0, 0.0) },
        tonsil_left: SamplingTarget {
            region: "tonsil_left",
            point: w(tonsil_x, 0.5 * t.gap.0, tonsil_z),
            normal: n(0.0, -1.0, 0.0),
        },
        tonsil_right: SamplingTarget {
            region: "tonsil_right",
            point: w(tonsil_x, -0.5 * t.gap.0, tonsil_z),
            normal: n(0.0, 1.0, 0.0),
        },
    }
}

/// Height of the corridor axis at depth `x` (head frame, x < 0).
fn corridor_z_at(l: &Layout, x: f64) -> f64 {
    l.target.z * x / l.target.x
}

fn layout(p: &HeadFile, clearance: f64) -> Result<Layout, HeadError> {
    let h = p.mouth.height.0;
    let (zu, zl) = (0.5 * h, -0.5 * h);
    let xi = -p.lips.thickness.0;
    let xw = xi - p.oral_depth.0;
    let t = &p.teeth;
    let (hp, sp) = (&p.hard_palate, &p.soft_palate);
    if p.lips.height.0 <= 0.5 * p.lips.thickness.0 {
        return Err(HeadError::LipsHeight);
    }
    if p.mouth.width.0 <= p.lips.thickness.0 {
        return Err(HeadError::MouthWidth);
    }
    if t.molar_width.0 * 2.0 >= t.arch_width.0 {
        return Err(HeadError::MolarWidth);
    }
    if hp.height.0 < t.crown_height.0 {
        return Err(HeadError::HardPalateHeight);
    }
    if sp.angle_deg.0 >= 90.0 {
        return Err(HeadError::SoftPalateAngle);
    }
    let hp_back = (xi - t.incisor_thickness.0 - hp.length.0, zu + hp.height.0);
    let a = sp.angle_deg.0.to_radians();
    let sp_end = (hp_back.0 - sp.length.0 * a.cos(), hp_back.1 - sp.length.0 * a.sin());
    let uv = &p.uvula;
    if uv.length.0 <= 0.5 * uv.width.0 {
        return Err(HeadError::UvulaLength);
    }
    if sp_end.0 - 0.5 * uv.width.0 <= xw {
        return Err(HeadError::OralDepth { min_depth: p.oral_depth.0 + xw - sp_end.0 + 0.5 * uv.width.0 });
    }
    let uvula_tip_z = sp_end.1 - uv.length.0;
    let dorsum_z = zl + p.tongue.dorsum_height.0;
    let gap = uvula_tip_z - dorsum_z;
    if gap < 2.0 * clearance {
        return Err(HeadError::UvulaGap { gap, needed: 2.0 * clearance });
    }
    for (field, g) in [
        ("palatoglossal_arches.gap", p.palatoglossal_arches.gap.0),
        ("tonsils.gap", p.tonsils.gap.0),
        ("posterior_wall.palatopharyngeal_gap", p.posterior_wall.palatopharyngeal_gap.0),
    ] {
        if g < 2.0 * clearance {
            return Err(HeadError::Narrow { field, gap: g, needed: 2.0 * clearance });
        }
    }
    if p.tongue.base_from_wall.0 + 10.0 >= p.oral_depth.0 {
        return Err(HeadError::TongueBase);
    }
    let via_z = 0.5 * (uvula_tip_z + dorsum_z);
    let target = Point3::new(xw, 0.0, via_z * xw / sp_end.0);
    Ok(Layout { zu, zl, xi, xw, hp_back, sp_end, uvula_tip_z, dorsum_z, target })
}

/// Every solid of the parametric head as (region, name within the region, part).
fn head_solids(p: &HeadFile, l: &Layout) -> Vec<(&'static str, &'static str, Part)> {
    let Layout { zu, zl, xi, xw, hp_back, sp_end, uvula_tip_z, dorsum_z, .. } = *l;
    let hw = 0.5 * p.mouth.width.0;
    let (lt, lh) = (p.lips.thickness.0, p.lips.height.0);
    let t = &p.teeth;
    let (c, alv, ti) = (t.crown_height.0, t.alveolar_height.0, t.incisor_thickness.0);
    let (aw, mw, ad) = (0.5 * t.arch_width.0, t.molar_width.0, t.arch_depth.0);
    let inner = aw - mw; // inner half-width of the dental arch
    let mut out: Vec<(&'static str, &'static str, Part)> = Vec::new();

    // Lips: a rounded edge (capsule along y) at the opening and a body toward the nose/chin.
    let r = 0.5 * lt;
    out.push(("lip_upper", "edge", capsule([-r, -(hw - r), zu + r], [-r, hw - r, zu + r], r)));
    out.push(("lip_upper", "body", aabb([-lt, -hw, zu + r], [0.0, hw, zu + lh])));
    out.push(("lip_lower", "edge", capsule([-r, -(hw - r), zl - r], [-r, hw - r, zl - r], r)));
    out.push(("lip_lower", "body", aabb([-lt, -hw, zl - lh], [0.0, hw, zl - r])));

    // Teeth with their gums: an incisor block and a molar block each side, per jaw.
    let (u0, u1) = (zu, zu + c + alv);
    let (d0, d1) = (zl - c - alv, zl);
    for (region, z0, z1) in [("teeth_upper", u0, u1), ("teeth_lower", d0, d1)] {
        out.push((region, "front", aabb([xi - ti, -inner, z0], [xi, inner, z1])));
        out.push((region, "left", aabb([xi - ad, inner, z0], [xi - 0.5 * ti, aw, z1])));
        out.push((region, "right", aabb([xi - ad, -aw, z0], [xi - 0.5 * ti, -inner, z1])));
    }

    // Hard palate: a slab rising from the crowns behind the incisors to its back edge.
    let hp = &p.hard_palate;
    let xf = xi - ti;
    let (zf, th) = (zu + c, hp.thickness.0);
    out.push((
        "hard_palate",
        "vault",
        hull(&[
            [xf, -inner, zf],
            [xf, inner, zf],
            [hp_back.0, -inner, hp_back.1],
            [hp_back.0, inner, hp_back.1],
            [xf, -inner, zf + th],
            [xf, inner, zf + th],
            [hp_back.0, -inner, hp_back.1 + th],
            [hp_back.0, inner, hp_back.1 + th],
        ]),
    ));

    // Soft palate: from the hard palate's back edge, back and down; thickness on its nasal side.
    let sp = &p.soft_palate;
    let a = sp.angle_deg.0.to_radians();
    let (nx, nz) = (-a.sin() * sp.thickness.0, a.cos() * sp.thickness.0);
    out.push((
        "soft_palate",
        "velum",
        hull(&[
            [hp_back.0, -inner, hp_back.1],
            [hp_back.0, inner, hp_back.1],
            [sp_end.0, -inner, sp_end.1],
            [sp_end.0, inner, sp_end.1],
            [hp_back.0 + nx, -inner, hp_back.1 + nz],
            [hp_back.0 + nx, inner, hp_back.1 + nz],
            [sp_end.0 + nx, -inner, sp_end.1 + nz],
            [sp_end.0 + nx, inner, sp_end.1 + nz],
        ]),
    ));

    // Uvula: a vertical capsule from inside the soft palate's edge down to its tip.
    let ur = 0.5 * p.uvula.width.0;
    out.push(("uvula", "uvula", capsule([sp_end.0, 0.0, uvula_tip_z + ur], [sp_end.0, 0.0, sp_end.1 + ur], ur)));

    // Tongue: front behind the lower incisors, dorsum, base falling toward the pharynx.
    let tg = &p.tongue;
    let wy = 0.5 * tg.width.0;
    let floor = dorsum_z - tg.thickness.0;
    let x_base = xw + tg.base_from_wall.0;
    let x_dorsum_end = x_base + 10.0;
    let x_mid = xi - 30.0;
    let mut tongue = Vec::new();
    for s in [-1.0, 1.0] {
        tongue.extend([
            [xf, s * 0.75 * wy, zl - 3.0],
            [xf, s * 0.75 * wy, floor],
            [x_mid, s * wy, dorsum_z],
            [x_dorsum_end, s * wy, dorsum_z],
            [x_base, s * 0.9 * wy, dorsum_z - tg.base_drop.0],
            [x_base, s * wy, floor],
            [x_mid, s * wy, floor],
        ]);
    }
    out.push(("tongue", "body", hull(&tongue)));

    // Height of the palate's underside at depth x: what the arches and folds reach up to.
    let palate_z = |x: f64| {
        if x >= hp_back.0 {
            let f = ((xf - x) / (xf - hp_back.0)).clamp(0.0, 1.0);
            zf + f * (hp_back.1 - zf)
        } else {
            let f = ((hp_back.0 - x) / (hp_back.0 - sp_end.0)).clamp(0.0, 1.0);
            hp_back.1 + f * (sp_end.1 - hp_back.1)
        }
    };

    // Palatoglossal arches: vertical folds from the tongue base up into the soft palate.
    let ar = &p.palatoglossal_arches;
    let x_pg = xw + ar.from_wall.0;
    let (a0, a1) = (0.5 * ar.gap.0, 0.5 * ar.gap.0 + ar.depth.0);
    let (xa0, xa1) = (x_pg - 0.5 * ar.thickness.0, x_pg + 0.5 * ar.thickness.0);
    let arch_top = palate_z(x_pg) + 0.5 * sp.thickness.0;
    let arch_bottom = floor;
    out.push(("palatoglossal_arch_left", "fold", aabb([xa0, a0, arch_bottom], [xa1, a1, arch_top])));
    out.push(("palatoglossal_arch_right", "fold", aabb([xa0, -a1, arch_bottom], [xa1, -a0, arch_top])));

    // Tonsils: vertical capsules (a ball when short) centred at the corridor's height.
    let tn = &p.tonsils;
    let (tr, tx) = (tn.radius.0, xw + tn.from_wall.0);
    let tz = corridor_z_at(l, tx);
    let half = (0.5 * tn.height.0 - tr).max(0.0);
    let ty = 0.5 * tn.gap.0 + tr;
    for (region, s) in [("tonsil_left", 1.0), ("tonsil_right", -1.0)] {
        let part = if half > 0.0 {
            capsule([tx, s * ty, tz - half], [tx, s * ty, tz + half], tr)
        } else {
            (Isometry3::translation(tx, s * ty, tz), Shape::Ball { radius: tr })
        };
        out.push((region, "tonsil", part));
    }

    // Posterior wall, the palatopharyngeal folds before it and the lateral walls beside the tonsils.
    let pw = &p.posterior_wall;
    let wy2 = 0.5 * pw.width.0;
    let top = zu + hp.height.0 + hp.thickness.0 + 10.0;
    let bottom = floor - 30.0;
    out.push(("posterior_wall", "wall", aabb([xw - pw.thickness.0, -wy2, bottom], [xw, wy2, top])));
    let (f0, ft) = (0.5 * pw.palatopharyngeal_gap.0, pw.fold_thickness.0);
    let fold_top = sp_end.1 + sp.thickness.0;
    out.push(("posterior_wall", "fold_left", aabb([xw - 1.0, f0, bottom], [xw + ft, f0 + 12.0, fold_top])));
    out.push(("posterior_wall", "fold_right", aabb([xw - 1.0, -f0 - 12.0, bottom], [xw + ft, -f0, fold_top])));
    let lat = 0.5 * tn.gap.0 + 2.0 * tr - 2.0;
    let lat_top = palate_z(x_pg) + sp.thickness.0;
    out.push(("posterior_wall", "lateral_left", aabb([xw - 1.0, lat, bottom], [xa1, wy2.max(lat + 1.0), lat_top])));
    out.push(("posterior_wall", "lateral_right", aabb([xw - 1.0, -wy2.max(lat + 1.0), bottom], [xa1, -lat, lat_top])));

    // Cheeks: from the corners of the mouth outward, back to the palatoglossal arches.
    let ct = p.cheeks.thickness.0;
    let (cz0, cz1) = (d0 - 5.0, u1 + 5.0);
    let cx0 = (xi - ad - 15.0).min(x_pg);
    out.push(("cheek_left", "cheek", aabb([cx0, hw, cz0], [0.0, hw + ct, cz1])));
    out.push(("cheek_right", "cheek", aabb([cx0, -hw - ct, cz0], [0.0, -hw, cz1])));

    // Face and skull around the mouth, leaving the opening free.
    let ns = &p.nose;
    let z_sn = zu + lh; // subnasale
    let (nw, np, nl) = (0.5 * ns.width.0, ns.protrusion.0, ns.length.0);
    out.push((
        "face",
        "nose",
        hull(&[
            [0.0, -nw, z_sn],
            [0.0, nw, z_sn],
            [-15.0, -nw, z_sn],
            [-15.0, nw, z_sn],
            [np, 0.0, z_sn + 8.0],
            [np - 2.0, 0.0, z_sn + 14.0],
            [4.0, 0.0, z_sn + nl],
            [-10.0, -0.3 * nw, z_sn + nl],
            [-10.0, 0.3 * nw, z_sn + nl],
        ]),
    ));
    let side = hw + ct;
    let z_eyes = z_sn + nl;
    out.push(("face", "maxilla", aabb([xf, -side, z_sn - 1.0], [-2.0, side, z_eyes])));
    let (hl, hb) = (p.size.length.0, p.size.breadth.0);
    let mid_y = (0.5 * hb - 10.0).max(side);
    out.push((
        "face",
        "midface",
        aabb([xw - pw.thickness.0, -mid_y, zu + hp.height.0 + hp.thickness.0 - 1.0], [xf + 1.0, mid_y, z_eyes]),
    ));
    let chin_z = zl - p.size.chin_height.0;
    out.push(("face", "jaw", aabb([xw + 10.0, -side, chin_z], [-3.0, side, zl - lh + 1.0])));
    let neck_back = xw - pw.thickness.0 - 40.0;
    out.push(("face", "neck", aabb([neck_back, -50.0, chin_z - 150.0], [xw - pw.thickness.0 + 1.0, 50.0, top])));
    let side_back = (-hl + 30.0).min(neck_back);
    out.push((
        "face",
        "side_left",
        aabb([side_back, side - 1.0, chin_z], [xi - ad, (0.5 * hb).max(side + 1.0), z_eyes]),
    ));
    out.push((
        "face",
        "side_right",
        aabb([side_back, -(0.5 * hb).max(side + 1.0), chin_z], [xi - ad, -(side - 1.0), z_eyes]),
    ));

    // Cranium: the upper part of an ellipsoid (length × breadth, vertex from the head height),
    // cut below the eyes, sampled in rings for its hull.
    let z_vertex = zu + p.size.height.0 - p.size.chin_height.0;
    let cz_half = (0.45 * p.size.height.0).max(1.0);
    let centre = [-0.5 * hl + 5.0, 0.0, z_vertex - cz_half];
    let z_cut = (z_eyes - 10.0).min(z_vertex - 1.0);
    let mut cranium = vec![[centre[0], 0.0, z_vertex]];
    for i in 0..8 {
        let z = z_cut + (z_vertex - z_cut) * f64::from(i) / 8.0;
        let u = ((z - centre[2]) / cz_half).clamp(-1.0, 1.0);
        let s = (1.0 - u * u).max(0.0).sqrt().max(0.05);
        for k in 0..16 {
            let phi = std::f64::consts::TAU * f64::from(k) / 16.0;
            cranium.push([centre[0] + s * 0.5 * hl * phi.cos(), s * 0.5 * hb * phi.sin(), z]);
        }
    }
    out.push(("face", "cranium", hull(&cranium)));
    out
}
