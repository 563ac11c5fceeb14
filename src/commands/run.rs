//! `swabplan run`: plans the scene's whole procedure and writes it: procedure.mcap,
//! schedule.csv, schedule.json, report.json, schedule.svg and contacts.csv, all or none.

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, Result};
use files::TempFile;
use serde::Serialize;
use tasks::mcap_export::{sha256_hex, write_recording_into, McapOptions, Recording, RecordingInfo};
use tasks::schedule::WriteOptions;
use tasks::sequencer::{step_reports, Procedure, SequenceOptions, StepReport};

use crate::output::print_json;

#[derive(clap::Args)]
pub struct Args {
    /// Scene file (YAML).
    scene: PathBuf,
    /// Output directory (created with its parents when missing); it may hold only run's own
    /// files, which are replaced, unless `--force`.
    #[arg(long)]
    out: PathBuf,
    /// Write into `--out` even when it holds other files (they are left alone).
    #[arg(long)]
    force: bool,
    /// A measured head file (YAML or JSON; `swabplan schema head`) replacing the scene's head.
    #[arg(long, value_name = "FILE")]
    head: Option<PathBuf>,
    /// Seed of the free-motion planner.
    #[arg(long, default_value_t = 0, allow_negative_numbers = true, value_parser = crate::input::parse_seed)]
    seed: u64,
    /// Place the platform for the patient first (as `swabplan place`), then plan there.
    #[arg(long)]
    place: bool,
    /// Log time of the recording's t = 0: `now` or an RFC 3339 date and time
    /// (2026-12-17T09:30:00Z, 2026-12-17T10:30:00+01:00). Default 1970-01-01T00:00:00Z, so the
    /// same inputs give the same bytes.
    #[arg(long, value_name = "now|RFC3339", value_parser = crate::input::parse_start_time)]
    start_time: Option<u64>,
}

/// The output files, in the order they are written.
pub const FILES: [&str; 6] =
    ["procedure.mcap", "schedule.csv", "schedule.json", "report.json", "schedule.svg", "contacts.csv"];

#[derive(Serialize)]
struct Summary<'a> {
    success: bool,
    scene: String,
    seed: u64,
    /// The measured head, with `--head`.
    #[serde(skip_serializing_if = "Option::is_none")]
    head: Option<super::scene::HeadJson>,
    steps: usize,
    duration_s: f64,
    rows: usize,
    events: Vec<(&'a str, f64)>,
    mcap_messages: u64,
    out: String,
    files: Vec<&'static str>,
    /// contacts.csv: its rows and blocks, and each sampled region's stiffness.
    contacts: ContactsJson,
    /// With `--place`: the placement found (as `swabplan place --json` prints it).
    #[serde(skip_serializing_if = "Option::is_none")]
    placement: Option<super::place::PlacedJson>,
}

/// The summary's `contacts`.
#[derive(Serialize)]
struct ContactsJson {
    /// Contact ticks (rows of contacts.csv).
    rows: usize,
    /// Contact blocks (one per stroke at a region).
    strokes: usize,
    /// Per sampled region: its stiffness and whether it is the default.
    tissue: Vec<TissueJson>,
}

#[derive(Serialize)]
struct TissueJson {
    region: &'static str,
    stiffness_n_per_mm: f64,
    /// Not given in the head (`head.tissue`): the default.
    assumed: bool,
}

fn contacts_json(scene: &planner::scene::Scene, rows: &[tasks::contacts::ContactRow]) -> ContactsJson {
    let model = tasks::contacts::ContactModel::of_scene(scene);
    ContactsJson {
        rows: rows.len(),
        strokes: rows.last().map_or(0, |r| r.stroke + 1),
        tissue: model
            .regions
            .iter()
            .map(|c| TissueJson {
                region: c.region.name(),
                stiffness_n_per_mm: c.stiffness_n_per_mm,
                assumed: scene.head.params.tissue.is_assumed(c.region),
            })
            .collect(),
    }
}

