//! The entry point: a [`Planner`] built once from a scene, owning its collision world, that
//! plans the procedure (and retreats) as often as asked and re-poses the patient's head and the
//! robot's platform without rebuilding anything.
//!
//! The world's solids sit in rigs ([`Rig`]): the room (fixed), the platform's rigs (one per
//! set of adjustments ridden: the robot's base and, by default, the swab holder, the tube and
//! rack, the table and the discard bin ride all five; clinic.yaml's column rides x, y and yaw)
//! and the head. [`Planner::set_placement`] poses every platform rig from the scene's
//! `platform` adjustments, [`Planner::placement_contact`] says whether that placement is
//! refused. A re-pose moves the rigs' solids, the base with the platform, and recomputes the scene's
//! derived geometry (the head's corridor and targets, the swab in its holder, the tube's rim...)
//! by the loader's formulas, so the steps plan against the moved head or platform exactly as
//! they would against a scene file that wrote the new poses.

use std::path::Path;

use nalgebra::Isometry3;
use thiserror::Error;

use files::FileError;
use planner::collision::{CollisionError, RidingContact, SceneCollision};
use planner::geometry::{Adjustment, Rides, Rig, RigPoses};
use planner::scene::{load_scene, load_scene_with_head, HeadError, Placement, Scene};

use crate::abort::{plan_abort, AbortError, Retreat};
use crate::hold::{plan_hold, plan_resume, Hold, HoldError, ResumeError};
use crate::replan::{certify_remainder, Certified, CertifyError};
use crate::schedule::Schedule;
use crate::sequencer::{plan_procedure, Procedure, ProcedureFailure, SequenceOptions};
use crate::sweep::variant::{with_head_clearance, VariantError};

