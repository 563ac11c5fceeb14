//! `swabplan suite DIR [--json] [--golden GOLDEN_DIR [--update-golden]]`: runs every scene file
//! of DIR (`*.yaml`, by name; each with its `expect:` block, scenes/regression/README.md) with
//! its expectation's seed and checks it: outcome (success, the failure's kind and step, or an
//! invalid scene), the reason's substring, and bounds on duration, path length and smallest
//! clearance. With `--golden`, each run is also compared with its golden file there
//! (`<scene>.golden`); `--update-golden` writes them instead.
//!
//! Prints a table (scene, expected, got, duration, path length, smallest clearance, planning
//! time, PASS/FAIL, then every mismatch), or with `--json` one object per scene and a summary.
//! Exit status: 0 when every scene meets its expectation (and golden file), 1 when one does
//! not, 2 when a scene or its expectation is invalid input (the loader refuses a scene that
//! does not expect it, a missing or malformed `expect:` block, no scene in DIR).
//!
//! On SIGINT/SIGTERM (`crate::deadline::OnSignal::Finish`) the scene under way finishes, no
//! other starts, and the finished scenes are printed as above, marked as interrupted (the
//! summary's `interrupted` and `finished`); exit status 1.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use serde::Serialize;
use tasks::regression::{compare_golden, golden_path, golden_text, run_scene, scene_files, SceneRun};

use crate::exit::{Interrupted, InvalidInput};
use crate::output::{print_json, print_line};

#[derive(clap::Args)]
pub struct Args {
    /// Directory of regression scenes (YAML files with an `expect:` block).
    dir: PathBuf,
    /// One JSON object per scene, then a summary, instead of the table.
    #[arg(long)]
    json: bool,
    /// Directory of golden files to compare each run with (`<scene>.golden`).
    #[arg(long, value_name = "GOLDEN_DIR")]
    golden: Option<PathBuf>,
    /// Write the golden files of --golden from these runs instead of comparing.
    #[arg(long, requires = "golden")]
    update_golden: bool,
}

/// One scene's line.
#[derive(Serialize)]
struct SceneJson {
    scene: String,
    file: String,
    expected: Option<String>,
    got: Option<String>,
    /// The failure's kind and step (1-based index and kind), when it failed.
    kind: Option<String>,
    step_index: Option<usize>,
    step: Option<String>,
    reason: Option<String>,
    duration_s: Option<f64>,
    displacement_bound_mm: Option<f64>,
    tip_travel_mm: Option<f64>,
    min_clearance: Option<f64>,
    seed: Option<u64>,
    planning_ms: Option<f64>,
    /// `match`, `differs`, `missing`, `updated`, or absent without --golden.
    golden: Option<&'static str>,
    pass: bool,
    /// Every way it differs from its expectation (and golden file), or why it is invalid.
    mismatches: Vec<String>,
    invalid: bool,
}

#[derive(Serialize)]
struct SummaryJson {
    dir: String,
    scenes: usize,
    passed: usize,
    failed: usize,
    invalid: usize,
    success: bool,
    /// Only when stopped by a signal: `scenes` etc. count the finished scenes, of `of`.
    #[serde(skip_serializing_if = "Option::is_none")]
    interrupted: Option<bool>,
    #[serde(skip_serializing_if = "Option::is_none")]
    finished: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    of: Option<usize>,
}

