//! `swabplan replan SCENE SCHEDULE.csv --at T (--head FILE | --head-pose X,Y,Z,ROLL,PITCH,YAW)
//! [--out FILE.csv] [--seed N] [--latency-ms MS] [--head-speed-mm-s V] [--horizon-s S]`: what to
//! do now that the head is where the report says, its mouth opened as the head file says (see
//! `tasks::replan`): `continue`, `replanned`, `reanchored`, `retreat_and_retry` or `abort`. The schedule must be the scene's procedure as planned with
//! `--seed` (as for `abort`). Prints `{"schema_version", "decision", "t", "certified_until",
//! "reason", "out", "widening_mm", "margin_mm", "refused": [{"decision", "reason"}], "rows"}`; a new plan's
//! CSV (with `--out`) starts at the state at T, its time 0 being T. Exit 0 for every decision,
//! abort included; 3 when not even a retreat is proven; 2 for bad input.

use std::path::PathBuf;

use anyhow::{Context, Result};
use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use planner::scene::HeadModel;
use serde::Serialize;
use tasks::replan::{Decision, HeadReport, ReplanError, ReplanSettings};
use tasks::sequencer::SequenceOptions;

use crate::exit::{InvalidInput, NoSolution};
use crate::output::print_json;

#[derive(clap::Args)]
pub struct Args {
    /// Scene file (YAML): the scene the schedule was planned in.
    scene: PathBuf,
    /// The procedure's schedule (CSV, with its `step` column).
    schedule: PathBuf,
    /// Time of the head report (s from the schedule's start).
    #[arg(long, allow_negative_numbers = true)]
    at: f64,
    /// The reported head: a measured head file (`swabplan schema head`) with the scene head's
    /// anatomy but for the mouth's opening (its pose, `mouth.height` and `uncertainty` are
    /// what it reports).
    #[arg(long, value_name = "FILE", conflicts_with = "head_pose", required_unless_present = "head_pose")]
    head: Option<PathBuf>,
    /// The reported head as `world_from_head`: position (mm) and roll, pitch, yaw (degrees) as
    /// a scene pose's `position` and `rpy_deg`, replacing `head.pose` (the scene's `pitch_deg`
    /// and `yaw_deg` then 0); its uncertainty is the scene head's.
    #[arg(long, value_name = "X,Y,Z,ROLL_DEG,PITCH_DEG,YAW_DEG", value_parser = parse_pose, allow_hyphen_values = true)]
    head_pose: Option<[f64; 6]>,
    /// Write the new plan's schedule here (CSV; not written for `continue`).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Seed of the planning of the scene's task (as given to `swabplan run`) and of the new plan.
    #[arg(long, default_value_t = 0, allow_negative_numbers = true, value_parser = crate::input::parse_seed)]
    seed: u64,
    /// The oldest the report is while the answer is executed (ms): its frame's arrival, the
    /// answer, and the time until the next answer.
    #[arg(long, default_value_t = tasks::replan::DEFAULT_LATENCY_S * 1e3)]
    latency_ms: f64,
    /// Bound on the head's speed (mm/s).
    #[arg(long, default_value_t = tasks::replan::DEFAULT_HEAD_SPEED_MM_S)]
    head_speed_mm_s: f64,
    /// How far ahead every decision must be proven (s).
    #[arg(long, default_value_t = tasks::replan::DEFAULT_HORIZON_S)]
    horizon_s: f64,
}

fn parse_pose(s: &str) -> Result<[f64; 6], String> {
    let v: Vec<f64> =
        s.split(',').map(|p| p.trim().parse::<f64>().map_err(|e| format!("`{p}`: {e}"))).collect::<Result<_, _>>()?;
    let pose: [f64; 6] = v.try_into().map_err(|v: Vec<f64>| format!("six numbers expected, got {}", v.len()))?;
    if pose.iter().any(|x| !x.is_finite()) {
        return Err("every value must be finite".into());
    }
    Ok(pose)
}

#[derive(Serialize)]
struct RefusedJson {
    decision: &'static str,
    reason: String,
}

#[derive(Serialize)]
struct Answer {
    decision: &'static str,
    t: f64,
    certified_until: f64,
    reason: String,
    out: Option<String>,
    widening_mm: f64,
    margin_mm: f64,
    refused: Vec<RefusedJson>,
    /// Rows of the new plan (0 for `continue`).
    rows: usize,
}

