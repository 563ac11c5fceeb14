//! The dry-run report, one entry per step: duration, path length, smallest clearance with its
//! closest pair (the pairs the step may touch left out), peak cable speed against its drive's
//! limit, the contacts made (part, region, deepest penetration), for `sample` the stroke achieved
//! at each region, and the result.
//!
//! Measured on the timed samples themselves, not taken from the planner's own reports, so that
//! a guided segment and a free motion are measured alike. [`step_clearances`] is the clearance
//! part alone (what the placement search and the sweep need), one clearance per sample.

use std::collections::BTreeMap;

use serde::Serialize;

use kinematics::cable_map;
use planner::collision::{pair_names, Clearance, SceneCollision};
use planner::scene::task::StepKind;
use planner::scene::Scene;

use super::sequence::{SequenceError, StepMotion};
use crate::guided::GuideOptions;
use crate::steps::stroke::StrokeRecord;
use crate::steps::Context;

/// A contact made during a step (penetration > 0 with the margin disregarded).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Contact {
    pub part: String,
    pub region: String,
    /// Deepest penetration (mm).
    pub depth: f64,
}

/// The report of one step.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StepReport {
    /// 1-based.
    pub index: usize,
    pub step: String,
    /// `ok`, `failed`, or `not_planned` (after a failed step).
    pub result: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
    /// The failure kind of a failed step (`unreachable`, `no_path`, ...; see `FailureKind`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failure: Option<&'static str>,
    /// Whether any of its motions was found by the sampling planner from random samples (the
    /// seed's only effect, `Piece::sampled`); false when every motion is guided or a proven
    /// straight connection, so the step's plan is the same for every seed.
    pub sampled: bool,
    pub duration_s: f64,
    /// Metric path length of its motions (mm).
    pub displacement_bound_mm: f64,
    /// How far the swab's tip (the tool's origin when nothing is held) travels over its
    /// motions (mm), by forward kinematics along the executed samples.
    pub tip_travel_mm: f64,
    /// Smallest clearance over its samples (mm), the step's allowed pairs left out.
    pub min_clearance: Option<f64>,
    pub closest: Option<[String; 2]>,
    /// Largest cable speed between samples (mm/s), on the cable nearest its limit.
    pub peak_cable_speed: Option<f64>,
    pub peak_cable: Option<String>,
    pub cable_speed_limit: Option<f64>,
    pub contacts: Vec<Contact>,
    /// For `sample`: the stroke achieved at each region (length, direction, press, window,
    /// `stroke_reduced` where shorter than the task's); absent for the other steps.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub strokes: Vec<StrokeRecord>,
    /// For a step inside the mouth: how long an abort's retreat to park takes (see
    /// [`add_retreats`]); absent for the other steps and until filled in.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub retreat: Option<RetreatReport>,
}

/// The retreat from a step inside the mouth, over [`RETREAT_SAMPLES`] evenly spaced times.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RetreatReport {
    /// The longest retreat (s), over the times from which one was found.
    pub worst_s: Option<f64>,
    /// The time of the procedure it starts from (s).
    pub worst_at: Option<f64>,
    /// Times tried, and from how many no retreat was found (the first reason kept).
    pub samples: usize,
    pub failures: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failure: Option<String>,
}

/// Times per step from which the retreat is planned.
pub const RETREAT_SAMPLES: usize = 5;

/// The steps whose retreat starts inside the mouth.
pub const MOUTH_STEPS: [StepKind; 3] = [StepKind::Insert, StepKind::Sample, StepKind::Retract];

