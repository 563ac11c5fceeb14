//! `swabplan sweep` (stub: being built).

use anyhow::Result;

#[derive(clap::Args)]
pub struct Args {}

pub fn run(_args: &Args) -> Result<()> {
    anyhow::bail!("`sweep` is not built yet")
}
