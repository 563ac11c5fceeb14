//! `swabplan validate SCENE SCHEDULE.csv [--attached | --procedure | --continues PROCEDURE.csv
//! --at T] [--seed N] [--tolerance MM] [--json]`: checks
//! a cable-length schedule (written by `swabplan plan`, `run` or by hand) against the scene and
//! the robot's limits, with the validator of `tasks::validate`, which shares no code with the
//! planner's time scaling. With `--procedure` the rules of each phase (what is held, which
//! contacts are allowed) come from planning the scene's task with `--seed`, and every row's phase
//! must be the one planned at its time (else exit 2 at the first such row's `step` cell); the
//! checks stay the validator's. Without it a `step` column is read (an unknown phase is exit 2)
//! but not used: a warning on stderr says so.
//!
//! With `--continues PROCEDURE.csv --at T` the schedule is an abort's (`swabplan abort`) from
//! the procedure's schedule at T: instead of starting at rest it must continue that schedule at
//! T (its first row the procedure's row at T, `jump`; the acceleration across T, the procedure's
//! interval before T then the abort's first, within every drive's limit, `not_continuous`).
//! PROCEDURE.csv must be the scene's procedure planned with `--seed` (phases and rows, else exit
//! 2); the rules of each row's phase come from that plan, the abort's own phases (`retreat`,
//! `retreat_park`) holding what was held at T, `retreat` with the contacts of T's phase,
//! `retreat_park` touching nothing.
//!
//! With `--contacts CONTACTS.csv` (`run`'s contacts.csv) every row's contact is recomputed from
//! its angles and stage and the scene (`tasks::contacts`) and the file is checked against it:
//! kinds `contact_missing`, `contact_extra`, `contact_block`, `contact_press`, `contact_force`,
//! `above_abort_force`, `abort_force_limit` (exit 3 like any violation); the summary then has
//! `contact_ticks` and `peak_contact_force`. A malformed contacts file is exit 2 at its
//! `FILE:LINE:COLUMN`.
//!
//! The schedule is read strictly (see `tasks::schedule::read`): its header must be this robot's
//! (`t`, optional `step`, `alpha1..alphaN`, the cable names in order, `stage` exactly when the
//! scene has a stage, optional `<cable>_steps`); a bad file is exit 2 with `FILE:LINE:COLUMN`.
//!
//! With `--json`, one line of JSON:
//!
//! ```text
//! {"schema_version":2,"scene":..,"schedule":..,"attached":bool,"procedure":bool,"valid":bool,
//!  "violations":[{"t":s,"t_end":s?,"kind":..,"what":..,"value":x|null,"limit":x|null,"pair":[a,b]?}],
//!  "summary":{"duration":s,"rows":n,"motions_checked":n,"clearance_checks":n,"margin":mm,
//!             "min_clearance":{"mm":x,"t":s,"t_end":s,"pair":[a,b]|null}|null,
//!             "peak_cable_speed":{"what":cable,"value":x,"limit":x,"ratio":x,"t":s}|null,
//!             "peak_cable_accel":..,"peak_stage_speed":..,"peak_stage_accel":..,
//!             "peak_mouth_speed":..,"peak_face_speed":..,
//!             "max_cable_length_error":mm,"unchecked":[text]}}
//! ```
//!
//! `kind` is one of `angle_limit`, `stage_travel`, `cable_speed`, `cable_accel`, `not_at_rest`,
//! `not_continuous`, `jump`,
//! `stage_speed`, `stage_accel`, `cable_length`, `motor_steps`, `gap`, `collision`, `margin`,
//! `allowance`, `unproven_clearance`, `clearance_unchecked`, `mouth_speed`, `face_speed`, and the contact kinds above (units and meaning of `value` and
//! `limit` per kind in `tasks::validate::report::ViolationKind`). `t_end` is there for interval
//! checks (speeds: the interval; clearance: the end of the last failing motion of a merged run)
//! and for a row check failing on consecutive rows (one violation for the run: its last row,
//! the worst value). `gap`: two rows more than one control period (10 ms) apart.
//! `--tolerance MM` sets the cable-length tolerance (default 1e-6 mm).
//! Without `--json`, the same as text: one line per violation, then a summary line.
//!
//! Exit status: 0 valid; 3 the schedule violates something (the report is still printed);
//! 2 the scene or the schedule file is invalid.

use std::path::PathBuf;

use anyhow::Result;
use serde::Serialize;
use tasks::contacts::ContactsFile;
use tasks::schedule::{ReadOptions, Schedule, ScheduleError};
use tasks::sequencer::SequenceOptions;
use tasks::validate::{
    validate_with, validate_with_rules, Continues, ValidateError, ValidateOptions, ValidationReport, Violation,
};

