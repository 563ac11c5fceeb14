//! The service's state machine, run on the planning thread: each request against the current
//! [`Stage`] to one answer line.
//!
//! Stages: `idle` (no plan) → `plan` → `running` (the current plan) ⇄ `hold`/`resume` →
//! `held`; `abort`/`force` (or a head update's `abort` decision) → `aborted`; `plan` again from
//! any stage (the task from the scene's start: the robot at park). A request the stage does not
//! allow is an `invalid_request` answer and changes nothing; so is a failed `plan`, `hold`,
//! `resume` or retreat (`no_solution`).
//!
//! Times: `t` is in the current schedule, from its first row (0): the last `plan` or `resume`
//! answer's CSV. The gate: each plan waits at its `insert` step's start (`gate.t`, from the
//! procedure's motions' step kinds) until `confirm`; before it, a request at `t` past the gate
//! (`abort`, `force`, `hold`, `head`) is refused (at the gate itself it is allowed: the robot
//! waits there at rest). A resumption keeps the gate open once confirmed; else its gate is its
//! own `insert` start.

use std::path::PathBuf;

use planner::scene::task::StepKind;
use tasks::hold::{Hold, HoldError, ResumeError};
use tasks::schedule::{Schedule, WriteOptions};
use tasks::sequencer::{Procedure, SequenceOptions};
use tasks::{AbortError, Planner, Retreat, SCHEMA_VERSION};

use super::head::{answer_head, HeadContext, HeadOutcome};
use super::parse::Parsed;
use super::protocol::{
    ConfirmAnswer, ConfirmTag, ErrorAnswer, ErrorBody, ErrorKind, GateJson, HeadRequest, HeadTag, HoldAnswer, HoldTag,
    Id, LegJson, Request, RetreatAnswer, RetreatKind, ScheduleAnswer, ScheduleKind, ServiceJson, ShutdownAnswer,
    ShutdownTag, StopJson, SupersededAnswer, Why,
};

/// The service's settings, from the command line.
#[derive(Debug, Clone)]
pub struct Settings {
    /// `--seed`: of the planning of the task and of every free motion.
    pub seed: u64,
    /// `--latency-ms`: a head report's age when a certification against it is used.
    pub latency_ms: f64,
    /// `--head-speed-mm-s`: the bound on the head's speed.
    pub head_speed_mm_s: f64,
    /// The sequencer's options (the seed above, the defaults otherwise).
    pub options: SequenceOptions,
}

impl Settings {
    /// The latency in s, as `PoseUncertainty::widening` takes it.
    pub fn latency_s(&self) -> f64 {
        self.latency_ms / 1000.0
    }
}

/// The schedules written, numbered in the order written: `0001-plan.csv`, `0002-hold.csv`...
#[derive(Debug)]
pub struct Outputs {
    dir: PathBuf,
    written: usize,
}

impl Outputs {
    pub fn new(dir: PathBuf) -> Self {
        Self { dir, written: 0 }
    }

    /// Writes `schedule` as the next file named `NNNN-{kind}.csv`, whole or not at all (a
    /// file of that name from an earlier session is replaced).
    pub fn write(&mut self, kind: &str, schedule: &Schedule) -> Result<PathBuf, String> {
        let path = self.dir.join(format!("{:04}-{kind}.csv", self.written + 1));
        // Unsynced: the controller reads it at once, and a plan is worthless after a power
        // loss; the sync would cost the answer milliseconds (README, "Planning service").
        let options = WriteOptions { unsynced: true, ..WriteOptions::default() };
        schedule.write_csv_with(&path, &options).map_err(|e| format!("writing {}: {e}", path.display()))?;
        self.written += 1;
        Ok(path)
    }
}

/// The gate before `insert`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Gate {
    /// Waiting at `t` (s, the current schedule's) for `confirm`.
    Closed(f64),
    Open,
    /// No `insert` step in the current schedule (and none confirmed).
    None,
}

