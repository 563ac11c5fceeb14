//! `swabplan place`: searches the platform's adjustments for a placement with which the whole
//! task plans and certifies (`tasks::placement`), prints it (a summary, or JSON with --json)
//! and with --out writes the placed scene file; exit 3 (`no_placement`) when none plans.
//! `run --place` and `dry-run --place` use [`place`] too.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use files::TempFile;
use planner::geometry::Adjustment;
use planner::scene::file_key;
use planner::scene::Placement;
use serde::Serialize;
use tasks::placement::{self, Candidate, Outcome, Placed, PlacementError, Tried};
use tasks::sequencer::SequenceOptions;
use tasks::Planner;

use crate::output::{print_json, print_line};

#[derive(clap::Args)]
pub struct Args {
    /// Scene file (YAML) with a `platform` block.
    scene: PathBuf,
    /// One JSON object instead of the summary.
    #[arg(long)]
    json: bool,
    /// Write the placed scene here (`platform.applied` set, relative paths rewritten; with
    /// `--head`, the measured head as its `head` block).
    #[arg(long)]
    out: Option<PathBuf>,
    /// A measured head file (YAML or JSON; `swabplan schema head`) replacing the scene's head.
    #[arg(long, value_name = "FILE")]
    head: Option<PathBuf>,
    /// Seed of the free-motion planner.
    #[arg(long, default_value_t = 0, allow_negative_numbers = true, value_parser = crate::input::parse_seed)]
    seed: u64,
}

/// A placement as printed: mm and degrees.
#[derive(Serialize)]
pub struct PlacementJson {
    pub x: f64,
    pub y: f64,
    pub height: f64,
    pub yaw_deg: f64,
    pub tilt_deg: f64,
}

impl From<&Placement> for PlacementJson {
    fn from(p: &Placement) -> Self {
        let v = |a| placement::placed_file::file_value(p, a);
        Self {
            x: v(Adjustment::X),
            y: v(Adjustment::Y),
            height: v(Adjustment::Height),
            yaw_deg: v(Adjustment::Yaw),
            tilt_deg: v(Adjustment::Tilt),
        }
    }
}

#[derive(Serialize)]
struct CandidateJson {
    origin: String,
    placement: PlacementJson,
    weighted_travel_mm: f64,
    clamped: Vec<String>,
    result: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    step: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    kind: Option<&'static str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    reason: Option<String>,
}

fn candidate_json(c: &Candidate, outcome: &Outcome) -> CandidateJson {
    let (result, step, kind, reason) = match outcome {
        Outcome::Planned => ("planned", None, None, None),
        Outcome::Refused(_) => ("refused", None, None, Some(outcome.describe())),
        Outcome::Failed { step, kind, reason, .. } => {
            ("failed", Some(step.clone()), Some(kind.name()), Some(reason.clone()))
        }
    };
    CandidateJson {
        origin: c.origin.to_string(),
        placement: (&c.placement).into(),
        weighted_travel_mm: c.placement.weighted_travel(),
        clamped: c.clamped.iter().map(ToString::to_string).collect(),
        result,
        step,
        kind,
        reason,
    }
}

fn tried_json(tried: &[Tried]) -> Vec<CandidateJson> {
    tried.iter().map(|t| candidate_json(&t.candidate, &t.outcome)).collect()
}

/// What `place` (and `--place`) prints of a placement found.
#[derive(Serialize)]
pub struct PlacedJson {
    pub placement: PlacementJson,
    pub weighted_travel_mm: f64,
    in_mouth_clearance_mm: Option<f64>,
    /// The range limits that clamped the chosen candidate.
    limited_by: Vec<String>,
    candidates: Vec<CandidateJson>,
}

pub fn placed_json(p: &Placed) -> PlacedJson {
    PlacedJson {
        placement: (&p.placement).into(),
        weighted_travel_mm: p.weighted_travel,
        in_mouth_clearance_mm: p.in_mouth_clearance,
        limited_by: p.chosen.clamped.iter().map(ToString::to_string).collect(),
        candidates: tried_json(&p.tried),
    }
}

