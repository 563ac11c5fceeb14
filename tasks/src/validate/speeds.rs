//! The speed rules near the patient, measured on the rows (what a controller commands), from the
//! robot model and the scene alone:
//! - in the mouth zone: the held part's far end (the tool's origin when nothing is held) moves at
//!   most the zone's cap over every interval with either row inside the zone
//!   ([`ViolationKind::MouthSpeed`]);
//! - near the face ([`planner::pipeline::NearFace`]): over every interval, no point of the tool and of the held part
//!   moves faster than the cap at the smaller of the two rows' distances from the head
//!   ([`ViolationKind::FaceSpeed`]). A capsule `(a, b, r)` moves at most
//!   `max(|Δa|, |Δb|) + r·θ` (θ the tip frame's rotation over the interval): the same bound the
//!   time scaling plans with, computed here from the collision model's posed capsules and the
//!   forward kinematics, not from the time scaling's code. An interval no faster than the
//!   rule's floor cannot exceed any cap and is not measured against one (the peak is over the
//!   faster intervals).
//!
//! The holding and the step of an interval are its second row's, as for clearance.

use nalgebra::{Isometry3, Point3};
use planner::collision::{PartId, SceneCollision, State, Swab};
use planner::pipeline::MouthZone;
use planner::scene::Scene;

use super::rates::RELATIVE_TOLERANCE;
use super::report::{keep_peak, Peak, Violation, ViolationKind};
use super::{ValidateError, ValidateOptions};
use crate::schedule::Schedule;
use crate::steps::Holding;

/// The peaks of the two rules.
pub(crate) struct SpeedPeaks {
    pub mouth: Option<Peak>,
    pub face: Option<Peak>,
}

/// One row as the rules see it.
struct Posed {
    world_from_tip: Isometry3<f64>,
    /// Tool and held-part capsules in the world: (a, b, radius).
    capsules: Vec<(Point3<f64>, Point3<f64>, f64)>,
    /// The held part's far end, or the tool's origin.
    point: Point3<f64>,
}

/// The speed of the held part's far end (the tool's origin when nothing is held) over the
/// motion ending at row `row` (mm/s), and whether the mouth zone's cap applies to it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EndSpeedSample {
    pub row: usize,
    pub speed: f64,
    pub in_mouth_zone: bool,
}

/// The point the mouth zone's rule measures: the held part's far end, or the tool's origin
/// when nothing is held.
pub(crate) fn zone_point(world_from_tool: &Isometry3<f64>, swab: Option<&Swab>) -> Point3<f64> {
    match swab {
        Some(s) => world_from_tool * s.tool_from_swab() * Point3::new(0.0, 0.0, s.length()),
        None => world_from_tool * Point3::origin(),
    }
}

/// Checks both rules; `trace`, when given, gets the far end's speed over every interval
/// ([`super::trace`]).
pub(crate) fn check_speeds(
    scene: &Scene,
    collision: &SceneCollision,
    schedule: &Schedule,
    states: &[Option<State>],
    options: &ValidateOptions,
    out: &mut Vec<Violation>,
    mut trace: Option<&mut Vec<EndSpeedSample>>,
) -> Result<SpeedPeaks, ValidateError> {
    let model = &collision.model;
    let zone = MouthZone::from_landmarks(&scene.head.landmarks);
    let rule = options.near_face;
    let tip_from_tool = *model.envelope().tip_from_tool();
    let mut peaks = SpeedPeaks { mouth: None, face: None };
    let pose = |state: &State, holding: Holding| -> Result<Posed, ValidateError> {
        let swab = holding.part(collision);
        let base_from_tip = kinematics::forward::base_from_tip(model.robot(), state.angles())?;
        let world_from_tip = model.world_from_base_at(state.stage()) * base_from_tip;
        let capsules = model
            .capsules(state, swab)
            .into_iter()
            .filter(|c| matches!(c.part, PartId::Tool | PartId::SwabShaft | PartId::SwabTip))
            .map(|c| (c.a, c.b, c.radius))
            .collect();
        let point = zone_point(&(world_from_tip * tip_from_tool), swab);
        Ok(Posed { world_from_tip, capsules, point })
    };
    let over = |v: f64, limit: f64| v > limit * (1.0 + RELATIVE_TOLERANCE);
    // Row k posed with the holding of the interval ending at it, kept for the next interval
    // when that holds the same: each row is posed once, twice only where the holding changes.
    let mut last: Option<(usize, Holding, Posed)> = None;
    for k in 0..schedule.rows.len().saturating_sub(1) {
        let (Some(from), Some(to)) = (&states[k], &states[k + 1]) else { continue };
        let step = schedule.rows[k + 1].step.filter(|_| schedule.has_step);
        let holding = super::clearance::holding_of(step, options);
        let a = match last.take() {
            Some((row, h, posed)) if row == k && h == holding => posed,
            _ => pose(from, holding)?,
        };
        let b = pose(to, holding)?;
        'interval: {
            let (t0, t1) = (schedule.rows[k].t, schedule.rows[k + 1].t);
            let h = t1 - t0;
            let in_zone = zone.contains(&a.point) || zone.contains(&b.point);
            if let Some(trace) = trace.as_deref_mut() {
                let speed = (b.point - a.point).norm() / h;
                trace.push(EndSpeedSample { row: k + 1, speed, in_mouth_zone: in_zone });
            }
            if in_zone {
                let speed = (b.point - a.point).norm() / h;
                let cap = options.mouth_tip_speed;
                keep_peak(&mut peaks.mouth, "swab end", speed, cap, t0);
                if over(speed, cap) {
                    out.push(violation(
                        t0,
                        t1,
                        ViolationKind::MouthSpeed,
                        "swab end in the mouth zone".into(),
                        speed,
                        cap,
                    ));
                }
            }
            let Some(rule) = rule else { break 'interval };
            let theta = a.world_from_tip.rotation.angle_to(&b.world_from_tip.rotation);
            let moved = a
                .capsules
                .iter()
                .zip(&b.capsules)
                .map(|((a0, a1, r), (b0, b1, _))| (b0 - a0).norm().max((b1 - a1).norm()) + r * theta)
                .fold(0.0, f64::max);
            let speed = moved / h;
            // No cap is below the floor: a slower interval needs no distance.
            if speed <= rule.floor {
                break 'interval;
            }
            let swab = holding.part(collision);
            let d = rule.distance(model, from, swab).min(rule.distance(model, to, swab));
            let Some(cap) = rule.cap(d) else { break 'interval };
            keep_peak(&mut peaks.face, "tool and swab", speed, cap, t0);
            if over(speed, cap) {
                let what = if d <= rule.floor_distance() {
                    format!("tool and swab within {:.1} mm of the head", rule.floor_distance())
                } else {
                    format!("tool and swab {d:.1} mm from the head")
                };
                out.push(violation(t0, t1, ViolationKind::FaceSpeed, what, speed, cap));
            }
        }
        last = Some((k + 1, holding, b));
    }
    Ok(peaks)
}

fn violation(t: f64, t_end: f64, kind: ViolationKind, what: String, value: f64, limit: f64) -> Violation {
    Violation { rows: None, t, t_end: Some(t_end), kind, what, value: Some(value), limit: Some(limit), pair: None }
}