pub fn run(args: &Args) -> Result<()> {
    let mut planner = super::scene::load(&args.scene)?;
    if let Some(out) = &args.out {
        crate::output::location::output_file("--out", out)?;
    }
    let scene = planner.scene().clone();
    let options = SequenceOptions { seed: args.seed, ..SequenceOptions::default() };
    let (procedure, _) = super::scene::planned_schedule(&planner, &args.schedule, &options)?;
    let (report, uncertainty) = match (&args.head, args.head_pose) {
        (Some(path), _) => {
            // A report, not a scene's head: a mouth the swab no longer fits is what it may say
            // (the answer is then not to go in), so the corridor's checks are not applied here.
            let measured = planner::scene::load_head_file(path)?;
            let (reported, solids) = HeadModel::build(&measured.head, f64::NEG_INFINITY)
                .map_err(|e| measured.error(&format!("head.{}", e.field()), e.to_string()))?;
            let opening = measured.head.mouth.height.0;
            // Its anatomy must be the scene head's but for the mouth's opening, which a report
            // may change: the scene's head with that opening must have the file's solids.
            let mut probe = planner.clone();
            if (opening - scene.head.params.mouth.height.0).abs() > tasks::replan::MOUTH_OPENING_TOLERANCE_MM {
                probe.set_mouth_opening(opening).map_err(|e| InvalidInput(format!("{}: {e}", path.display())))?;
            }
            let shapes = |s: &[planner::geometry::Solid]| -> Vec<_> {
                s.iter()
                    .filter(|x| x.rig == planner::geometry::Rig::Head)
                    .map(|x| (x.name.clone(), x.rig_from_shape, x.shape.clone()))
                    .collect()
            };
            if shapes(&solids) != shapes(&probe.layout().solids) {
                return Err(InvalidInput(format!(
                    "{}: the head's anatomy differs from the scene's head in more than the mouth's opening: a \
                     report moves the head and may change its opening, nothing else",
                    path.display()
                ))
                .into());
            }
            let report = HeadReport { world_from_head: reported.world_from_head, mouth_opening: Some(opening) };
            (report, Some(measured.head.uncertainty))
        }
        (None, Some([x, y, z, roll, pitch, yaw])) => {
            let r = UnitQuaternion::from_euler_angles(roll.to_radians(), pitch.to_radians(), yaw.to_radians());
            (HeadReport::from(Isometry3::from_parts(Translation3::new(x, y, z), r)), None)
        }
        (None, None) => return Err(InvalidInput("give --head FILE or --head-pose".into()).into()),
    };
    let settings = ReplanSettings {
        latency: args.latency_ms * 1e-3,
        head_speed: args.head_speed_mm_s,
        horizon: args.horizon_s,
        uncertainty,
        options,
    };
    let answer = match planner.replan(&procedure, args.at, report, &settings) {
        Ok(a) => a,
        Err(e @ (ReplanError::OutsideSchedule { .. } | ReplanError::Settings(_) | ReplanError::Pose(_))) => {
            return Err(InvalidInput(e.to_string()).into())
        }
        Err(e @ (ReplanError::NoRetreat { .. } | ReplanError::MouthClosed { .. })) => {
            let kind = if matches!(e, ReplanError::NoRetreat { .. }) { "no_retreat" } else { "mouth_closed" };
            print_json(&serde_json::json!({ "success": false, "kind": kind, "t": args.at, "reason": e.to_string() }))?;
            return Err(NoSolution(e.to_string()).into());
        }
        Err(e) => return Err(anyhow::anyhow!("{e}")),
    };
    let schedule = answer.plan.as_ref().map(|p| p.schedule());
    let out = match (schedule, &args.out) {
        (Some(s), Some(path)) => {
            s.write_csv(path).with_context(|| format!("writing {}", path.display()))?;
            Some(path.display().to_string())
        }
        _ => None,
    };
    print_json(&Answer {
        decision: answer.decision.name(),
        t: answer.at,
        certified_until: answer.certified_until,
        reason: answer.reason(),
        out,
        widening_mm: answer.widening,
        margin_mm: answer.margin,
        refused: answer
            .refused
            .iter()
            .map(|(d, r): &(Decision, _)| RefusedJson { decision: d.name(), reason: r.to_string() })
            .collect(),
        rows: schedule.map_or(0, |s| s.rows.len()),
    })
}