/// Fills in the retreat of each step inside the mouth (see [`crate::abort`]): planned from
/// [`RETREAT_SAMPLES`] times evenly spaced inside the step (the middles of equal parts).
pub fn add_retreats(
    reports: &mut [StepReport],
    scene: &Scene,
    collision: &SceneCollision,
    procedure: &super::Procedure,
    options: &super::SequenceOptions,
) {
    for r in reports
        .iter_mut()
        .filter(|r| r.result == "ok" && StepKind::parse(&r.step).is_some_and(|k| MOUTH_STEPS.contains(&k)))
    {
        let Some((k0, k1)) = procedure.step_ticks(r.index) else { continue };
        let mut out = RetreatReport { worst_s: None, worst_at: None, samples: 0, failures: 0, failure: None };
        for k in 0..RETREAT_SAMPLES {
            // The tick nearest the middle of part k (integer arithmetic: no float time summed).
            let parts = 2 * RETREAT_SAMPLES as u64;
            let tick = k0 + ((k1 - k0) * (2 * k as u64 + 1) + RETREAT_SAMPLES as u64) / parts;
            let at = procedure.period.seconds(tick);
            out.samples += 1;
            match crate::abort::plan_abort(scene, collision, procedure, &procedure.schedule, at, options, 0.0) {
                Ok(retreat) => {
                    let d = retreat.duration();
                    if out.worst_s.is_none_or(|w| d > w) {
                        out.worst_s = Some(d);
                        out.worst_at = Some(at);
                    }
                }
                Err(e) => {
                    out.failures += 1;
                    out.failure.get_or_insert_with(|| e.to_string());
                }
            }
        }
        r.retreat = Some(out);
    }
}

/// The reports of `steps` (planned in order), then the failing step and those not planned.
pub fn step_reports(
    scene: &Scene,
    collision: &SceneCollision,
    steps: &[StepMotion],
    kinds: &[StepKind],
    failure: Option<&SequenceError>,
) -> Vec<StepReport> {
    let ctx = Context::new(scene, collision, GuideOptions::default()).ok();
    let mut out: Vec<StepReport> = steps.iter().map(|m| measure(scene, collision, ctx.as_ref(), m)).collect();
    let blank = |index: usize, step: &str, result, reason| StepReport {
        index,
        step: step.to_string(),
        result,
        reason,
        failure: None,
        sampled: false,
        duration_s: 0.0,
        displacement_bound_mm: 0.0,
        tip_travel_mm: 0.0,
        min_clearance: None,
        closest: None,
        peak_cable_speed: None,
        peak_cable: None,
        cable_speed_limit: None,
        contacts: Vec::new(),
        strokes: Vec::new(),
        retreat: None,
    };
    if let Some(f) = failure {
        let (index, kind) = match f {
            SequenceError::Step { index, kind, .. } => (*index, kind.to_string()),
            _ => (steps.len() + 1, kinds.get(steps.len()).map_or("task", |k| k.name()).to_string()),
        };
        let reason = match f {
            SequenceError::Step { reason, .. } => reason.clone(),
            other => other.to_string(),
        };
        let mut failed = blank(index, &kind, "failed", Some(reason));
        failed.failure = Some(f.failure_kind().name());
        out.push(failed);
        for (i, k) in kinds.iter().enumerate().skip(index) {
            out.push(blank(i + 1, k.name(), "not_planned", None));
        }
    }
    out
}

/// The smallest clearance over a step's timed samples (mm), the step's allowed pairs left out,
/// and its closest pair: the [`StepReport`]'s `min_clearance` and `closest`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StepClearance {
    pub min: Option<f64>,
    pub closest: Option<[String; 2]>,
}

impl StepClearance {
    /// The smallest over `steps` in order (the first on a tie).
    pub fn least(steps: &[StepClearance]) -> StepClearance {
        let mut out = StepClearance::default();
        for s in steps {
            if let Some(d) = s.min.filter(|d| out.min.is_none_or(|m| *d < m)) {
                out = StepClearance { min: Some(d), closest: s.closest.clone() };
            }
        }
        out
    }
}

/// Per step of `steps`, the smallest clearance over its timed samples as [`step_reports`]
/// measures it (each sample's clearance with its motion's held part and allowed contacts; a
/// sample whose clearance is not finite is skipped), without the rest of the report.
pub fn step_clearances(scene: &Scene, collision: &SceneCollision, steps: &[StepMotion]) -> Vec<StepClearance> {
    let ctx = Context::new(scene, collision, GuideOptions::default()).ok();
    let model = &collision.model;
    let dof = scene.robot.dof();
    steps
        .iter()
        .map(|m| {
            let mut best: Option<Clearance> = None;
            for p in &m.pieces {
                let held = ctx.as_ref().and_then(|c| c.attached(p.holding));
                for q in &p.trajectory.configs {
                    let stage = if scene.stage.is_some() { q.get(dof).copied().unwrap_or(0.0) } else { 0.0 };
                    let Some(angles) = q.get(..dof) else { continue };
                    let Ok(s) = model.state(angles, stage) else { continue };
                    let c = model.clearance(&s, held, &p.allowed);
                    if c.distance.is_finite() && best.as_ref().is_none_or(|b| c.distance < b.distance) {
                        best = Some(c);
                    }
                }
            }
            match best {
                Some(c) => StepClearance { min: Some(c.distance), closest: c.closest.as_ref().map(pair_names) },
                None => StepClearance::default(),
            }
        })
        .collect()
}