#[derive(Serialize)]
struct ReportFile<'a> {
    schema_version: u32,
    scene: String,
    seed: u64,
    #[serde(skip_serializing_if = "Option::is_none")]
    head: Option<super::scene::HeadJson>,
    success: bool,
    steps: &'a [StepReport],
    #[serde(skip_serializing_if = "Option::is_none")]
    placement: Option<&'a super::place::PlacedJson>,
}

/// Progress on stderr: plain lines (no cursor control, so a log or pipe stays readable).
pub fn progress(i: usize, n: usize, kind: &str) {
    eprintln!("swabplan: [{i}/{n}] planning `{kind}`");
}

/// Plans the scene's procedure; a failed step is a "no solution" error naming it.
pub fn plan(
    planner: &tasks::Planner,
    seed: u64,
) -> Result<Procedure, (anyhow::Error, Box<tasks::sequencer::ProcedureFailure>)> {
    let options = SequenceOptions { seed, ..SequenceOptions::default() };
    planner.plan_with_progress(&options, &mut |p| progress(p.index, p.count, p.kind)).map_err(|f| {
        let e: anyhow::Error = match &f.error {
            tasks::sequencer::SequenceError::Step { .. } => crate::exit::NoSolution(f.error.to_string()).into(),
            other => anyhow::anyhow!("{other}"),
        };
        (e, f)
    })
}

pub fn run(args: &Args) -> Result<()> {
    let mut planner = super::scene::load_with_head(&args.scene, args.head.as_deref())?;
    // Before any planning: a bad output directory is reported at once.
    crate::output::location::output_dir("--out", &args.out, &FILES, args.force)?;
    let (procedure, placement) = if args.place {
        let placed = super::place::place(&mut planner, args.seed)?;
        let json = super::place::placed_json(&placed);
        (placed.procedure, Some(json))
    } else {
        match plan(&planner, args.seed) {
            Ok(p) => (p, None),
            Err((e, f)) => {
                let mut out = serde_json::json!({
                    "success": false,
                    "kind": f.error.failure_kind().name(),
                    "reason": f.error.to_string()
                });
                if let (Some(h), Some(o)) = (super::scene::HeadJson::of(planner.scene()), out.as_object_mut()) {
                    o.insert("head".into(), serde_json::to_value(h)?);
                }
                print_json(&out)?;
                return Err(e);
            }
        }
    };
    let (scene, collision) = (planner.scene(), planner.collision());
    let mut reports = step_reports(scene, collision, &procedure.steps, &[], None);
    let options = SequenceOptions { seed: args.seed, ..SequenceOptions::default() };
    tasks::sequencer::add_retreats(&mut reports, scene, collision, &procedure, &options);
    std::fs::create_dir_all(&args.out).with_context(|| format!("creating {}", args.out.display()))?;
    // Every temporary file is created (and registered) before anything is written, so a stop
    // (time limit, interrupt: crate::deadline) removes all of them; dropped on an error, they
    // are removed too.
    let mut outputs = FILES
        .iter()
        .map(|f| {
            let target = args.out.join(f);
            TempFile::create(&target).with_context(|| format!("writing {}", target.display()))
        })
        .collect::<Result<Vec<_>>>()?;
    let contacts = tasks::contacts::contacts_of(scene, &procedure.schedule).context("the planned contacts")?;
    let mcap_messages = write_all(args, &planner, &procedure, &reports, placement.as_ref(), &contacts, &mut outputs)?;
    crate::deadline::test_pause_before_rename();
    // All six renames under one lock of the registry: a stop sees all of them or none.
    files::commit_all(outputs).with_context(|| format!("writing the files of {}", args.out.display()))?;
    print_json(&Summary {
        success: true,
        scene: args.scene.display().to_string(),
        seed: args.seed,
        head: super::scene::HeadJson::of(scene),
        steps: procedure.steps.len(),
        duration_s: procedure.schedule.duration(),
        rows: procedure.schedule.rows.len(),
        events: procedure.events.iter().map(|e| (e.kind.name(), e.t)).collect(),
        mcap_messages,
        out: args.out.display().to_string(),
        files: FILES.to_vec(),
        contacts: contacts_json(scene, &contacts),
        placement,
    })
}

