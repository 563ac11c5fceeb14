//! The whole procedure: every step's timed motions end to end as one trajectory, its schedule
//! with the phase per row (see [`Phase`]), and the events each motion sets
//! ([`Piece::event_at_end`], [`StepPlan::event_at_end`](crate::steps::StepPlan)): `suction_on`
//! where the grasp's descent ends, `break` where the bend ends, `suction_off` at the release.

use std::collections::BTreeMap;
use std::path::Path;

use nalgebra::Isometry3;

use planner::collision::{AllowedContact, AllowedContacts, PartId, SceneCollision, State};
use planner::scene::task::StepKind;
use planner::scene::Scene;
use planner::space::Config;
use planner::timing::{ControlPeriod, Tick, Trajectory};

use super::assembly::assemble;
use super::event::Event;
use super::phase::Phase;
use super::sequence::{
    sequence_from, Piece, SequenceError, SequenceInternal, SequenceOptions, SequenceStart, StepMotion,
};
use crate::schedule::{Schedule, ScheduleError, ScheduleFile};
use crate::steps::Holding;

/// One timed motion's place in the procedure.
#[derive(Debug, Clone, PartialEq)]
pub struct Span {
    /// Start and end tick of the control period.
    pub ticks: (Tick, Tick),
    /// Their times (s, exact: [`ControlPeriod::seconds`]).
    pub t0: f64,
    pub t1: f64,
    /// 1-based step index and kind.
    pub step: usize,
    pub kind: StepKind,
    /// The schedule's step name of its rows.
    pub phase: Phase,
    /// What the tool holds during the motion (from the plan).
    pub holding: Holding,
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
    /// Per phase: what the tool holds and the contacts allowed (the union over the motions of
    /// that phase), for the validator's hooks.
    pub phases: BTreeMap<Phase, (Holding, AllowedContacts)>,
    /// The control period every time of the procedure is a whole number of.
    pub period: ControlPeriod,
    /// The head pose its head-frame motions (the corridor, the strokes) were placed for: what a
    /// re-anchoring moves them from. A plan that only continues (`continue`) keeps it while
    /// the planner's head follows the reports.
    pub world_from_head: Isometry3<f64>,
}

impl Procedure {
    /// Start and end time of step `index` (1-based; s, exact).
    pub fn step_interval(&self, index: usize) -> Option<(f64, f64)> {
        self.step_ticks(index).map(|(a, b)| (self.period.seconds(a), self.period.seconds(b)))
    }

    /// Start and end tick of step `index` (1-based).
    pub fn step_ticks(&self, index: usize) -> Option<(Tick, Tick)> {
        let mine: Vec<&Span> = self.spans.iter().filter(|s| s.step == index).collect();
        Some((mine.first()?.ticks.0, mine.last()?.ticks.1))
    }

    /// The step (index into `steps`) and the piece within it of the procedure's `index`-th
    /// motion (`spans[index]`).
    pub fn motion_place(&self, index: usize) -> Option<(usize, usize)> {
        let mut before = 0;
        for (m, motion) in self.steps.iter().enumerate() {
            if index < before + motion.pieces.len() {
                return Some((m, index - before));
            }
            before += motion.pieces.len();
        }
        None
    }

    /// The motion a schedule row at `t` belongs to (the rule that names the rows: the first
    /// motion ending at or after `t`'s tick, the nearest one); `None` without motions or past
    /// the end.
    pub fn span_at(&self, t: f64) -> Option<&Span> {
        let k = self.period.nearest(t)?;
        self.spans.iter().find(|s| k <= s.ticks.1)
    }

    /// The phase a schedule row at `t` has in this procedure: its motion's, [`Phase::Start`]
    /// for a procedure without motion; `None` past the end.
    pub fn phase_at(&self, t: f64) -> Option<Phase> {
        if self.spans.is_empty() {
            let end = self.schedule.rows.len().saturating_sub(1) as Tick;
            return self.period.nearest(t).filter(|&k| k <= end).map(|_| Phase::Start);
        }
        self.span_at(t).map(|s| s.phase)
    }
}

