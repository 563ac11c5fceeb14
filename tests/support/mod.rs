//! What the program's integration tests share: running the `swabplan` binary, reading its JSON
//! and CSV, a fresh temporary directory.
// Each test binary uses its own part of this module.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output};

/// Runs the built `swabplan` with `args` from the repository root and waits for it.
pub fn swabplan(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_swabplan"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the binary runs")
}

/// The first line of `out`'s stdout, as JSON.
pub fn json(out: &Output) -> serde_json::Value {
    let text = String::from_utf8_lossy(&out.stdout);
    serde_json::from_str(text.lines().next().expect("a line of output")).expect("JSON")
}

/// An empty directory `swabplan-NAME-PID` in the system's temporary directory (emptied first
/// when a run before left it): one per test, so `name` must be unique across the test binaries.
pub fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("swabplan-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// The 1-based line and column of the `step` cell (the second) of the first row whose phase is
/// `phase`, read from the CSV text itself: line 1 is the header, row k is on line k + 1.
pub fn first_step_cell(text: &str, phase: &str) -> (usize, usize) {
    text.lines()
        .enumerate()
        .skip(1)
        .find_map(|(i, line)| {
            let mut cells = line.split(',');
            let t = cells.next()?;
            (cells.next()? == phase).then(|| (i + 1, t.chars().count() + 2))
        })
        .unwrap_or_else(|| panic!("no row in phase `{phase}`"))
}

/// The commands `swabplan --help` lists (`help` left out), in its order.
pub fn help_commands(help: &str) -> Vec<&str> {
    help.lines()
        .skip_while(|l| !l.starts_with("Commands:"))
        .skip(1)
        .take_while(|l| l.starts_with("  "))
        .filter_map(|l| l.split_whitespace().next())
        .filter(|c| *c != "help")
        .collect()
}