fn measure(scene: &Scene, collision: &SceneCollision, ctx: Option<&Context>, m: &StepMotion) -> StepReport {
    let model = &collision.model;
    let robot = &scene.robot;
    let dof = robot.dof();
    let mut min: Option<(f64, Option<[String; 2]>)> = None;
    let mut contacts: BTreeMap<(String, String), f64> = BTreeMap::new();
    let mut peak: Option<(f64, f64, String)> = None; // (ratio, speed, cable)
    let (mut lengths, mut prev): (Vec<f64>, Vec<f64>) = (Vec::new(), Vec::new());
    for p in &m.pieces {
        let held = ctx.and_then(|c| c.attached(p.holding));
        let tr = &p.trajectory;
        for (k, q) in tr.configs.iter().enumerate() {
            let stage = if scene.stage.is_some() { q.get(dof).copied().unwrap_or(0.0) } else { 0.0 };
            let Some(angles) = q.get(..dof) else { continue };
            if let Ok(s) = model.state(angles, stage) {
                let c = model.clearance(&s, held, &p.allowed);
                if min.as_ref().is_none_or(|(d, _)| c.distance < *d) {
                    min = Some((c.distance, c.closest.as_ref().map(pair_names)));
                }
                let bare = model.clearance(&s, held, &collision.touch_nothing);
                if bare.distance < 0.0 {
                    if let Some(pair) = bare.closest.as_ref() {
                        let [a, b] = pair_names(pair);
                        let d = contacts.entry((a, b)).or_insert(0.0);
                        *d = d.max(-bare.distance);
                    }
                }
            }
            cable_map::cable_lengths_into(robot, angles, &mut lengths).expect("`..dof` of the configuration");
            if k > 0 {
                let dt = tr.times[k] - tr.times[k - 1];
                for (c, cable) in robot.cables().iter().enumerate() {
                    let (Some(l), Some(l0)) = (lengths.get(c), prev.get(c)) else { continue };
                    let v = (l - l0).abs() / dt;
                    let limit = cable.drive.map_or(f64::INFINITY, |d| d.max_speed);
                    let ratio = v / limit;
                    if peak.as_ref().is_none_or(|(r, ..)| ratio > *r) {
                        peak = Some((ratio, v, cable.name.clone()));
                    }
                }
            }
            std::mem::swap(&mut prev, &mut lengths);
        }
    }
    let limit_of =
        |name: &str| robot.cables().iter().find(|c| c.name == name).and_then(|c| c.drive).map(|d| d.max_speed);
    StepReport {
        index: m.plan.index,
        step: m.plan.step.kind().to_string(),
        result: "ok",
        reason: None,
        failure: None,
        sampled: m.pieces.iter().any(|p| p.sampled),
        duration_s: m.duration(),
        displacement_bound_mm: m.pieces.iter().map(|p| p.displacement_bound_mm).sum(),
        tip_travel_mm: m.pieces.iter().map(|p| p.tip_travel_mm).sum(),
        min_clearance: min.as_ref().map(|(d, _)| *d).filter(|d| d.is_finite()),
        closest: min.and_then(|(_, p)| p),
        peak_cable_speed: peak.as_ref().map(|(_, v, _)| *v),
        cable_speed_limit: peak.as_ref().and_then(|(_, _, n)| limit_of(n)),
        peak_cable: peak.map(|(_, _, n)| n),
        contacts: contacts.into_iter().map(|((part, region), depth)| Contact { part, region, depth }).collect(),
        strokes: m.plan.strokes.clone(),
        retreat: None,
    }
}