impl Gate {
    /// The gate of `procedure`: open when `open` (confirmed before), else at its first
    /// `insert` motion's start.
    fn of(procedure: &Procedure, open: bool) -> Self {
        if open {
            return Gate::Open;
        }
        procedure.spans.iter().find(|s| s.kind == StepKind::Insert).map_or(Gate::None, |s| Gate::Closed(s.t0))
    }

    fn json(self, procedure: &Procedure) -> GateJson {
        match self {
            Gate::Closed(t) => GateJson { t: Some(t), open: false },
            Gate::Open => {
                GateJson { t: procedure.spans.iter().find(|s| s.kind == StepKind::Insert).map(|s| s.t0), open: true }
            }
            Gate::None => GateJson { t: None, open: true },
        }
    }
}

/// The plan the controller executes.
#[derive(Debug, Clone)]
pub struct CurrentPlan {
    pub procedure: Procedure,
    pub gate: Gate,
    /// Its schedule's CSV.
    pub out: PathBuf,
}

/// Where the service is.
#[derive(Debug, Clone)]
pub enum Stage {
    Idle,
    Running(CurrentPlan),
    /// Stopped by `hold` from the plan; `resumed` once planned (by `resume`, or by an abort
    /// from the hold's rest point).
    Held {
        plan: CurrentPlan,
        hold: Box<Hold>,
        resumed: Option<Box<Procedure>>,
    },
    Aborted,
}

/// What the planning thread does after an answer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Next {
    Continue,
    Stop,
}

/// The planner, the settings and the stage.
pub struct Session {
    planner: Planner,
    settings: Settings,
    outputs: Outputs,
    stage: Stage,
    answered: usize,
}

type Answer = Result<String, (ErrorKind, String)>;

fn line_json<T: serde::Serialize>(answer: &T) -> Answer {
    serde_json::to_string(answer).map_err(|e| (ErrorKind::Internal, format!("writing the answer: {e}")))
}

fn invalid(message: String) -> (ErrorKind, String) {
    (ErrorKind::InvalidRequest, message)
}

/// An error answer's line.
pub fn error_line(id: Option<Id>, kind: ErrorKind, message: String) -> String {
    let answer = ErrorAnswer { schema_version: SCHEMA_VERSION, id, error: ErrorBody { kind, message } };
    // An error answer of strings and numbers always serialises.
    serde_json::to_string(&answer).unwrap_or_else(|_| format!("{{\"schema_version\":{SCHEMA_VERSION}}}"))
}

impl Session {
    pub fn new(planner: Planner, settings: Settings, outputs: Outputs) -> Self {
        Self { planner, settings, outputs, stage: Stage::Idle, answered: 0 }
    }

    /// The answer line to a line read, and what to do next.
    pub fn answer(&mut self, parsed: Parsed) -> (String, Next) {
        let Parsed { line, id, request } = parsed;
        let (answer, next) = match request {
            Err(message) => (Err(invalid(message)), Next::Continue),
            Ok(Request::Shutdown) => (self.shutdown(id.clone(), false), Next::Stop),
            Ok(request) => (self.request(line, id.clone(), request), Next::Continue),
        };
        self.answered += 1;
        let text = answer.unwrap_or_else(|(kind, message)| {
            // Every message names its input line (a failed plan or write says so without it).
            let message = if message.starts_with("line ") { message } else { format!("line {line}: {message}") };
            error_line(id, kind, message)
        });
        (text, next)
    }

    /// The answer to a head update superseded before it was started.
    pub fn superseded(&mut self, id: Option<Id>, by_line: usize) -> String {
        self.answered += 1;
        let answer =
            SupersededAnswer { schema_version: SCHEMA_VERSION, id, kind: HeadTag::Tag, superseded: true, by_line };
        line_json(&answer).unwrap_or_else(|(kind, message)| error_line(None, kind, message))
    }