pub fn run(args: &Args) -> Result<()> {
    let files = scene_files(&args.dir)
        .map_err(|e| InvalidInput(format!("{}: cannot list the scenes: {e}", args.dir.display())))?;
    if files.is_empty() {
        return Err(InvalidInput(format!("{}: no scene files (*.yaml)", args.dir.display())).into());
    }
    if let (Some(dir), true) = (&args.golden, args.update_golden) {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    let mut rows = Vec::with_capacity(files.len());
    for file in &files {
        if crate::deadline::interrupted().is_some() {
            break;
        }
        eprintln!("swabplan: [{}/{}] {}", rows.len() + 1, files.len(), file.display());
        rows.push(match run_scene(file) {
            Ok(run) => judged(args, file, &run)?,
            Err(e) => invalid(file, e.to_string()),
        });
    }
    if args.json {
        for r in &rows {
            print_json(r)?;
        }
    } else {
        table(&rows)?;
    }
    let invalid = rows.iter().filter(|r| r.invalid).count();
    let failed = rows.iter().filter(|r| !r.pass && !r.invalid).count();
    // A signal during the last scene interrupted nothing: the suite is whole.
    let signal = crate::deadline::interrupted().filter(|_| rows.len() < files.len());
    let summary = SummaryJson {
        dir: args.dir.display().to_string(),
        scenes: rows.len(),
        passed: rows.len() - failed - invalid,
        failed,
        invalid,
        success: failed == 0 && invalid == 0 && signal.is_none(),
        interrupted: signal.as_ref().map(|_| true),
        finished: signal.as_ref().map(|_| rows.len()),
        of: signal.as_ref().map(|_| files.len()),
    };
    if args.json {
        print_json(&summary)?;
    } else {
        print_line(&format!("{} of {} scenes pass", summary.passed, summary.scenes))?;
    }
    if let Some(signal) = signal {
        if !args.json {
            print_line(&format!("interrupted after {} of {} scenes", rows.len(), files.len()))?;
        }
        return Err(Interrupted(format!(
            "suite: interrupted by {signal} after {} of {} scenes",
            rows.len(),
            files.len()
        ))
        .into());
    }
    if invalid > 0 {
        return Err(InvalidInput(format!("{invalid} of {} scenes are invalid input", rows.len())).into());
    }
    if failed > 0 {
        anyhow::bail!("{failed} of {} scenes do not meet their expectation", rows.len());
    }
    Ok(())
}

/// A run checked against its expectation and, with --golden, its golden file.
fn judged(args: &Args, file: &Path, run: &SceneRun) -> Result<SceneJson> {
    let mut mismatches = run.mismatches();
    let golden = match &args.golden {
        None => None,
        Some(dir) => {
            let path = golden_path(dir, run);
            let fresh = golden_text(run);
            if args.update_golden {
                std::fs::write(&path, fresh).with_context(|| format!("writing {}", path.display()))?;
                Some("updated")
            } else {
                match std::fs::read_to_string(&path) {
                    Err(e) => {
                        mismatches
                            .push(format!("no golden file {} ({e}); create it with --update-golden", path.display()));
                        Some("missing")
                    }
                    Ok(stored) => match compare_golden(&stored, &fresh) {
                        Ok(()) => Some("match"),
                        Err(at) => {
                            mismatches.push(format!("golden file {}: {at}", path.display()));
                            Some("differs")
                        }
                    },
                }
            }
        }
    };
    let (kind, step_index, step) = match &run.observed {
        tasks::regression::Observed::Failure { kind, index, step, .. } => {
            (Some(kind.name().to_string()), Some(*index), Some(step.clone()))
        }
        _ => (None, None, None),
    };
    let planned = !matches!(run.observed, tasks::regression::Observed::InvalidScene { .. });
    Ok(SceneJson {
        scene: run.name.clone(),
        file: file.display().to_string(),
        expected: Some(run.expectation.outcome.label()),
        got: Some(run.observed.label()),
        kind,
        step_index,
        step,
        reason: run.observed.reason().map(str::to_string),
        duration_s: planned.then_some(run.measured.duration_s),
        displacement_bound_mm: planned.then_some(run.measured.displacement_bound_mm),
        tip_travel_mm: planned.then_some(run.measured.tip_travel_mm),
        min_clearance: run.measured.min_clearance,
        seed: Some(run.expectation.seed),
        planning_ms: Some(run.elapsed_ms),
        golden,
        pass: mismatches.is_empty(),
        mismatches,
        invalid: false,
    })
}

fn invalid(file: &Path, why: String) -> SceneJson {
    SceneJson {
        scene: file.file_stem().map_or_else(String::new, |s| s.to_string_lossy().into_owned()),
        file: file.display().to_string(),
        expected: None,
        got: None,
        kind: None,
        step_index: None,
        step: None,
        reason: None,
        duration_s: None,
        displacement_bound_mm: None,
        tip_travel_mm: None,
        min_clearance: None,
        seed: None,
        planning_ms: None,
        golden: None,
        pass: false,
        mismatches: vec![why],
        invalid: true,
    }
}

fn table(rows: &[SceneJson]) -> Result<()> {
    let w = rows.iter().map(|r| r.scene.len()).max().unwrap_or(5).max(5);
    let e = rows.iter().filter_map(|r| r.expected.as_ref().map(String::len)).max().unwrap_or(8).max(8);
    let g = rows.iter().filter_map(|r| r.got.as_ref().map(String::len)).max().unwrap_or(3).max(3);
    print_line(&format!(
        "{:<w$}  {:<e$}  {:<g$}  {:>7}  {:>8}  {:>8}  {:>7}  result",
        "scene", "expected", "got", "time s", "bound mm", "clear mm", "plan ms"
    ))?;
    let num = |v: Option<f64>, d: usize| v.map_or_else(|| "-".to_string(), |x| format!("{x:.d$}"));
    for r in rows {
        let result = match (r.invalid, r.pass) {
            (true, _) => "INVALID",
            (false, true) => "pass",
            (false, false) => "FAIL",
        };
        print_line(&format!(
            "{:<w$}  {:<e$}  {:<g$}  {:>7}  {:>8}  {:>8}  {:>7}  {result}",
            r.scene,
            r.expected.as_deref().unwrap_or("-"),
            r.got.as_deref().unwrap_or("-"),
            num(r.duration_s, 2),
            num(r.displacement_bound_mm, 1),
            num(r.min_clearance, 2),
            num(r.planning_ms, 0),
        ))?;
    }
    for r in rows.iter().filter(|r| !r.mismatches.is_empty()) {
        for m in &r.mismatches {
            print_line(&format!("{}: {m}", r.scene))?;
        }
    }
    Ok(())
}
