//! A patient applied to a loaded scene: the head's parameters changed, the head model and its
//! solids rebuilt as the loader builds them; and the scene at another margin ([`at_margin`]).
//!
//! What a patient changes in the scene's `head` (`planner::scene::head::HeadFile`):
//!
//! - `mouth.height` = the mouth opening;
//! - `oral_depth` = the oral depth, and `hard_palate.length` and `soft_palate.length` scaled by
//!   the ratio of the new depth to the scene's: the palate is the roof of the same cavity, so it
//!   shortens with it (the shipped `depth_78` variant does the same by hand, 40 and 30 mm for
//!   78 mm). With the default palate fixed, the head model refuses depths below 81 mm (the
//!   uvula would reach the posterior wall): about one woman in six would be rejected for a
//!   modelling reason rather than a planning one;
//! - `size.length` and `size.breadth` = the patient's, and `size.height` and `size.chin_height`
//!   scaled by the head's scale: the geometric mean of the length and breadth ratios to the
//!   scene's (domain.md gives no heights);
//! - `pitch_deg`, `yaw_deg` changed by the patient's changes (see [`super::patient`]);
//! - `pose.position` moved by the patient's offset (world frame).
//!
//! Everything else (teeth, tongue, arches, tonsils, the face's other parts) stays as the scene
//! has it. A head given as a mesh cannot follow these parameters, so it cannot be varied.

use files::values::{Finite, Positive, Vec3};
use files::FileError;
use planner::geometry::Solid;
use planner::scene::head::HeadFile;
use planner::scene::{parse_scene, HeadError, HeadModel, Scene, HEAD_MESH_GROUP, HEAD_REGIONS};

use super::patient::Patient;

/// The head's scale factor of a patient against the scene's head: the geometric mean of the
/// length and breadth ratios.
pub fn head_scale(nominal: &HeadFile, p: &Patient) -> f64 {
    ((p.head_length / nominal.size.length.0) * (p.head_breadth / nominal.size.breadth.0)).sqrt()
}

/// The scene's head parameters with the patient's anatomy and pose (see the module's list).
pub fn head_params(nominal: &HeadFile, p: &Patient) -> HeadFile {
    let mut h = nominal.clone();
    let scale = head_scale(nominal, p);
    h.size.length = Positive(p.head_length);
    h.size.breadth = Positive(p.head_breadth);
    h.size.height = Positive(nominal.size.height.0 * scale);
    h.size.chin_height = Positive(nominal.size.chin_height.0 * scale);
    h.mouth.height = Positive(p.mouth_opening);
    let depth_ratio = p.oral_depth / nominal.oral_depth.0;
    h.oral_depth = Positive(p.oral_depth);
    h.hard_palate.length = Positive(nominal.hard_palate.length.0 * depth_ratio);
    h.soft_palate.length = Positive(nominal.soft_palate.length.0 * depth_ratio);
    h.pitch_deg = files::values::AngleDeg(nominal.pitch_deg.0 + p.delta_pitch_deg);
    h.yaw_deg = files::values::AngleDeg(nominal.yaw_deg.0 + p.delta_yaw_deg);
    let at = nominal.pose.position.map_or([0.0; 3], |v| [v.0[0].0, v.0[1].0, v.0[2].0]);
    h.pose.position =
        Some(Vec3([Finite(at[0] + p.offset[0]), Finite(at[1] + p.offset[1]), Finite(at[2] + p.offset[2])]));
    h
}

/// Why a patient's head cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VariantError {
    /// The head model's refusal: the offending `head` field ([`HeadError::field`]) and what is
    /// wrong with it.
    #[error("{field}: {0}", field = .0.field())]
    Head(#[source] HeadError),
    #[error("head: the head's landmarks are not finite")]
    NotFinite,
    #[error("head.mesh: a head given as a mesh cannot be varied")]
    MeshHead,
}

/// The scene with its head rebuilt from `params`: `HeadModel::build` with the loader's
/// clearance (the swab tip radius plus the scene's margin, so the loader's corridor checks
/// apply), its solids in place of the scene's head solids (first, as the loader puts them).
/// `Err` is the head model's refusal.
pub fn with_head(scene: &Scene, params: &HeadFile) -> Result<Scene, VariantError> {
    with_head_clearance(scene, params, scene.swab.tip_radius + scene.margin)
}

/// As [`with_head`], with the head model's corridor checks at `clearance` (mm) instead of the
/// loader's: `f64::NEG_INFINITY` leaves them out, building the solids of a mouth the swab with
/// the margin no longer fits (even a closed one), so that a retreat can still be certified
/// against them.
pub fn with_head_clearance(scene: &Scene, params: &HeadFile, clearance: f64) -> Result<Scene, VariantError> {
    let (head, head_solids) = HeadModel::build(params, clearance).map_err(VariantError::Head)?;
    if head.landmarks.targets().iter().any(|t| !t.point.iter().all(|c| c.is_finite())) {
        return Err(VariantError::NotFinite);
    }
    let mut out = scene.clone();
    out.solids = head_solids;
    out.solids.extend(scene.solids.iter().filter(|s| !is_head_solid(s)).cloned());
    // The head rig's pose is the new head's: re-posing the platform (a placement) keeps the
    // head where its rig says, so a stale pose would move the patient's head back.
    out.rigs.world_from_head = head.world_from_head;
    out.head = head;
    Ok(out)
}

/// The scene with `patient`'s head (see the module's list).
pub fn apply(scene: &Scene, patient: &Patient) -> Result<Scene, VariantError> {
    if scene.head.params.mesh.is_some() {
        return Err(VariantError::MeshHead);
    }
    with_head(scene, &head_params(&scene.head.params, patient))
}

/// The scene run at another margin: the margin every collision question keeps
/// (`SceneCollision` takes it from the scene) and the head model's corridor checks use (the
/// head is rebuilt per patient by [`apply`] with it). The loader's other checks with the
/// margin (the holder's hole, the tube's bore) are not made: what the planner does at that
/// margin is the measurement; [`loader_refusal`] says whether the file would load with it.
pub fn at_margin(scene: &Scene, margin: f64) -> Scene {
    let mut out = scene.clone();
    out.margin = margin;
    out
}

/// Whether the scene's file (`text`, the file `scene.source` was loaded from) with its
/// top-level `margin` replaced by `margin` would be refused by the loader, and why
/// (`field: what`). The text goes through `serde_yaml` and back, then `parse_scene`.
pub fn loader_refusal(scene: &Scene, text: &str, margin: f64) -> Option<String> {
    if margin == scene.margin {
        return None;
    }
    let doc: Result<serde_yaml::Value, _> = serde_yaml::from_str(text);
    let mut doc = match doc {
        Ok(d) => d,
        Err(e) => return Some(e.to_string()),
    };
    let map = doc.as_mapping_mut()?;
    map.insert(serde_yaml::Value::String("margin".into()), serde_yaml::Value::Number(margin.into()));
    let text = match serde_yaml::to_string(&doc) {
        Ok(t) => t,
        Err(e) => return Some(e.to_string()),
    };
    parse_scene(&text, &scene.source).err().map(|e: FileError| {
        if e.path.is_empty() {
            e.message
        } else {
            format!("{}: {}", e.path, e.message)
        }
    })
}

/// Whether a solid is one of the head's (its group a head region, or the mesh head's group;
/// the loader refuses obstacles named like a group of the scene).
pub fn is_head_solid(s: &Solid) -> bool {
    s.group == HEAD_MESH_GROUP || HEAD_REGIONS.contains(&s.group.as_str())
}
