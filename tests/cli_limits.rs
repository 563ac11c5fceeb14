//! The overall time limit (`--time-limit`) and interrupts: the program stops cleanly, with the
//! documented status and one line on stderr, and leaves no temporary or partial file behind.
#![cfg(unix)]

use std::os::unix::process::ExitStatusExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

fn swabplan() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_swabplan"));
    c.current_dir(env!("CARGO_MANIFEST_DIR"));
    c
}

fn output(args: &[&str]) -> Output {
    swabplan().args(args).output().expect("the binary runs")
}

fn temp_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("swabplan-cli-limits-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// The names in `dir` (none when it does not exist).
fn entries(dir: &Path) -> Vec<String> {
    match std::fs::read_dir(dir) {
        Ok(rd) => rd.map(|e| e.expect("entry").file_name().to_string_lossy().into_owned()).collect(),
        Err(_) => Vec::new(),
    }
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn wait_with_timeout(child: &mut Child, limit: Duration) -> std::process::ExitStatus {
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().expect("wait") {
            return status;
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            panic!("the program did not stop within {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(10));
    }
}

fn send(signal: &str, child: &Child) {
    let status = Command::new("kill").args([signal, &child.id().to_string()]).status().expect("kill runs");
    assert!(status.success(), "kill {signal} failed");
}

#[test]
fn past_the_time_limit_run_exits_3_with_one_line_and_writes_nothing() {
    // The option is global: before or after the command's name.
    for (tag, before) in [("before", true), ("after", false)] {
        let dir = temp_dir(tag);
        let out_dir = dir.to_str().expect("utf-8 path");
        let args: Vec<&str> = if before {
            vec!["--time-limit", "0.05", "run", "scenes/clinic.yaml", "--out", out_dir]
        } else {
            vec!["run", "scenes/clinic.yaml", "--out", out_dir, "--time-limit", "0.05"]
        };
        let start = Instant::now();
        let out = output(&args);
        let elapsed = start.elapsed();
        assert_eq!(out.status.code(), Some(3), "{}", stderr(&out));
        assert!(elapsed < Duration::from_secs(10), "stopped after {elapsed:?}");
        let err = stderr(&out);
        let last = err.lines().last().expect("a line on stderr");
        assert_eq!(last, "swabplan: run: time limit of 0.05 s exceeded", "{err}");
        assert!(out.stdout.is_empty(), "nothing on stdout: {}", String::from_utf8_lossy(&out.stdout));
        assert_eq!(entries(&dir), Vec::<String>::new(), "no file at all in the output directory");
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn the_time_limit_holds_for_the_other_planning_commands_too() {
    let out = output(&["dry-run", "scenes/clinic.yaml", "--time-limit", "0.05"]);
    assert_eq!(out.status.code(), Some(3), "{}", stderr(&out));
    assert!(stderr(&out).ends_with("swabplan: dry-run: time limit of 0.05 s exceeded\n"), "{}", stderr(&out));
}

#[test]
fn a_command_within_its_limit_is_unaffected() {
    let out = output(&["--time-limit", "30", "schema"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(stderr(&out).is_empty());
    let out = output(&["check", "scenes/clinic.yaml", "--time-limit", "120"]);
    assert!(out.status.success(), "{}", stderr(&out));
}

#[test]
fn an_invalid_time_limit_is_a_usage_error() {
    for bad in ["-1", "0", "nan", "NaN", "inf", "-inf", "ten", "", "1e400"] {
        let out = output(&["--time-limit", bad, "schema"]);
        assert_eq!(out.status.code(), Some(2), "--time-limit {bad:?}: {}", stderr(&out));
        let err = stderr(&out);
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.starts_with("swabplan: ") && err.contains("--time-limit"), "{err}");
        assert!(err.contains("seconds"), "says what was expected: {err}");
    }
}

#[test]
fn an_interrupt_while_the_outputs_are_written_leaves_no_file() {
    // Test-only hook: the run sleeps after writing its six temporary files and before renaming
    // them, so the interrupt lands mid-write every time.
    for signal in ["-INT", "-TERM"] {
        let dir = temp_dir(&format!("interrupt{signal}"));
        let mut child = swabplan()
            .args(["run", "scenes/clinic.yaml", "--out", dir.to_str().expect("utf-8 path")])
            .env("SWABPLAN_TEST_PAUSE_BEFORE_RENAME_MS", "60000")
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("the binary starts");
        let start = Instant::now();
        let temps = loop {
            let names = entries(&dir);
            if names.len() == 6 && names.iter().all(|n| n.starts_with('.') && n.contains(".tmp-")) {
                break names;
            }
            if let Some(status) = child.try_wait().expect("wait") {
                panic!("the run ended ({status}) before writing: {names:?}");
            }
            assert!(start.elapsed() < Duration::from_secs(600), "no temporary files: {names:?}");
            std::thread::sleep(Duration::from_millis(20));
        };
        send(signal, &child);
        let status = wait_with_timeout(&mut child, Duration::from_secs(10));
        let out = child.wait_with_output().expect("output");
        assert_eq!(status.code(), Some(1), "{}", stderr(&out));
        let name = if signal == "-INT" { "SIGINT" } else { "SIGTERM" };
        assert!(stderr(&out).ends_with(&format!("swabplan: run: interrupted by {name}\n")), "{}", stderr(&out));
        assert_eq!(entries(&dir), Vec::<String>::new(), "the temporaries {temps:?} are removed");
        assert!(out.stdout.is_empty(), "no summary");
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn interrupts_at_various_times_leave_no_temporary_file() {
    for (i, ms) in [30u64, 150, 400].into_iter().enumerate() {
        let dir = temp_dir(&format!("early{i}"));
        let mut child = swabplan()
            .args(["run", "scenes/clinic.yaml", "--out", dir.to_str().expect("utf-8 path")])
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("the binary starts");
        std::thread::sleep(Duration::from_millis(ms));
        send("-INT", &child);
        let status = wait_with_timeout(&mut child, Duration::from_secs(10));
        let out = child.wait_with_output().expect("output");
        // Interrupted (1); a run that finished first (0) must have written all six files; on a
        // loaded machine the signal may even come before the handler is installed (killed by it).
        let names = entries(&dir);
        match (status.code(), status.signal()) {
            (Some(1), _) | (None, Some(2)) => assert_eq!(names, Vec::<String>::new(), "after {ms} ms"),
            (Some(0), _) => assert_eq!(names.len(), 6, "{names:?}"),
            other => panic!("status {other:?} after {ms} ms: {}", stderr(&out)),
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}
