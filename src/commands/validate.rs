//! `swabplan validate` (being written).

use anyhow::Result;

#[derive(clap::Args)]
pub struct Args {}

pub fn run(_args: &Args) -> Result<()> {
    Err(crate::exit::InvalidInput("`validate` is not available yet".into()).into())
}
