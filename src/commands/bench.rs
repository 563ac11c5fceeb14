//! `swabplan bench` (being written).

use anyhow::Result;

#[derive(clap::Args)]
pub struct Args {}

pub fn run(_args: &Args) -> Result<()> {
    Err(crate::exit::InvalidInput("`bench` is not available yet".into()).into())
}