impl Procedure {
    /// Checks that a schedule file is this procedure's: it has a `step` column and every row's
    /// phase is the one planned at its time. The first row that is not is an error at its
    /// `step` cell (`FILE:LINE:COLUMN`), as any other bad cell of the file.
    pub fn check_phases(&self, file: &ScheduleFile, path: &Path) -> Result<(), ScheduleError> {
        let at = |(line, column): (usize, usize), what: String| ScheduleError::Parse {
            path: path.to_path_buf(),
            line,
            column,
            what,
        };
        if !file.schedule.has_step {
            return Err(at((1, 1), "expected a `step` column after `t`: what is held at each row is not known".into()));
        }
        for (i, row) in file.schedule.rows.iter().enumerate() {
            let planned = self.phase_at(row.t);
            if row.step == planned && planned.is_some() {
                continue;
            }
            let found = row.step.map_or_else(String::new, |p| p.to_string());
            let what = match planned {
                Some(p) => format!(
                    "step: expected `{p}`, the phase the scene's task plans at t = {} s with this seed; found `{found}`",
                    row.t
                ),
                None => format!(
                    "step: t = {} s is past the end of the scene's task as planned with this seed ({} s)",
                    row.t,
                    self.schedule.duration()
                ),
            };
            return Err(at(file.step_cell(i), what));
        }
        Ok(())
    }
}

impl Procedure {
    /// The rules (what is held, the contacts allowed) per phase of an abort's schedule that
    /// continues this procedure's at `at`: the procedure's phases (the stop is named by the
    /// phase it stops in), `retreat` holding what is held at `at` with the contacts of the phase
    /// at `at` (its guided legs lift off the sampled tissue, leave the tube past its rim, the
    /// holder's hole), `retreat_park` holding the same and touching nothing (`touch_nothing`);
    /// `None` past the end.
    pub fn continuation_rules(
        &self,
        at: f64,
        touch_nothing: &AllowedContacts,
    ) -> Option<BTreeMap<Phase, (Holding, AllowedContacts)>> {
        let span = self.span_at(at)?;
        let mut rules = self.phases.clone();
        let contacts = rules.get(&span.phase).map_or_else(|| touch_nothing.clone(), |(_, a)| a.clone());
        rules.insert(Phase::Retreat, (span.holding, contacts));
        rules.insert(Phase::RetreatPark, (span.holding, touch_nothing.clone()));
        Some(rules)
    }

    /// Checks that a schedule file's rows are this procedure's (same times, angles and stage to
    /// 1e-9): a schedule of another scene, seed or robot fails at its first row that differs
    /// (`FILE:LINE:1`), as does one with more or fewer rows.
    pub fn check_rows(&self, file: &ScheduleFile, path: &Path) -> Result<(), ScheduleError> {
        let at = |line: usize, what: String| ScheduleError::Parse { path: path.to_path_buf(), line, column: 1, what };
        let planned = &self.schedule.rows;
        let rows = &file.schedule.rows;
        let same = |a: &[f64], b: &[f64]| a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= 1e-9);
        for (i, (r, p)) in rows.iter().zip(planned).enumerate() {
            let stage_same = match (r.stage, p.stage) {
                (Some(a), Some(b)) => (a - b).abs() <= 1e-9,
                (a, b) => a.is_none() && b.is_none(),
            };
            if (r.t - p.t).abs() > 1e-9 || !same(&r.angles, &p.angles) || !stage_same {
                return Err(at(
                    file.lines.get(i).copied().unwrap_or(1),
                    format!(
                        "the row at t = {} s is not the scene's procedure as planned with this seed (its configuration \
                         differs): the schedule is of another scene, seed or plan",
                        r.t
                    ),
                ));
            }
        }
        if rows.len() != planned.len() {
            let line = file.lines.last().copied().unwrap_or(1);
            return Err(at(
                line,
                format!(
                    "the schedule has {} rows, the scene's procedure as planned with this seed {}: the schedule is of \
                     another scene, seed or plan",
                    rows.len(),
                    planned.len()
                ),
            ));
        }
        Ok(())
    }
}

/// A failed procedure: the error, and the steps planned before it.
#[derive(Debug)]
pub struct ProcedureFailure {
    pub error: SequenceError,
    pub steps: Vec<StepMotion>,
    pub kinds: Vec<StepKind>,
}

/// Plans the scene's whole task (see the module documentation).
pub(crate) fn plan_procedure(
    scene: &Scene,
    collision: &SceneCollision,
    options: &SequenceOptions,
    on_step: &mut dyn FnMut(usize, usize, &str),
) -> Result<Procedure, Box<ProcedureFailure>> {
    plan_remainder(scene, collision, options, &SequenceStart::Scene, None, Vec::new(), on_step)
}