use crate::exit::{InvalidInput, NoSolution};
use crate::output::{print_json, print_line};

#[derive(clap::Args)]
#[command(group(clap::ArgGroup::new("rules").args(["procedure", "continues"]).multiple(false)))]
pub struct Args {
    /// Scene file (YAML).
    scene: PathBuf,
    /// Schedule (CSV).
    schedule: PathBuf,
    /// The swab hangs from the tool for the whole schedule.
    #[arg(long, conflicts_with_all = ["procedure", "continues"])]
    attached: bool,
    /// The schedule is an abort's that continues this procedure schedule (`swabplan run`'s
    /// schedule.csv) at `--at`: checked for continuity there instead of a start at rest, each
    /// row with its phase's rules from planning the scene's task with `--seed`.
    #[arg(long, conflicts_with = "procedure", requires = "at")]
    continues: Option<PathBuf>,
    /// Time (s) in the continued schedule at which the schedule starts (with `--continues`).
    #[arg(long, allow_negative_numbers = true, requires = "continues")]
    at: Option<f64>,
    /// The schedule is the scene's procedure (`swabplan run`'s schedule.csv): check each row
    /// with its step's rules — what the tool holds (nothing, the swab, the handle part) and the
    /// contacts allowed — taken from planning the scene's task with `--seed`.
    #[arg(long)]
    procedure: bool,
    /// Seed of the planning that gives `--procedure` its rules (as given to `swabplan run`).
    #[arg(long, default_value_t = 0, requires = "rules", allow_negative_numbers = true, value_parser = crate::input::parse_seed)]
    seed: u64,
    /// The contacts file written with the schedule (`swabplan run`'s contacts.csv): every
    /// contact tick recomputed from the schedule and the scene and compared with it.
    #[arg(long, value_name = "CONTACTS.csv")]
    contacts: Option<PathBuf>,
    /// Largest |listed − computed| cable length (mm) that counts as the same.
    #[arg(long, value_name = "MM", default_value_t = tasks::validate::DEFAULT_CABLE_LENGTH_TOLERANCE, allow_negative_numbers = true)]
    tolerance: f64,
    /// Print the report as one JSON object instead of text.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct ReportJson<'a> {
    scene: String,
    schedule: String,
    attached: bool,
    procedure: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    continues: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    contacts: Option<String>,
    #[serde(flatten)]
    report: &'a ValidationReport,
}

pub fn run(args: &Args) -> Result<()> {
    if !(args.tolerance.is_finite() && args.tolerance >= 0.0) {
        return Err(InvalidInput(format!("--tolerance must be a number ≥ 0 mm, got {}", args.tolerance)).into());
    }
    let planner = super::scene::load(&args.scene)?;
    let (scene, collision) = (planner.scene(), planner.collision());
    let options = ReadOptions { stage: Some(scene.stage.is_some()), period: None };
    let file = Schedule::read_csv(&args.schedule, &scene.robot, options).map_err(invalid_schedule)?;
    let contacts = args
        .contacts
        .as_deref()
        .map(ContactsFile::read)
        .transpose()
        .map_err(|e| anyhow::Error::new(InvalidInput(e.to_string())).context("reading the contacts file"))?;
    // The per-step rules of the scene's procedure: what each step name holds and may touch.
    let mut join = None;
    let phases = if let Some(continued) = &args.continues {
        let cont = Schedule::read_csv(continued, &scene.robot, options).map_err(invalid_schedule)?;
        let options = SequenceOptions { seed: args.seed, ..SequenceOptions::default() };
        let planned = planner
            .plan(&options)
            .map_err(|f| NoSolution(format!("planning the procedure for its rules: {}", f.error)))?;
        planned
            .check_phases(&cont, continued)
            .and_then(|()| planned.check_rows(&cont, continued))
            .map_err(invalid_schedule)?;
        let at = args.at.unwrap_or(0.0);
        let c = Continues::from_schedule(&cont.schedule, at, planned.period)
            .map_err(|e| InvalidInput(format!("{}: --at: {e}", continued.display())))?;
        let rules = planned
            .continuation_rules(c.at, &collision.touch_nothing)
            .ok_or_else(|| InvalidInput(format!("{}: --at: past the procedure's end", continued.display())))?;
        join = Some(c);
        Some(rules)
    } else if args.procedure {
        if !file.schedule.has_step {
            return Err(InvalidInput(format!(
                "{}: --procedure needs the schedule's `step` column",
                args.schedule.display()
            ))
            .into());
        }
        let options = SequenceOptions { seed: args.seed, ..SequenceOptions::default() };
        let planned = planner
            .plan(&options)
            .map_err(|f| NoSolution(format!("planning the procedure for its rules: {}", f.error)))?;
        // Every row's phase must be the planned one: the rules below are the plan's, per phase.
        planned.check_phases(&file, &args.schedule).map_err(invalid_schedule)?;
        Some(planned.phases)
    } else {
        if file.schedule.has_step {
            eprintln!(
                "swabplan: validate: warning: {} has a `step` column, but without --procedure its phases are not \
                 used: every row is checked with {} held and nothing touched; --procedure is probably meant (the \
                 schedule of `swabplan run`: each step's rules from the planned task)",
                args.schedule.display(),
                if args.attached { "the swab" } else { "nothing" }
            );
        }
        None
    };
    let validate = ValidateOptions {
        attached: args.attached,
        motor_steps: file.motor_steps.as_deref(),
        continues: join.as_ref(),
        contacts: contacts.as_ref(),
        tolerances: tasks::validate::Tolerances {
            cable_length: args.tolerance,
            ..tasks::validate::Tolerances::default()
        },
        // The reader put every row on a tick of this period: a row missing is a gap.
        period: Some(tasks::schedule::DEFAULT_CONTROL_PERIOD.as_seconds()),
        ..ValidateOptions::default()
    };
    let report = match &phases {
        Some(rules) => validate_with_rules(scene, collision, &file.schedule, rules, &validate),
        None => validate_with(scene, collision, &file.schedule, &validate),
    }
    .map_err(|e| match e {
        // The file read, but does not fit this robot or scene: still invalid input.
        ValidateError::Shape(_) | ValidateError::Schedule(_) => {
            anyhow::Error::new(InvalidInput(format!("{}: {e}", args.schedule.display())))
        }
        other => anyhow::Error::new(other).context("validating the schedule"),
    })?;
    if args.json {
        print_json(&ReportJson {
            scene: args.scene.display().to_string(),
            schedule: args.schedule.display().to_string(),
            attached: args.attached,
            procedure: args.procedure,
            continues: args.continues.as_ref().map(|p| p.display().to_string()),
            contacts: args.contacts.as_ref().map(|p| p.display().to_string()),
            report: &report,
        })?;
    } else {
        for v in &report.violations {
            print_line(&violation_text(v))?;
        }
        print_line(&summary_text(&report))?;
    }
    if report.valid {
        Ok(())
    } else {
        Err(NoSolution(format!(
            "{}: {} violation{}",
            args.schedule.display(),
            report.violations.len(),
            if report.violations.len() == 1 { "" } else { "s" }
        ))
        .into())
    }
}

