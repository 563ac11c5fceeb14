//! [`Validity`] over the certified collision model: what the sampling planners and the smoother
//! ask of a scene.
//!
//! The planning space's metric is [`DisplacementBound::between`]: angle weights are the lever
//! arms (robot, tool and the held swab), the stage weighs 1. So a metric distance `r` from `q`
//! moves no robot or swab point farther than `r`, and the distance between two robot points
//! changes by at most `2r` (both move; [`DisplacementBound::relative`]). The free radius follows
//! the motion check's cover radius (see `collision::motion`) with the motion's own
//! bounds replaced by these worst cases: `min(c_obs − m, (c_self − m)/2, slack)`.

use std::sync::atomic::{AtomicUsize, Ordering};

use crate::collision::{
    AllowedContacts, Clearance, CollisionModel, DisplacementBound, MotionChain, MotionOptions, State, Swab,
};
use crate::space::{Config, PlanningSpace, Validity};

/// How many checks a [`CollisionValidity`] has answered.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct CheckCounts {
    /// `is_valid` calls.
    pub valid: usize,
    /// `free_radius` calls.
    pub radius: usize,
    /// `motion_is_valid` calls.
    pub motions: usize,
    /// State checks made inside those motion checks.
    pub motion_states: usize,
}

impl CheckCounts {
    /// Every state check (direct and inside motion checks).
    pub fn states(&self) -> usize {
        self.valid + self.radius + self.motion_states
    }
}

/// The collision model as a planner's world: one robot, one (or no) held swab, one step's
/// allowed contacts.
#[derive(Debug)]
pub struct CollisionValidity<'a> {
    model: &'a CollisionModel,
    swab: Option<&'a Swab>,
    allowed: &'a AllowedContacts,
    space: PlanningSpace,
    motion: MotionOptions,
    // Atomics, not cells: the trait takes `&self` and the world may be shared across threads.
    valid: AtomicUsize,
    radius: AtomicUsize,
    motions: AtomicUsize,
    motion_states: AtomicUsize,
}

impl<'a> CollisionValidity<'a> {
    /// The world of `model` with `swab` held (or none) and `allowed` contacts; the planning
    /// space has the angle limits, then the stage's travel when `with_stage`.
    pub fn new(
        model: &'a CollisionModel,
        swab: Option<&'a Swab>,
        allowed: &'a AllowedContacts,
        with_stage: bool,
    ) -> Self {
        let bound = DisplacementBound::new(model, swab);
        let robot = model.robot();
        let mut lower: Vec<f64> = robot.sections().iter().map(|s| -s.limit).collect();
        let mut upper: Vec<f64> = robot.sections().iter().map(|s| s.limit).collect();
        let mut weights = bound.arms().to_vec();
        if with_stage {
            let (min, max) = model.config().stage.range();
            lower.push(min);
            upper.push(max);
            weights.push(1.0);
        }
        Self {
            model,
            swab,
            allowed,
            space: PlanningSpace { lower, upper, weights },
            motion: MotionOptions::default(),
            valid: AtomicUsize::new(0),
            radius: AtomicUsize::new(0),
            motions: AtomicUsize::new(0),
            motion_states: AtomicUsize::new(0),
        }
    }

    /// The same world with other motion-check options.
    pub fn with_motion_options(mut self, options: MotionOptions) -> Self {
        self.motion = options;
        self
    }

    /// The planning space whose metric this world's free radius is measured in.
    pub fn space(&self) -> &PlanningSpace {
        &self.space
    }

    pub fn model(&self) -> &CollisionModel {
        self.model
    }

    pub fn swab(&self) -> Option<&Swab> {
        self.swab
    }

    pub fn allowed(&self) -> &AllowedContacts {
        self.allowed
    }

    /// Whether configurations carry a stage coordinate.
    pub fn has_stage(&self) -> bool {
        self.space.dim() > self.model.dof()
    }