/// Writes every file under its temporary name (`outputs`, in the order of [`FILES`]); returns
/// the MCAP message count.
fn write_all(
    args: &Args,
    planner: &tasks::Planner,
    p: &Procedure,
    reports: &[StepReport],
    placement: Option<&super::place::PlacedJson>,
    contacts: &[tasks::contacts::ContactRow],
    outputs: &mut [TempFile],
) -> Result<u64> {
    let (scene, collision) = (planner.scene(), planner.collision());
    let [mcap, csv, json, report_file, svg, contacts_csv] = outputs else {
        anyhow::bail!("internal error: {} output files for {} names", outputs.len(), FILES.len());
    };
    let context = |f: &TempFile| format!("writing {}", f.target().display());
    let recording = Recording { scene, schedule: &p.schedule, events: &p.events, rules: Some((collision, &p.phases)) };
    let options = McapOptions {
        epoch_ns: args.start_time.unwrap_or(0),
        info: Some(recording_info(args, scene)?),
        ..McapOptions::default()
    };
    let summary = write_recording_into(mcap, &recording, &options).with_context(|| context(mcap))?;
    csv.write_all(p.schedule.to_csv(&WriteOptions::default())?.as_bytes()).with_context(|| context(csv))?;
    json.write_all(p.schedule.to_json_text(&WriteOptions::default())?.as_bytes()).with_context(|| context(json))?;
    let report = ReportFile {
        schema_version: crate::output::SCHEMA_VERSION,
        scene: args.scene.display().to_string(),
        seed: args.seed,
        head: super::scene::HeadJson::of(scene),
        success: true,
        steps: reports,
        placement,
    };
    report_file.write_all(serde_json::to_string_pretty(&report)?.as_bytes()).with_context(|| context(report_file))?;
    let steps: Vec<(f64, f64, String)> = p
        .steps
        .iter()
        .filter_map(|m| {
            let (t0, t1) = p.step_interval(m.plan.index)?;
            Some((t0, t1, m.plan.step.kind().to_string()))
        })
        .collect();
    // The clearance panel, measured as `validate --procedure` measures it.
    let profile = tasks::validate::profile_with_plan(scene, planner.collision(), p, &p.schedule, &Default::default())
        .context("the clearance over time, for schedule.svg")?;
    let plot = tasks::plot::PlotInput {
        scene: &args.scene.display().to_string(),
        seed: args.seed,
        schedule: &p.schedule,
        steps: &steps,
        events: &p.events,
        stage_travel: scene.stage.as_ref().map(|s| s.travel),
        profile: Some(&profile),
    };
    svg.write_all(tasks::plot::render_schedule_svg(&plot).as_bytes()).with_context(|| context(svg))?;
    contacts_csv.write_all(tasks::contacts::to_csv(contacts).as_bytes()).with_context(|| context(contacts_csv))?;
    Ok(summary.message_count)
}

/// The recording's metadata record: the scene file as given and its SHA-256, the head file,
/// the seed, this program's version and the task's steps.
fn recording_info(args: &Args, scene: &planner::scene::Scene) -> Result<RecordingInfo> {
    let bytes = std::fs::read(&args.scene).with_context(|| format!("reading {}", args.scene.display()))?;
    Ok(RecordingInfo {
        scene: args.scene.display().to_string(),
        scene_sha256: sha256_hex(&bytes),
        head: args.head.as_ref().map(|h| h.display().to_string()),
        seed: args.seed,
        version: env!("CARGO_PKG_VERSION").to_string(),
        task: scene.task.iter().map(|s| s.kind().name()).collect::<Vec<_>>().join(","),
    })
}
