//! `swabplan suite` (stub: being built).

use anyhow::Result;

#[derive(clap::Args)]
pub struct Args {}

pub fn run(_args: &Args) -> Result<()> {
    anyhow::bail!("`suite` is not built yet")
}
