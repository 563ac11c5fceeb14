//! The collision model of a loaded scene: its solids, the robot placed on its platform and
//! stage, the swab it may hold, and the scene's margin with no contact allowed.

use super::{
    AllowedContacts, CollisionError, CollisionModel, InsertionStage, ModelConfig, Other, Pair, State, Swab, World,
};
use crate::geometry::RigPoses;
use crate::scene::Scene;

/// Everything needed to ask collision questions about one scene.
#[derive(Debug, Clone)]
pub struct SceneCollision {
    pub model: CollisionModel,
    /// The swab as it hangs from the tool once grasped.
    pub swab: Swab,
    /// What the tool holds after the break: the handle above the break point, a plain shaft
    /// (its "tip" a stub of one shaft diameter, as thin as the shaft).
    pub handle_part: Swab,
    /// The scene's margin for every pair: the rule for every motion that touches nothing.
    pub touch_nothing: AllowedContacts,
}

impl SceneCollision {
    pub fn new(scene: &Scene) -> Result<Self, CollisionError> {
        let stage = match &scene.stage {
            Some(s) => InsertionStage::new(s.direction.into_inner(), s.travel[0], s.travel[1])?,
            None => InsertionStage::fixed(),
        };
        let config = ModelConfig { world_from_base: scene.world_from_base, stage, ..ModelConfig::default() };
        let model = CollisionModel::new(scene.robot.clone(), config, World::posed(&scene.solids, scene.rigs)?)?;
        let s = &scene.swab;
        let swab = Swab::new(s.tool_from_swab, s.length, s.shaft_radius, s.tip_radius, s.tip_length)?;
        let handle = s.length - s.break_point;
        let stub = (2.0 * s.shaft_radius).min(handle);
        let handle_part = Swab::new(s.tool_from_swab, handle, s.shaft_radius, s.shaft_radius, stub)?;
        let touch_nothing = model.allowed_contacts(scene.margin, Vec::new())?;
        Ok(Self { model, swab, handle_part, touch_nothing })
    }

    /// Moves the platform's rigs (with the robot's base) and the head to `rigs`, without
    /// rebuilding anything: pair it with [`Scene::posed`] of the same poses. One revision.
    pub fn set_rig_poses(&mut self, rigs: &RigPoses) -> Result<(), CollisionError> {
        self.model.set_rig_poses(rigs)
    }

    /// Gives the head's solids the shapes `scene` has for them (the same head rebuilt with
    /// another mouth opening, posed where the head is): the world keeps its identity, so the
    /// tables resolved against it (a plan's phases, `touch_nothing`) stay valid
    /// ([`World::reshape_rig`]).
    pub fn reshape_head(&mut self, scene: &Scene) -> Result<(), CollisionError> {
        let head: Vec<_> = scene.solids.iter().filter(|s| s.rig == crate::geometry::Rig::Head).cloned().collect();
        self.model.reshape_rig(crate::geometry::Rig::Head, &head)
    }

    /// Grows the solids of a rig (the head's, by its report's uncertainty) in `touch_nothing`,
    /// the rule of every free motion ([`AllowedContacts::grown`]); `None` takes it back. Guided
    /// segments, with their own tables, keep the margin.
    pub fn set_free_motion_growth(
        &mut self,
        growth: Option<(crate::geometry::Rig, f64)>,
    ) -> Result<(), CollisionError> {
        let plain = self.model.allowed_contacts(self.touch_nothing.margin(), Vec::new())?;
        self.touch_nothing = match growth {
            Some((rig, by)) => plain.grown(self.model.world(), rig, by)?,
            None => plain,
        };
        Ok(())
    }

    /// Gives `touch_nothing` the margin `margin` (mm, finite and ≥ 0), keeping its growth: the
    /// planner of an escape that keeps less than the scene's margin (`tasks::replan`).
    pub fn set_margin(&mut self, margin: f64) -> Result<(), CollisionError> {
        self.touch_nothing = self.touch_nothing.loosened(self.model.world(), self.model.dof(), margin, 0.0)?;
        Ok(())
    }

    /// The scene's start (park) state.
    pub fn start_state(&self, scene: &Scene) -> Result<State, CollisionError> {
        self.model.state(&scene.start, scene.start_stage)
    }

    /// The swab when `attached`, else nothing.
    pub fn held(&self, attached: bool) -> Option<&Swab> {
        attached.then_some(&self.swab)
    }
}

/// The two names of a pair as tools print them: the robot part, then the obstacle group (head
/// region or obstacle name) or the other robot part.
pub fn pair_names(pair: &Pair) -> [String; 2] {
    let other = match &pair.other {
        Other::Obstacle { group, .. } => group.to_string(),
        Other::Part(p) => p.to_string(),
    };
    [pair.part.to_string(), other]
}