    /// The last line at the end of the input (as `shutdown`).
    pub fn end_of_input(&mut self) -> String {
        let text = self.shutdown(None, true).unwrap_or_else(|(kind, message)| error_line(None, kind, message));
        self.answered += 1;
        text
    }

    fn shutdown(&self, id: Option<Id>, end_of_input: bool) -> Answer {
        line_json(&ShutdownAnswer {
            schema_version: SCHEMA_VERSION,
            id,
            kind: ShutdownTag::Tag,
            answered: self.answered,
            end_of_input,
        })
    }

    fn request(&mut self, line: usize, id: Option<Id>, request: Request) -> Answer {
        match request {
            Request::Plan => self.plan(id),
            Request::Confirm => self.confirm(line, id),
            Request::Abort { t } => self.retreat(line, id, t, None),
            Request::Force { t, force_n } => self.retreat(line, id, t, Some(force_n)),
            Request::Hold { t } => self.hold(line, id, t),
            Request::Resume => self.resume(line, id),
            Request::Head(update) => self.head(line, id, &update),
            Request::Shutdown => self.shutdown(id, false),
        }
    }

    fn plan(&mut self, id: Option<Id>) -> Answer {
        let procedure = self
            .planner
            .plan(&self.settings.options)
            .map_err(|f| (ErrorKind::NoSolution, format!("planning the task: {}", f.error)))?;
        let out = self.outputs.write("plan", &procedure.schedule).map_err(|m| (ErrorKind::Internal, m))?;
        let plan = CurrentPlan { gate: Gate::of(&procedure, false), procedure, out };
        let answer = schedule_answer(id, ScheduleKind::Plan, &plan, &self.settings);
        self.stage = Stage::Running(plan);
        answer
    }

    /// What needs a plan says so when there is none.
    fn no_plan(&self, line: usize, what: &str) -> (ErrorKind, String) {
        let why = match self.stage {
            Stage::Aborted => "the plan was aborted: send `plan` to plan again",
            Stage::Held { .. } => "the plan is held: send `resume` or `abort`",
            _ => "there is no plan yet: send `plan` first",
        };
        invalid(format!("line {line}: type: `{what}` needs a running plan; {why}"))
    }

    fn confirm(&mut self, line: usize, id: Option<Id>) -> Answer {
        let plan = match &mut self.stage {
            Stage::Running(plan) | Stage::Held { plan, .. } => plan,
            _ => return Err(self.no_plan(line, "confirm")),
        };
        let already_open = !matches!(plan.gate, Gate::Closed(_));
        if matches!(plan.gate, Gate::Closed(_)) {
            plan.gate = Gate::Open;
        }
        let gate = plan.gate.json(&plan.procedure);
        line_json(&ConfirmAnswer { schema_version: SCHEMA_VERSION, id, kind: ConfirmTag::Tag, gate, already_open })
    }

    /// `t` within `plan`'s schedule and not past its closed gate.
    fn check_t(line: usize, plan: &CurrentPlan, t: f64) -> Result<(), (ErrorKind, String)> {
        let p = &plan.procedure;
        let period = p.period;
        let end = p.schedule.duration();
        let (Some(k), Some(k_end)) = (period.nearest(t), period.nearest(end)) else {
            return Err(invalid(format!("line {line}: t: {t} s is not a time of the schedule")));
        };
        if k > k_end {
            return Err(invalid(format!(
                "line {line}: t: expected a time within the current schedule (0 to {end} s, to half a control period), got {t} s"
            )));
        }
        if let Gate::Closed(g) = plan.gate {
            if period.nearest(g).is_some_and(|kg| k > kg) {
                return Err(invalid(format!(
                    "line {line}: t: {t} s is past the gate at {g} s: the plan waits there until `confirm`"
                )));
            }
        }
        Ok(())
    }