/// Why a planner could not be built or re-posed.
#[derive(Debug, Error)]
pub enum PlannerError {
    /// The scene file is missing or malformed.
    #[error(transparent)]
    Scene(#[from] FileError),
    /// The scene's solids, robot or swab do not make a collision model.
    #[error("building the collision model: {0}")]
    Collision(#[source] CollisionError),
    /// A placement outside its range (or not finite).
    #[error("the platform's {adjustment} adjustment {value} is outside its range [{}, {}] (mm or rad)", range[0], range[1])]
    OutOfRange { adjustment: &'static str, value: f64, range: [f64; 2] },
    /// A rig pose that cannot be applied (not finite).
    #[error("moving the {rig}: {source}")]
    Pose {
        rig: Rig,
        #[source]
        source: CollisionError,
    },
    /// A mouth opening that is not a finite length > 0 (mm).
    #[error("the mouth opening {0} mm is not a finite length > 0")]
    MouthOpening(f64),
    /// The head cannot be rebuilt with another mouth opening (a mesh head, or the model's
    /// refusal even without the swab's clearance).
    #[error("changing the mouth opening: {0}")]
    Mouth(#[source] VariantError),
}

/// Whether the swab with the margin still passes the mouth after
/// [`Planner::set_mouth_opening`].
#[derive(Debug, Clone, PartialEq)]
pub enum MouthFit {
    /// The head model's corridor checks pass as the loader makes them.
    Fits,
    /// They refuse the opening (the gap under the uvula is narrower than the swab tip with the
    /// margin, or closed): the solids are those of the closed mouth (the corridor's checks
    /// left out), for certifying a retreat, but no insertion is planned into it.
    TooSmall(HeadError),
}

/// Where the procedure has got to: step `index` (1-based) of `count`, of kind `kind`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StepProgress<'a> {
    pub index: usize,
    pub count: usize,
    pub kind: &'a str,
}

/// A scene ready to plan: the scene as loaded (the platform in the file's layout), the scene
/// at the current rig poses and its collision model, built once.
///
/// As a controller uses it (`examples/plan_clinic.rs` is the same as a program):
///
/// ```
/// use tasks::{Planner, SequenceOptions};
///
/// let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/../scenes/clinic.yaml");
/// let mut planner = Planner::load(scene)?;
/// let procedure = planner.plan(&SequenceOptions::default()).map_err(|f| f.error)?;
/// let out = std::env::temp_dir().join(format!("planner-doc-{}.csv", std::process::id()));
/// procedure.schedule.write_csv(&out)?;
/// assert!(procedure.schedule.duration() > 0.0 && !procedure.schedule.rows.is_empty());
/// # std::fs::remove_file(&out)?;
///
/// // The patient moved 5 mm to their left: re-pose the head, nothing is rebuilt.
/// let shift = nalgebra::Translation3::new(0.0, 5.0, 0.0);
/// planner.set_head_pose(nalgebra::Isometry3::from_parts(shift, Default::default()) * planner.head_pose())?;
/// assert_eq!(planner.collision().model.world().revision(), 1);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct Planner {
    /// The scene as loaded: every re-pose starts from it, so poses never accumulate rounding.
    layout: Scene,
    /// `layout` at the current rig poses.
    scene: Scene,
    collision: SceneCollision,
    /// The placement the platform is at (`None` after a rigid [`Planner::set_platform_pose`]).
    placement: Option<Placement>,
}

impl Planner {
    /// Reads a scene file and builds its planner.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, PlannerError> {
        Self::from_scene(load_scene(path)?)
    }

    /// Reads a scene file with its head replaced by a measured head file
    /// ([`planner::scene::load_head_file`]) and builds its planner; the scene's
    /// [`head_source`](Scene::head_source) lists the anatomy the head file left at the defaults.
    pub fn load_with_head(scene: impl AsRef<Path>, head: impl AsRef<Path>) -> Result<Self, PlannerError> {
        Self::from_scene(load_scene_with_head(scene, head)?)
    }

    /// Builds the planner of a loaded scene (as [`load_scene`] returns it).
    pub fn from_scene(scene: Scene) -> Result<Self, PlannerError> {
        let collision = SceneCollision::new(&scene).map_err(PlannerError::Collision)?;
        let placement = Some(scene.platform.applied);
        Ok(Self { scene: scene.clone(), layout: scene, collision, placement })
    }

    /// Plans the scene's whole task (see [`crate::sequencer`]).
    pub fn plan(&self, options: &SequenceOptions) -> Result<Procedure, Box<ProcedureFailure>> {
        plan_procedure(&self.scene, &self.collision, options, &mut |_, _, _| {})
    }

    /// As [`Planner::plan`], telling `progress` as each step starts.
    pub fn plan_with_progress(
        &self,
        options: &SequenceOptions,
        progress: &mut dyn FnMut(StepProgress<'_>),
    ) -> Result<Procedure, Box<ProcedureFailure>> {
        plan_procedure(&self.scene, &self.collision, options, &mut |index, count, kind| {
            progress(StepProgress { index, count, kind })
        })
    }

    /// A certified retreat from the state of `schedule` at time `at` (see [`crate::abort`]).
    /// `procedure` is this planner's plan of the task the schedule follows (what is held at
    /// `at` comes from it, never from the schedule's phase names).
    pub fn abort(
        &self,
        procedure: &Procedure,
        schedule: &Schedule,
        at: f64,
        options: &SequenceOptions,
    ) -> Result<Retreat, AbortError> {
        plan_abort(&self.scene, &self.collision, procedure, schedule, at, options, 0.0)
    }

    /// [`Planner::abort`] with the sampling contacts allowed `extra_allowance` mm deeper (the
    /// escape of [`crate::replan`]).
    pub(crate) fn abort_with(
        &self,
        procedure: &Procedure,
        at: f64,
        options: &SequenceOptions,
        extra_allowance: f64,
    ) -> Result<Retreat, AbortError> {
        plan_abort(&self.scene, &self.collision, procedure, &procedure.schedule, at, options, extra_allowance)
    }

    /// This planner with `margin` (mm) for every motion instead of the scene's, the head's
    /// growth kept: the planner of an escape that keeps less than the margin ([`crate::replan`]).
    pub(crate) fn with_margin(&self, margin: f64) -> Result<Planner, PlannerError> {
        let mut p = self.clone();
        p.layout.margin = margin;
        p.scene.margin = margin;
        p.collision.set_margin(margin).map_err(PlannerError::Collision)?;
        Ok(p)
    }

    /// A hold from `procedure`'s schedule at `at`: the abort's stop along the path, to rest
    /// (see [`crate::hold`]).
    pub fn hold(&self, procedure: &Procedure, at: f64, options: &SequenceOptions) -> Result<Hold, HoldError> {
        plan_hold(&self.scene, &self.collision, procedure, at, options)
    }

    /// The resumption of `hold` (planned on `procedure` by [`Planner::hold`]): the rest of the
    /// interrupted motion re-timed from rest along the same path, then the rest of the
    /// procedure, as a procedure starting where the hold rests (see [`crate::hold`]).
    pub fn resume(
        &self,
        procedure: &Procedure,
        hold: &Hold,
        options: &SequenceOptions,
    ) -> Result<Procedure, ResumeError> {
        plan_resume(&self.scene, &self.collision, procedure, hold, options)
    }

    /// Whether `procedure` (this planner's plan, made before the rigs moved) is still proven
    /// free against the world as it is now, from `at` to `until` (s), with the head's solids
    /// grown by `widening` mm (see [`crate::replan`]).
    pub fn certify_remainder(
        &self,
        procedure: &Procedure,
        at: f64,
        until: f64,
        widening: f64,
    ) -> Result<Certified, CertifyError> {
        certify_remainder(&self.collision, procedure, at, until, widening)
    }

    /// The scene at the current rig poses.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The scene as loaded (the platform in the file's layout, the head where the file put it,
    /// its mouth as [`Planner::set_mouth_opening`] last opened it).
    pub fn layout(&self) -> &Scene {
        &self.layout
    }

    /// The collision model at the current rig poses.
    pub fn collision(&self) -> &SceneCollision {
        &self.collision
    }

    pub(crate) fn collision_mut(&mut self) -> &mut SceneCollision {
        &mut self.collision
    }

    /// Where the platform and the head are.
    pub fn rig_poses(&self) -> &RigPoses {
        &self.scene.rigs
    }

    /// `world_from_head`, absolute (as the loader computes it from the file's `head.pose`,
    /// `yaw_deg` and `pitch_deg`).
    pub fn head_pose(&self) -> &Isometry3<f64> {
        &self.scene.rigs.world_from_head
    }

    /// `world_from_platform`: the identity is the scene file's layout.
    pub fn platform_pose(&self) -> &Isometry3<f64> {
        self.scene.rigs.world_from_platform()
    }

    /// Moves the head to `world_from_head` (absolute).
    pub fn set_head_pose(&mut self, world_from_head: Isometry3<f64>) -> Result<(), PlannerError> {
        let mut rigs = self.scene.rigs;
        rigs.world_from_head = world_from_head;
        self.set_rig_poses(rigs, Rig::Head)
    }

    /// Rebuilds the head with its mouth opened `opening` mm (`head.mouth.height`; the patient
    /// closing or opening the mouth), at the pose it has now, and the collision model with it.
    /// The landmarks (corridor, targets) are the new head's. A head given as a mesh has no
    /// opening to change. On an error nothing changes.
    pub fn set_mouth_opening(&mut self, opening: f64) -> Result<MouthFit, PlannerError> {
        if !(opening.is_finite() && opening > 0.0) {
            return Err(PlannerError::MouthOpening(opening));
        }
        let layout = &self.layout;
        if layout.head.params.mesh.is_some() {
            return Err(PlannerError::Mouth(VariantError::MeshHead));
        }
        let mut params = layout.head.params.clone();
        params.mouth.height = files::values::Positive(opening);
        let (fit, layout) = match with_head_clearance(layout, &params, layout.swab.tip_radius + layout.margin) {
            Ok(l) => (MouthFit::Fits, l),
            Err(VariantError::Head(e @ HeadError::UvulaGap { .. })) => {
                // Without the corridor checks: the uvula may then overlap the tongue (a closed
                // mouth), which changes no distance from the robot to the head.
                let closed = with_head_clearance(layout, &params, f64::NEG_INFINITY).map_err(PlannerError::Mouth)?;
                (MouthFit::TooSmall(e), closed)
            }
            Err(e) => return Err(PlannerError::Mouth(e)),
        };
        // The same solids with new shapes: the world keeps its identity, so the tables of
        // plans made before (a running procedure's phases) stay valid against it.
        let scene = layout.posed(&self.scene.rigs);
        self.collision.reshape_head(&scene).map_err(PlannerError::Collision)?;
        self.scene = scene;
        self.layout = layout;
        Ok(fit)
    }

    /// Moves the platform's main rig, the robot's base and every solid riding all five
    /// adjustments (without a `platform` block: the holder, the tube and rack, the table and the
    /// bin), rigidly to `world_from_platform` (identity = the scene file's layout). Solids riding
    /// only some adjustments (clinic.yaml's `platform_column`) stay: an arbitrary pose does not
    /// say where they go; [`Planner::set_placement`] moves every rig consistently.
    pub fn set_platform_pose(&mut self, world_from_platform: Isometry3<f64>) -> Result<(), PlannerError> {
        let mut rigs = self.scene.rigs;
        rigs.set_platform(Rides::ALL, world_from_platform);
        self.set_rig_poses(rigs, Rig::PLATFORM)?;
        self.placement = None;
        Ok(())
    }

    /// Places the platform: each of its rigs at `placement` by the composition of
    /// [`Placement::world_from_rig`] (scenes/README.md, `platform`), the base with all five
    /// adjustments. A placement outside the scene's ranges (or not finite) is refused and
    /// changes nothing. Whether a riding solid then meets the room or the patient is
    /// [`Planner::placement_contact`]'s question.
    pub fn set_placement(&mut self, placement: &Placement) -> Result<(), PlannerError> {
        let ranges = &self.layout.platform;
        for a in Adjustment::ALL {
            let (v, [lo, hi]) = (placement.get(a), ranges.range(a));
            if !(v.is_finite() && lo <= v && v <= hi) {
                return Err(PlannerError::OutOfRange { adjustment: a.name(), value: v, range: [lo, hi] });
            }
        }
        let mut rigs = self.layout.placement_rigs(placement);
        rigs.world_from_head = self.scene.rigs.world_from_head;
        self.set_rig_poses(rigs, Rig::PLATFORM)?;
        self.placement = Some(*placement);
        Ok(())
    }

    /// The current placement: the file's `platform.applied` (nominal without one) until
    /// [`Planner::set_placement`]; `None` after a [`Planner::set_platform_pose`].
    pub fn placement(&self) -> Option<&Placement> {
        self.placement.as_ref()
    }

    /// Why the current placement is refused: the closest pair of a solid riding the platform
    /// and a room or patient solid (`patient_torso`, the head's) within the scene's margin, or
    /// `None` when every such pair is farther apart.
    pub fn placement_contact(&self) -> Result<Option<RidingContact>, PlannerError> {
        self.collision.model.world().riding_contact(self.scene.margin).map_err(PlannerError::Collision)
    }

    fn set_rig_poses(&mut self, rigs: RigPoses, rig: Rig) -> Result<(), PlannerError> {
        // The world checks the pose first, so a bad pose leaves the planner as it was.
        self.collision.set_rig_poses(&rigs).map_err(|source| PlannerError::Pose { rig, source })?;
        self.scene = self.layout.posed(&rigs);
        Ok(())
    }
}
