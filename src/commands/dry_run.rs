//! `swabplan dry-run`: plans the scene's whole procedure, writes nothing, and prints the
//! report per step (a table, or JSON with --json); exit 3 when a step fails.

use std::path::PathBuf;

use anyhow::{Context, Result};
use serde::Serialize;
use tasks::schedule::DEFAULT_CONTROL_PERIOD;
use tasks::sequencer::{step_reports, StepReport};

use crate::output::{print_json, print_line};

#[derive(clap::Args)]
pub struct Args {
    /// Scene file (YAML).
    scene: PathBuf,
    /// One JSON object instead of the table.
    #[arg(long)]
    json: bool,
    /// A measured head file (YAML or JSON; `swabplan schema head`) replacing the scene's head.
    #[arg(long, value_name = "FILE")]
    head: Option<PathBuf>,
    /// Seed of the free-motion planner.
    #[arg(long, default_value_t = 0, allow_negative_numbers = true, value_parser = crate::input::parse_seed)]
    seed: u64,
    /// Place the platform for the patient first (as `swabplan place`), then plan there.
    #[arg(long)]
    place: bool,
}

#[derive(Serialize)]
struct DryRun<'a> {
    success: bool,
    scene: String,
    seed: u64,
    /// The measured head, with `--head`.
    #[serde(skip_serializing_if = "Option::is_none")]
    head: Option<super::scene::HeadJson>,
    duration_s: f64,
    steps: &'a [StepReport],
    /// The worst stop of an abort over the schedule (every 0.1 s), when it planned.
    #[serde(skip_serializing_if = "Option::is_none")]
    stop: Option<tasks::abort::StopSweep>,
    #[serde(skip_serializing_if = "Option::is_none")]
    placement: Option<super::place::PlacedJson>,
}

pub fn run(args: &Args) -> Result<()> {
    let mut planner = super::scene::load_with_head(&args.scene, args.head.as_deref())?;
    let mut placement = None;
    let planned = if args.place {
        let placed = super::place::place(&mut planner, args.seed)?;
        placement = Some(super::place::placed_json(&placed));
        Ok(placed.procedure)
    } else {
        super::run::plan(&planner, args.seed)
    };
    let (scene, collision) = (planner.scene(), planner.collision());
    let mut stop = None;
    let (reports, error) = match planned {
        Ok(p) => {
            let mut reports = step_reports(scene, collision, &p.steps, &[], None);
            let options = tasks::sequencer::SequenceOptions { seed: args.seed, ..Default::default() };
            tasks::sequencer::add_retreats(&mut reports, scene, collision, &p, &options);
            stop = Some(
                tasks::abort::stop_sweep(scene, collision, &p, &options, STOP_EVERY)
                    .map_err(|e| anyhow::anyhow!("{e}"))
                    .context("the stops over the schedule")?,
            );
            (reports, None)
        }
        Err((e, f)) => (step_reports(scene, collision, &f.steps, &f.kinds, Some(&f.error)), Some(e)),
    };
    // Whole ticks summed as ticks: the exact total, as every other output prints it.
    let duration = DEFAULT_CONTROL_PERIOD.total(reports.iter().map(|r| r.duration_s));
    if args.json {
        print_json(&DryRun {
            success: error.is_none(),
            scene: args.scene.display().to_string(),
            seed: args.seed,
            head: super::scene::HeadJson::of(scene),
            duration_s: duration,
            steps: &reports,
            stop,
            placement,
        })?;
    } else {
        if let Some(h) = super::scene::HeadJson::of(scene) {
            let assumed = if h.assumed.is_empty() { "none".to_string() } else { h.assumed.join(", ") };
            print_line(&format!("head: measured, {}; assumed (defaults): {assumed}", h.file))?;
        }
        if let Some(p) = &placement {
            print_line(&format!(
                "placement: x {} mm, y {} mm, height {} mm, yaw {} deg, tilt {} deg (weighted travel {:.1} mm)",
                p.placement.x,
                p.placement.y,
                p.placement.height,
                p.placement.yaw_deg,
                p.placement.tilt_deg,
                p.weighted_travel_mm
            ))?;
        }
        table(&reports)?;
        if let Some(s) = &stop {
            print_line(&format!(
                "stop (abort from motion, every {} s, {} times): longest {} s from t = {} s, farthest {:.2} mm of \
                 swab tip from t = {} s; {} by the schedule's own motion, {} failed",
                s.every_s,
                s.samples,
                time(s.worst_time_s),
                time(s.worst_time_at),
                s.worst_distance_mm,
                time(s.worst_distance_at),
                s.by_schedule,
                s.failures
            ))?;
        }
    }
    error.map_or(Ok(()), Err)
}