    /// The model state of a configuration; `None` when it is outside the limits or has the
    /// wrong length (such a configuration is simply invalid).
    pub fn state(&self, q: &[f64]) -> Option<State> {
        let dof = self.model.dof();
        let stage = match (q.len(), self.has_stage()) {
            // Without a stage coordinate the stage sits at the start of its travel (0 for a fixed one).
            (n, false) if n == dof => self.model.config().stage.range().0,
            (n, true) if n == dof + 1 => q[dof],
            _ => return None,
        };
        self.model.state(&q[..dof], stage).ok()
    }

    /// The full clearance of a configuration (`None` outside the limits).
    pub fn clearance(&self, q: &[f64]) -> Option<Clearance> {
        self.state(q).map(|s| self.model.clearance(&s, self.swab, self.allowed))
    }

    /// Free radius of a clearance in this space's metric (mm), negative when the margin is not
    /// kept.
    pub fn radius_of(&self, c: &Clearance) -> f64 {
        let m = self.allowed.margin();
        let obstacle = c.obstacle_distance - m;
        // Both parts of a self pair move: their distance changes by up to twice the metric.
        let own = 0.5 * (c.self_distance - m);
        obstacle.min(own).min(c.allowed_slack)
    }

    /// The proven motion check of a segment, with its details.
    pub fn check_motion(&self, a: &[f64], b: &[f64]) -> Option<crate::collision::MotionCheck> {
        let (from, to) = (self.state(a)?, self.state(b)?);
        let check = self.model.check_motion(&from, &to, self.swab, self.allowed, &self.motion);
        self.motion_states.fetch_add(check.checks, Ordering::Relaxed);
        Some(check)
    }

    /// A chain of motion checks in this world, for consecutive segments sharing their ends
    /// (see [`MotionChain`]); check with [`CollisionValidity::check_motion_in`].
    pub fn motion_chain(&self) -> MotionChain<'a> {
        MotionChain::new(self.model, self.swab, self.allowed, self.motion)
    }

    /// As [`CollisionValidity::check_motion`], the segment checked in `chain` (the clearance of
    /// a start that is the previous segment's end is not computed again).
    pub fn check_motion_in(
        &self,
        chain: &mut MotionChain<'_>,
        a: &[f64],
        b: &[f64],
    ) -> Option<crate::collision::MotionCheck> {
        let (from, to) = (self.state(a)?, self.state(b)?);
        let check = chain.check(&from, &to);
        self.motion_states.fetch_add(check.checks, Ordering::Relaxed);
        Some(check)
    }

    /// Checks answered so far.
    pub fn counts(&self) -> CheckCounts {
        CheckCounts {
            valid: self.valid.load(Ordering::Relaxed),
            radius: self.radius.load(Ordering::Relaxed),
            motions: self.motions.load(Ordering::Relaxed),
            motion_states: self.motion_states.load(Ordering::Relaxed),
        }
    }

    /// Resets the counters.
    pub fn reset_counts(&self) {
        for c in [&self.valid, &self.radius, &self.motions, &self.motion_states] {
            c.store(0, Ordering::Relaxed);
        }
    }

    /// A configuration from angles and the stage position (dropped when there is no stage).
    pub fn config(&self, angles: &[f64], stage: f64) -> Config {
        let mut q = angles.to_vec();
        if self.has_stage() {
            q.push(stage);
        }
        q
    }
}

impl Validity for CollisionValidity<'_> {
    fn is_valid(&self, q: &[f64]) -> bool {
        self.valid.fetch_add(1, Ordering::Relaxed);
        self.state(q).is_some_and(|s| self.model.keeps_margin(&s, self.swab, self.allowed))
    }

    fn free_radius(&self, q: &[f64]) -> f64 {
        self.radius.fetch_add(1, Ordering::Relaxed);
        match self.clearance(q) {
            Some(c) if c.margin_ok => self.radius_of(&c).max(0.0),
            Some(c) => self.radius_of(&c).min(0.0),
            None => f64::NEG_INFINITY,
        }
    }

    fn motion_is_valid(&self, a: &[f64], b: &[f64]) -> bool {
        self.motions.fetch_add(1, Ordering::Relaxed);
        self.check_motion(a, b).is_some_and(|c| c.free)
    }
}