/// Plans the task from `from` (the scene's start, or a step of the task from a state) as a
/// procedure whose first row is `first` (the state at the re-plan's time; `None`: the scene's
/// start): `lead` (timed motions from `first`, e.g. a stop from motion, a way out of the mouth)
/// come first, as the first planned step's first motions, then every step from `from` on.
pub(crate) fn plan_remainder(
    scene: &Scene,
    collision: &SceneCollision,
    options: &SequenceOptions,
    from: &SequenceStart,
    first: Option<&State>,
    lead: Vec<Piece>,
    on_step: &mut dyn FnMut(usize, usize, &str),
) -> Result<Procedure, Box<ProcedureFailure>> {
    let seq = sequence_from(scene, collision, options, from, on_step);
    if let Some(error) = seq.failure {
        return Err(Box::new(ProcedureFailure { error, steps: seq.steps, kinds: seq.kinds }));
    }
    let mut steps = seq.steps;
    if let Some(m) = steps.first_mut() {
        m.pieces.splice(0..0, lead);
    }
    let fail = |e: SequenceInternal, steps: Vec<StepMotion>| {
        Box::new(ProcedureFailure { error: SequenceError::Internal(e), steps, kinds: Vec::new() })
    };
    let start = match first {
        Some(s) => s.clone(),
        None => match collision.start_state(scene) {
            Ok(s) => s,
            Err(e) => return Err(fail(SequenceInternal::Start(e), steps)),
        },
    };
    let mut first: Config = start.angles().to_vec();
    if scene.stage.is_some() {
        first.push(start.stage());
    }
    join_steps(scene, collision, options.period, first, steps)
}

/// The procedure of `steps`' motions end to end from the configuration `first` (the start
/// state for a plan, where a hold rests for its resumption): their trajectory and schedule,
/// spans, events and per-phase rules.
pub(crate) fn join_steps(
    scene: &Scene,
    collision: &SceneCollision,
    period: f64,
    first: Config,
    steps: Vec<StepMotion>,
) -> Result<Procedure, Box<ProcedureFailure>> {
    let fail = |e: SequenceInternal, steps: Vec<StepMotion>| {
        Box::new(ProcedureFailure { error: SequenceError::Internal(e), steps, kinds: Vec::new() })
    };
    let pieces: Vec<&Piece> = steps.iter().flat_map(|m| &m.pieces).collect();
    let assembly = match assemble(&scene.robot, scene.stage.is_some(), period, first, &pieces) {
        Ok(a) => a,
        Err(e) => return Err(fail(SequenceInternal::Assembly(e), steps)),
    };
    let mut spans = Vec::with_capacity(pieces.len());
    let mut events = Vec::new();
    let mut phases: BTreeMap<Phase, (Holding, Vec<AllowedContact>)> = BTreeMap::new();
    let period = assembly.period;
    let mut ticks = assembly.spans.iter();
    let mut t: Tick = 0;
    for m in &steps {
        let kind = m.plan.step.kind();
        for p in &m.pieces {
            let Some(&(k0, k1)) = ticks.next() else { break };
            let (t0, t1) = (period.seconds(k0), period.seconds(k1));
            spans.push(Span { ticks: (k0, k1), t0, t1, step: m.plan.index, kind, phase: p.phase, holding: p.holding });
            let entry = phases.entry(p.phase).or_insert((p.holding, Vec::new()));
            entry.1.extend(p.allowed.entries().iter().cloned());
            events.extend(p.event_at_end.map(|k| Event::new(k, t1)));
            t = k1;
        }
        events.extend(m.plan.event_at_end.map(|k| Event::new(k, period.seconds(t))));
    }
    let mut resolved = BTreeMap::new();
    for (phase, (holding, entries)) in phases {
        match collision.model.allowed_contacts(scene.margin, union(entries)) {
            Ok(a) => {
                resolved.insert(phase, (holding, a));
            }
            Err(source) => return Err(fail(SequenceInternal::PhaseContacts { phase, source }, steps)),
        }
    }
    Ok(Procedure {
        steps,
        trajectory: assembly.trajectory,
        schedule: assembly.schedule,
        events,
        spans,
        phases: resolved,
        period,
        world_from_head: scene.head.world_from_head,
    })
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