/// Ticks between the times the dry run plans an abort's stop from (0.1 s).
const STOP_EVERY: u64 = 10;

/// A time as the exact decimal of its tick, with the control period's decimals.
fn time(t: f64) -> String {
    DEFAULT_CONTROL_PERIOD.nearest(t).map_or_else(|| format!("{t}"), |k| DEFAULT_CONTROL_PERIOD.format(k))
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or_else(|| "-".into(), |x| format!("{x:.digits$}"))
}

/// The worst retreat of a step inside the mouth: `8.33`, with `(1 of 5 failed)` when some of
/// its times had none; `-` for the other steps.
fn retreat(r: &StepReport) -> String {
    let Some(t) = &r.retreat else { return "-".into() };
    let worst = t.worst_s.map_or_else(|| "none".to_string(), time);
    match t.failures {
        0 => worst,
        n => format!("{worst} ({n} of {} failed)", t.samples),
    }
}

fn table(reports: &[StepReport]) -> Result<()> {
    use crate::output::table::{Align::*, Table};
    let mut t = Table::new(&[
        ("#", Right),
        ("step", Left),
        ("time s", Right),
        ("tip mm", Right),
        ("bound mm", Right),
        ("clear mm", Right),
        ("closest", Left),
        ("cable mm/s", Right),
        ("contacts (mm)", Left),
        ("retreat s", Right),
        ("result", Left),
    ]);
    for r in reports {
        let closest = r.closest.as_ref().map_or_else(|| "-".into(), |[a, b]| format!("{a}/{b}"));
        let cable = match (r.peak_cable_speed, r.cable_speed_limit) {
            (Some(v), Some(l)) => format!("{v:.1}/{l:.0}"),
            _ => "-".into(),
        };
        let contacts = if r.contacts.is_empty() {
            "-".to_string()
        } else {
            r.contacts.iter().map(|c| format!("{}:{} {:.2}", c.part, c.region, c.depth)).collect::<Vec<_>>().join(", ")
        };
        let result = match &r.reason {
            Some(why) => format!("{}: {why}", r.result),
            None => r.result.to_string(),
        };
        t.push(vec![
            r.index.to_string(),
            r.step.clone(),
            time(r.duration_s),
            format!("{:.1}", r.tip_travel_mm),
            format!("{:.1}", r.displacement_bound_mm),
            opt(r.min_clearance, 2),
            closest,
            cable,
            contacts,
            retreat(r),
            result,
        ]);
    }
    let (header, rows) = t.lines();
    print_line(&header)?;
    for (r, row) in reports.iter().zip(rows) {
        print_line(&row)?;
        // The planned press and its expected force per region (stiffness × press), one line.
        if let Some(abort) = r.strokes.iter().map(|k| k.abort_force_n).reduce(f64::min) {
            let each: Vec<String> = r
                .strokes
                .iter()
                .map(|k| format!("{} {} mm {:.2} N", k.region, k.press_depth_mm, k.expected_force_n))
                .collect();
            print_line(&format!("      contact (press, expected force): {}; abort at {abort} N", each.join(", ")))?;
        }
        // The stroke achieved at each sampled region, under its step, when one was adapted
        // (the JSON always has them; a table of full strokes stays one line per step).
        let adapted = r.strokes.iter().any(|k| k.stroke_reduced || k.press_reduced || k.direction_deg != 0.0);
        for k in r.strokes.iter().filter(|_| adapted) {
            let mut notes = Vec::new();
            if k.stroke_reduced {
                notes.push("stroke reduced: may collect less");
            }
            if k.press_reduced {
                notes.push("press reduced");
            }
            let notes = if notes.is_empty() { String::new() } else { format!("  ({})", notes.join(", ")) };
            print_line(&format!(
                "      {:<16} stroke {} mm, turned {:+}°, press {} mm, window {:+} mm{notes}",
                k.region, k.length_mm, k.direction_deg, k.press_depth_mm, k.window_mm
            ))?;
        }
    }
    Ok(())
}