/// Any problem reading the schedule file is invalid input (exit 2); the message already names
/// the file, line and column.
fn invalid_schedule(e: ScheduleError) -> anyhow::Error {
    let message = e.to_string();
    anyhow::Error::new(InvalidInput(message)).context("reading the schedule")
}

fn num(v: Option<f64>) -> String {
    v.map_or_else(|| "-".to_string(), |x| format!("{x}"))
}

fn violation_text(v: &Violation) -> String {
    let when = match v.t_end {
        Some(e) => format!("t = {} .. {} s", v.t, e),
        None => format!("t = {} s", v.t),
    };
    format!("{when}: {}: {}: value {} limit {}", v.kind.name(), v.what, num(v.value), num(v.limit))
}

fn summary_text(r: &ValidationReport) -> String {
    let s = &r.summary;
    let clearance = s.min_clearance.as_ref().map_or_else(
        || "no motion checked".to_string(),
        |m| {
            let pair = m.pair.as_ref().map_or_else(String::new, |[a, b]| format!(" ({a} / {b})"));
            format!("{} mm at t = {} .. {} s{pair}", m.mm, m.t, m.t_end)
        },
    );
    let speed = s.peak_cable_speed.as_ref().map_or_else(
        || "-".to_string(),
        |p| format!("{} mm/s of {} mm/s on {} at t = {} s", p.value, p.limit, p.what, p.t),
    );
    let join = match (s.continues_at, &s.velocity_jump) {
        (Some(at), Some(p)) => {
            format!("; continues at {at} s, velocity jump {} mm/s of {} mm/s on {}", p.value, p.limit, p.what)
        }
        (Some(at), None) => format!("; continues at {at} s"),
        _ => String::new(),
    };
    let contacts = match (s.contact_ticks, &s.peak_contact_force) {
        (Some(n), Some(p)) => {
            format!(
                "; {n} contact ticks, peak force {} N of abort {} N at {} at t = {} s",
                p.value, p.limit, p.what, p.t
            )
        }
        (Some(n), None) => format!("; {n} contact ticks"),
        _ => String::new(),
    };
    format!(
        "{}: {} violations; duration {} s, {} rows; min clearance {clearance}; peak cable speed {speed}{join}{contacts}",
        if r.valid { "valid" } else { "invalid" },
        r.violations.len(),
        s.duration,
        s.rows,
    )
}
