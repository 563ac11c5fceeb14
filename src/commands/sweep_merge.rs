//! `swabplan sweep-merge FILES...`: the JSON lines of `sweep --shard K/N` for every K put back
//! together (`tasks::sweep::shard::merge`: the shards agree, each once, each patient once) and
//! printed as the single `sweep` with the same options prints them: the table, or with --json
//! the one JSON object, byte for byte. Any disagreement is invalid input (exit 2) naming the file.

use std::path::PathBuf;

use anyhow::Result;
use tasks::sweep::{merge, parse_shard, summarise, MergeError};

use crate::exit::InvalidInput;
use crate::output::SCHEMA_VERSION;

#[derive(clap::Args)]
pub struct Args {
    /// The shards' files (`sweep --shard K/N` output), one per K, in any order.
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// The single run's JSON object instead of its table.
    #[arg(long)]
    json: bool,
}

pub fn run(args: &Args) -> Result<()> {
    let mut shards = Vec::with_capacity(args.files.len());
    for path in &args.files {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| InvalidInput(format!("{name}: {e}")))?;
        shards.push(parse_shard(&name, &text, SCHEMA_VERSION).map_err(invalid)?);
    }
    let merged = merge(&shards).map_err(invalid)?;
    let h = &merged.header;
    eprintln!(
        "swabplan: sweep-merge: {} shards, {} patients x {} margins = {} runs",
        h.shards,
        h.variants,
        h.margins.len(),
        merged.outcomes.len()
    );
    let summary = summarise(&merged.outcomes, h.variants, h.seed, h.scene_margin, &merged.refusals);
    super::sweep::print_summary(&h.scene, h.spread, h.place, &summary, args.json, None)
}

/// Shards that do not merge are invalid input (exit status 2).
fn invalid(e: MergeError) -> anyhow::Error {
    InvalidInput(e.to_string()).into()
}
