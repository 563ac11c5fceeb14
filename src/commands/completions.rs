//! `swabplan completions SHELL`: the shell completion script of the whole command line
//! (clap_complete), generated from the same clap definition the program parses with.

use anyhow::{Context, Result};

use crate::output::print_line;

#[derive(clap::Args)]
pub struct Args {
    /// The shell to complete in.
    shell: clap_complete::Shell,
}

pub fn run(args: &Args, mut cli: clap::Command) -> Result<()> {
    let mut script = Vec::new();
    clap_complete::generate(args.shell, &mut cli, "swabplan", &mut script);
    let script = String::from_utf8(script).context("the completion script is not UTF-8")?;
    print_line(script.trim_end())
}
