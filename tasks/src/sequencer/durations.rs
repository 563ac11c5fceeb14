//! Where a planned procedure's time goes: per step, per motion, per cause
//! ([`planner::timing::time_by_cause`]: at which limit, ramps, stillness), and how many stops at
//! rest the step's motions make (every motion starts and ends at rest).

use planner::collision::SceneCollision;
use planner::scene::Scene;
use planner::timing::TimeByCause;

use super::procedure::Procedure;
use super::sequence::{SegmentTiming, SegmentTimingError, SequenceOptions};
use crate::steps::Context;

/// One motion's time.
#[derive(Debug, Clone, PartialEq)]
pub struct MotionDuration {
    /// The motion's label ("free motion", a guided segment's, "dwell").
    pub label: String,
    pub duration: f64,
    pub causes: TimeByCause,
    /// Its metric path length (mm; the displacement bound) and the swab tip's (or tool's) travel.
    pub displacement_bound_mm: f64,
    pub tip_travel_mm: f64,
}

/// One step's time.
#[derive(Debug, Clone, PartialEq)]
pub struct StepDuration {
    /// 1-based step index and kind name.
    pub step: usize,
    pub kind: &'static str,
    pub duration: f64,
    pub causes: TimeByCause,
    pub motions: Vec<MotionDuration>,
}

/// Why the attribution could not be made.
#[derive(Debug, thiserror::Error)]
pub enum DurationError {
    #[error("the step context: {0}")]
    Context(#[source] crate::steps::StepFailure),
    #[error("step {step}, motion {motion}: {source}")]
    Motion {
        step: usize,
        motion: usize,
        #[source]
        source: SegmentTimingError,
    },
}

/// Every step of `procedure` (planned in `scene` with `options`), its motions' times per cause.
pub fn step_durations(
    scene: &Scene,
    collision: &SceneCollision,
    options: &SequenceOptions,
    procedure: &Procedure,
) -> Result<Vec<StepDuration>, DurationError> {
    let ctx = Context::new(scene, collision, options.guide).map_err(DurationError::Context)?;
    let timing = SegmentTiming { ctx: &ctx, scene, collision, options };
    let mut out = Vec::new();
    for (i, step) in procedure.steps.iter().enumerate() {
        let mut causes = TimeByCause::default();
        let mut motions = Vec::new();
        for (m, piece) in step.pieces.iter().enumerate() {
            let c = timing.causes(piece).map_err(|source| DurationError::Motion { step: i + 1, motion: m, source })?;
            causes.add(&c);
            motions.push(MotionDuration {
                label: piece.label.clone(),
                duration: piece.trajectory.duration(),
                causes: c,
                displacement_bound_mm: piece.displacement_bound_mm,
                tip_travel_mm: piece.tip_travel_mm,
            });
        }
        out.push(StepDuration {
            step: i + 1,
            kind: step.plan.step.kind().name(),
            duration: step.duration(),
            causes,
            motions,
        });
    }
    Ok(out)
}