/// Places the platform for `planner`'s scene; no placement prints the failure object
/// (`kind` `no_placement`, the best candidate and every one tried) and is "no solution".
pub fn place(planner: &mut Planner, seed: u64) -> Result<Placed> {
    let options = SequenceOptions { seed, ..SequenceOptions::default() };
    match placement::place(planner, &options) {
        Ok(p) => Ok(p),
        Err(e) => {
            let PlacementError::NoPlacement { tried, best } = &e else {
                return Err(anyhow::Error::new(e).context("placing the platform"));
            };
            let b = &tried[*best];
            print_json(&serde_json::json!({
                "success": false,
                "kind": e.failure_kind().name(),
                "reason": e.to_string(),
                "best": candidate_json(&b.candidate, &b.outcome),
                "candidates": tried_json(tried),
            }))?;
            Err(crate::exit::NoSolution(e.to_string()).into())
        }
    }
}

pub fn run(args: &Args) -> Result<()> {
    let mut planner = super::scene::load_with_head(&args.scene, args.head.as_deref())?;
    if let Some(out) = &args.out {
        crate::output::location::output_file("--out", out)?;
    }
    let placed = place(&mut planner, args.seed)?;
    if let Some(out) = &args.out {
        write_placed(&args.scene, args.head.as_deref(), out, &placed.placement)?;
    }
    if args.json {
        #[derive(Serialize)]
        struct Out<'a> {
            success: bool,
            scene: String,
            seed: u64,
            #[serde(skip_serializing_if = "Option::is_none")]
            head: Option<super::scene::HeadJson>,
            #[serde(flatten)]
            placed: PlacedJson,
            out: Option<&'a Path>,
        }
        print_json(&Out {
            success: true,
            scene: args.scene.display().to_string(),
            seed: args.seed,
            head: super::scene::HeadJson::of(planner.scene()),
            placed: placed_json(&placed),
            out: args.out.as_deref(),
        })
    } else {
        summary(&placed, args.out.as_deref())
    }
}

/// Writes the placed scene file, whole or not at all.
fn write_placed(scene: &Path, head: Option<&Path>, out: &Path, p: &Placement) -> Result<()> {
    let text = std::fs::read_to_string(scene).with_context(|| format!("reading {}", scene.display()))?;
    let head_text = match head {
        Some(h) => Some((std::fs::read_to_string(h).with_context(|| format!("reading {}", h.display()))?, h)),
        None => None,
    };
    let head = head_text.as_ref().map(|(text, path)| placement::HeadText { text, path });
    let mut file = TempFile::create(out).with_context(|| format!("writing {}", out.display()))?;
    let placed = placement::placed_scene_text(&text, scene, out, p, head)?;
    file.write_all(placed.as_bytes()).with_context(|| format!("writing {}", out.display()))?;
    file.commit().with_context(|| format!("writing {}", out.display()))
}

fn summary(p: &Placed, out: Option<&Path>) -> Result<()> {
    let adjustments: Vec<String> = Adjustment::ALL
        .iter()
        .map(|a| format!("{} {}", file_key(*a), placement::placed_file::file_value(&p.placement, *a)))
        .collect();
    print_line(&format!("placement: {} (mm, deg)", adjustments.join(", ")))?;
    print_line(&format!("weighted travel: {:.1} mm (1 deg = 5 mm)", p.weighted_travel))?;
    let clearance = p.in_mouth_clearance.map_or_else(|| "-".into(), |c| format!("{c:.2} mm"));
    print_line(&format!("in-mouth smallest clearance: {clearance}"))?;
    let limits: Vec<String> = p.chosen.clamped.iter().map(ToString::to_string).collect();
    print_line(&format!("limited by: {}", if limits.is_empty() { "nothing".into() } else { limits.join("; ") }))?;
    print_line(&format!("candidates tried: {}", p.tried.len()))?;
    for (i, t) in p.tried.iter().enumerate() {
        print_line(&format!(
            "  {:>2}. {:<28} travel {:>7.1} mm  {}",
            i + 1,
            t.candidate.origin.to_string(),
            t.candidate.placement.weighted_travel(),
            t.outcome.describe()
        ))?;
    }
    if let Some(out) = out {
        print_line(&format!("wrote {}", out.display()))?;
    }
    Ok(())
}