    fn retreat(&mut self, line: usize, id: Option<Id>, t: f64, force_n: Option<f64>) -> Answer {
        let what = if force_n.is_some() { "force" } else { "abort" };
        let options = self.settings.options.clone();
        let (retreat, from_hold) = match &mut self.stage {
            Stage::Running(plan) => {
                Self::check_t(line, plan, t)?;
                let p = &plan.procedure;
                (self.planner.abort(p, &p.schedule, t, &options).map_err(|e| abort_error(line, e))?, false)
            }
            Stage::Held { plan, hold, resumed } => {
                // The robot rests where the hold ended: retreat from there (`t` is not used).
                if resumed.is_none() {
                    match self.planner.resume(&plan.procedure, hold, &options) {
                        Ok(r) => *resumed = Some(Box::new(r)),
                        Err(ResumeError::NothingLeft) => {}
                        Err(e) => return Err(resume_error(line, e)),
                    }
                }
                let r = match resumed {
                    Some(r) => self.planner.abort(r, &r.schedule, 0.0, &options),
                    // At the plan's end: still there.
                    None => self.planner.abort(&plan.procedure, &plan.procedure.schedule, hold.at, &options),
                };
                (r.map_err(|e| abort_error(line, e))?, true)
            }
            _ => return Err(self.no_plan(line, what)),
        };
        let out = self.outputs.write(what, &retreat.schedule).map_err(|m| (ErrorKind::Internal, m))?;
        self.stage = Stage::Aborted;
        let kind = if force_n.is_some() { RetreatKind::Force } else { RetreatKind::Abort };
        let why = if force_n.is_some() { Why::ForceExceeded } else { Why::Requested };
        line_json(&retreat_answer(id, kind, why, force_n, from_hold, &retreat, out))
    }

    fn hold(&mut self, line: usize, id: Option<Id>, t: f64) -> Answer {
        let plan = match &self.stage {
            Stage::Running(plan) => plan,
            Stage::Held { .. } => {
                return Err(invalid(format!("line {line}: type: the plan is already held: send `resume` or `abort`")))
            }
            _ => return Err(self.no_plan(line, "hold")),
        };
        Self::check_t(line, plan, t)?;
        let hold = self.planner.hold(&plan.procedure, t, &self.settings.options).map_err(|e| match e {
            HoldError::Invalid(e) => invalid(format!("line {line}: t: {e}")),
            e @ HoldError::NoStop { .. } => (ErrorKind::NoSolution, format!("line {line}: {e}")),
            e @ HoldError::Internal(_) => (ErrorKind::Internal, format!("line {line}: {e}")),
        })?;
        let out = self.outputs.write("hold", &hold.schedule).map_err(|m| (ErrorKind::Internal, m))?;
        let answer = HoldAnswer {
            schema_version: SCHEMA_VERSION,
            id,
            kind: HoldTag::Tag,
            at: hold.at,
            from_step: hold.from_step.to_string(),
            stop: StopJson::from(&hold.stop),
            rest_t: hold.rest_t(),
            out: out.display().to_string(),
            rows: hold.schedule.rows.len(),
        };
        let plan = plan.clone();
        self.stage = Stage::Held { plan, hold: Box::new(hold), resumed: None };
        line_json(&answer)
    }

    fn resume(&mut self, line: usize, id: Option<Id>) -> Answer {
        let Stage::Held { plan, hold, resumed } = &mut self.stage else {
            return Err(invalid(format!("line {line}: type: `resume` needs a held plan; send `hold` first")));
        };
        let procedure = match resumed.take() {
            Some(r) => *r,
            None => {
                self.planner.resume(&plan.procedure, hold, &self.settings.options).map_err(|e| resume_error(line, e))?
            }
        };
        let out = match self.outputs.write("resume", &procedure.schedule) {
            Ok(out) => out,
            Err(m) => {
                *resumed = Some(Box::new(procedure));
                return Err((ErrorKind::Internal, m));
            }
        };
        let next = CurrentPlan { gate: Gate::of(&procedure, plan.gate == Gate::Open), procedure, out };
        let answer = schedule_answer(id, ScheduleKind::Resume, &next, &self.settings);
        self.stage = Stage::Running(next);
        answer
    }

