//! The whole procedure: every step's timed motions end to end as one trajectory, its schedule
//! with the step name per row (see [`phase_name`](super::sequence::phase_name)), and the
//! events: `suction_on` when the tool reaches the handle (after the grasp's descent), `break`
//! at the end of the bend, `suction_off` at the release.

use std::collections::BTreeMap;

use planner::collision::{AllowedContact, AllowedContacts, PartId, SceneCollision};
use planner::scene::Scene;
use planner::space::Config;
use planner::timing::Trajectory;

use super::sequence::{sequence, SequenceError, SequenceOptions, StepMotion};
use crate::mcap_export::{Event, BREAK, SUCTION_OFF, SUCTION_ON};
use crate::schedule::Schedule;
use crate::steps::Holding;

/// Rows this close to a motion's end time belong to that motion (s).
const TIME_EPS: f64 = 1e-6;

/// One timed motion's place in the procedure.
#[derive(Debug, Clone, PartialEq)]
pub struct Span {
    pub t0: f64,
    pub t1: f64,
    /// 1-based step index and kind.
    pub step: usize,
    pub kind: &'static str,
    /// The schedule's step name of its rows.
    pub phase: String,
}

/// A planned procedure.
#[derive(Debug, Clone)]
pub struct Procedure {
    pub steps: Vec<StepMotion>,
    pub trajectory: Trajectory,
    /// Resampled at the control period, every row named by its motion's phase.
    pub schedule: Schedule,
    pub events: Vec<Event>,
    /// Every timed motion, in order.
    pub spans: Vec<Span>,
    /// Per schedule step name: what the tool holds and the contacts allowed (the union over
    /// the motions of that name), for the validator's hooks.
    pub phases: BTreeMap<String, (Holding, AllowedContacts)>,
}

impl Procedure {
    /// Start and end time of step `index` (1-based).
    pub fn step_interval(&self, index: usize) -> Option<(f64, f64)> {
        let mine: Vec<&Span> = self.spans.iter().filter(|s| s.step == index).collect();
        Some((mine.first()?.t0, mine.last()?.t1))
    }
}

/// A failed procedure: the error, and the steps planned before it.
#[derive(Debug, Clone)]
pub struct ProcedureFailure {
    pub error: SequenceError,
    pub steps: Vec<StepMotion>,
    pub kinds: Vec<&'static str>,
}

/// Plans the scene's whole task (see the module documentation).
pub fn plan_procedure(
    scene: &Scene,
    collision: &SceneCollision,
    options: &SequenceOptions,
    on_step: &mut dyn FnMut(usize, usize, &str),
) -> Result<Procedure, Box<ProcedureFailure>> {
    let seq = sequence(scene, collision, options, on_step);
    if let Some(error) = seq.failure {
        return Err(Box::new(ProcedureFailure { error, steps: seq.steps, kinds: seq.kinds }));
    }
    let steps = seq.steps;
    let fail = |e: String, steps: Vec<StepMotion>| {
        Box::new(ProcedureFailure { error: SequenceError::Internal(e), steps, kinds: Vec::new() })
    };
    let start = match collision.start_state(scene) {
        Ok(s) => s,
        Err(e) => return Err(fail(e.to_string(), steps)),
    };
    let mut first: Config = start.angles().to_vec();
    if scene.stage.is_some() {
        first.push(start.stage());
    }
    let (mut times, mut configs) = (vec![0.0], vec![first]);
    let mut spans = Vec::new();
    let mut events = Vec::new();
    let mut phases: BTreeMap<String, (Holding, Vec<AllowedContact>)> = BTreeMap::new();
    let mut t = 0.0;
    for m in &steps {
        let kind = m.plan.step.kind();
        for p in &m.pieces {
            let tr = &p.trajectory;
            for (k, (&dt, q)) in tr.times.iter().zip(&tr.configs).enumerate().skip(1) {
                debug_assert!(k > 0);
                times.push(t + dt);
                configs.push(q.clone());
            }
            let t1 = t + tr.duration();
            spans.push(Span { t0: t, t1, step: m.plan.index, kind, phase: p.phase.clone() });
            let entry = phases.entry(p.phase.clone()).or_insert((p.holding, Vec::new()));
            entry.1.extend(p.allowed.entries().iter().cloned());
            match p.label.as_str() {
                "descend onto the handle" => {
                    events.push(Event::new(t1, SUCTION_ON, "the tool grips the swab's handle"))
                }
                "bend at the break point" => events.push(Event::new(
                    t1,
                    BREAK,
                    "the shaft breaks at the break point; the tip part stays in the tube",
                )),
                _ => {}
            }
            t = t1;
        }
        if kind == "release" {
            events.push(Event::new(t, SUCTION_OFF, "the tool lets go of what it holds"));
        }
    }
    let trajectory = match Trajectory::new(times, configs) {
        Ok(tr) => tr,
        Err(e) => return Err(fail(format!("the procedure's trajectory: {e}"), steps)),
    };
    let has_stage = scene.stage.is_some();
    let mut schedule = match Schedule::from_trajectory(&scene.robot, &trajectory, has_stage, options.period) {
        Ok(s) => s,
        Err(e) => return Err(fail(format!("the schedule: {e}"), steps)),
    };
    // A row names the motion that ends at it; the first row the first motion.
    let fallback = spans.first().map_or_else(|| "start".to_string(), |s| s.phase.clone());
    let mut j = 0;
    for row in &mut schedule.rows {
        while j + 1 < spans.len() && row.t > spans[j].t1 + TIME_EPS {
            j += 1;
        }
        row.step = Some(spans.get(j).map_or_else(|| fallback.clone(), |s| s.phase.clone()));
    }
    schedule.has_step = true;
    let mut resolved = BTreeMap::new();
    for (name, (holding, entries)) in phases {
        match collision.model.allowed_contacts(scene.margin, union(entries)) {
            Ok(a) => {
                resolved.insert(name, (holding, a));
            }
            Err(e) => return Err(fail(format!("allowed contacts of `{name}`: {e}"), steps)),
        }
    }
    Ok(Procedure { steps, trajectory, schedule, events, spans, phases: resolved })
}

/// One entry per part and group, with the largest allowance.
fn union(entries: Vec<AllowedContact>) -> Vec<AllowedContact> {
    let mut by: BTreeMap<(String, String), (PartId, f64)> = BTreeMap::new();
    for e in entries {
        let slot = by.entry((e.part.to_string(), e.group.clone())).or_insert((e.part, e.max_penetration));
        slot.1 = slot.1.max(e.max_penetration);
    }
    by.into_iter().map(|((_, group), (part, depth))| AllowedContact::new(part, group, depth)).collect()
}
