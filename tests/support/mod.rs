//! What the program's integration tests share: running the `swabplan` binary.

use std::process::{Command, Output};

/// Runs the built `swabplan` with `args` from the repository root and waits for it.
pub fn swabplan(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_swabplan"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the binary runs")
}