    fn head(&mut self, line: usize, id: Option<Id>, update: &HeadRequest) -> Answer {
        match &self.stage {
            Stage::Running(plan) | Stage::Held { plan, .. } => Self::check_t(line, plan, update.t.0)?,
            Stage::Idle | Stage::Aborted => {}
        }
        let ctx = HeadContext {
            line,
            id: id.clone(),
            planner: &mut self.planner,
            stage: &self.stage,
            settings: &self.settings,
            outputs: &mut self.outputs,
        };
        match answer_head(ctx, update) {
            HeadOutcome::Error { kind, message } => Err((kind, message)),
            HeadOutcome::Decided { answer, plan } => {
                let open = match &self.stage {
                    Stage::Running(p) | Stage::Held { plan: p, .. } => p.gate == Gate::Open,
                    _ => false,
                };
                if answer.decision == super::protocol::Decision::Abort {
                    self.stage = Stage::Aborted;
                } else if let Some(procedure) = plan {
                    let out = answer.out.clone().map(PathBuf::from).unwrap_or_default();
                    self.stage =
                        Stage::Running(CurrentPlan { gate: Gate::of(&procedure, open), procedure: *procedure, out });
                }
                line_json(&answer)
            }
        }
    }
}

fn schedule_answer(id: Option<Id>, kind: ScheduleKind, plan: &CurrentPlan, settings: &Settings) -> Answer {
    let p = &plan.procedure;
    line_json(&ScheduleAnswer {
        schema_version: SCHEMA_VERSION,
        id,
        kind,
        out: plan.out.display().to_string(),
        duration_s: p.schedule.duration(),
        rows: p.schedule.rows.len(),
        steps: p.steps.len(),
        gate: plan.gate.json(p),
        service: ServiceJson {
            seed: settings.seed,
            latency_ms: settings.latency_ms,
            head_speed_mm_s: settings.head_speed_mm_s,
        },
    })
}

fn retreat_answer(
    id: Option<Id>,
    kind: RetreatKind,
    why: Why,
    force_n: Option<f64>,
    from_hold: bool,
    r: &Retreat,
    out: PathBuf,
) -> RetreatAnswer {
    RetreatAnswer {
        schema_version: SCHEMA_VERSION,
        id,
        kind,
        why,
        force_n,
        from_hold,
        success: true,
        from_step: r.from_step.to_string(),
        at: r.at,
        holding: format!("{:?}", r.holding).to_lowercase(),
        duration_s: r.duration(),
        min_clearance: r.min_clearance,
        stop: StopJson::from(&r.stop),
        legs: r
            .pieces
            .iter()
            .map(|p| LegJson {
                label: p.label.clone(),
                step: p.phase.to_string(),
                duration_s: p.trajectory.duration(),
                displacement_bound_mm: p.displacement_bound_mm,
                tip_travel_mm: p.tip_travel_mm,
            })
            .collect(),
        rows: r.schedule.rows.len(),
        out: out.display().to_string(),
    }
}

fn abort_error(line: usize, e: AbortError) -> (ErrorKind, String) {
    match e {
        AbortError::Invalid(e) => invalid(format!("line {line}: t: {e}")),
        e @ AbortError::NoRetreat { .. } => (ErrorKind::NoSolution, format!("line {line}: {e}")),
        e @ AbortError::Internal(_) => (ErrorKind::Internal, format!("line {line}: {e}")),
    }
}

fn resume_error(line: usize, e: ResumeError) -> (ErrorKind, String) {
    match e {
        e @ ResumeError::NothingLeft => invalid(format!("line {line}: type: {e}")),
        e @ (ResumeError::Timing { .. } | ResumeError::NotCertified { .. }) => {
            (ErrorKind::NoSolution, format!("line {line}: {e}"))
        }
        e => (ErrorKind::Internal, format!("line {line}: {e}")),
    }
}
