//! Ctrl-C during `sweep` or `suite`: what finished is printed, marked as interrupted, and the
//! program exits 1. Each test waits for an event on stderr (a finished run), never for a fixed
//! time, before it sends SIGINT.
#![cfg(unix)]

use std::io::{BufRead, BufReader, Read};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::Duration;

/// Starts `swabplan ARGS` on one thread, its stderr's lines sent to the receiver as they come.
fn start(args: &[&str]) -> (Child, mpsc::Receiver<String>) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_swabplan"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("RAYON_NUM_THREADS", "1")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary starts");
    let stderr = child.stderr.take().expect("stderr");
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        for line in BufReader::new(stderr).lines().map_while(Result::ok) {
            if tx.send(line).is_err() {
                break;
            }
        }
    });
    (child, rx)
}

/// Waits (up to a generous bound, for a loaded machine) for a stderr line that `event` accepts;
/// returns every line read so far.
fn wait_for(rx: &mpsc::Receiver<String>, event: impl Fn(&str) -> bool) -> Vec<String> {
    let mut seen = Vec::new();
    loop {
        match rx.recv_timeout(Duration::from_secs(300)) {
            Ok(line) => {
                let hit = event(&line);
                seen.push(line);
                if hit {
                    return seen;
                }
            }
            Err(e) => panic!("no such line on stderr ({e}); got {seen:?}"),
        }
    }
}

fn sigint(child: &Child) {
    let status = Command::new("kill").args(["-INT", &child.id().to_string()]).status().expect("kill runs");
    assert!(status.success(), "kill -INT failed");
}

/// Waits for the exit; returns its status code, stdout and the rest of stderr.
fn finish(mut child: Child, rx: &mpsc::Receiver<String>, mut seen: Vec<String>) -> (Option<i32>, String, String) {
    let mut stdout = String::new();
    child.stdout.take().expect("stdout").read_to_string(&mut stdout).expect("stdout");
    let status = child.wait().expect("wait");
    seen.extend(rx.iter());
    (status.code(), stdout, seen.join("\n"))
}

#[test]
fn an_interrupted_sweep_prints_the_finished_patients_and_exits_1() {
    // One thread, 24 patients: the first progress line comes after 6 runs, long before the last.
    for json in [false, true] {
        let mut args = vec!["sweep", "scenes/clinic.yaml", "--variants", "24"];
        if json {
            args.push("--json");
        }
        let (child, rx) = start(&args);
        let seen = wait_for(&rx, |l| l.starts_with("swabplan: sweep: 6/24 runs done"));
        sigint(&child);
        let (code, stdout, stderr) = finish(child, &rx, seen);
        assert_eq!(code, Some(1), "{stderr}");
        let finished = if json {
            let v: serde_json::Value = serde_json::from_str(stdout.trim()).expect("one JSON object");
            assert_eq!(v["interrupted"], true, "{v}");
            assert_eq!(v["variants"], 24, "{v}");
            let finished = v["finished"].as_u64().expect("finished") as usize;
            // The summary is the finished patients': one run each at the one margin.
            assert_eq!(v["by_margin"][0]["runs"].as_u64(), Some(finished as u64), "{v}");
            assert_eq!(v["men"].as_u64().unwrap() + v["women"].as_u64().unwrap(), finished as u64, "{v}");
            finished
        } else {
            let first = stdout.lines().next().unwrap_or_default();
            let n = first
                .strip_prefix("sweep of scenes/clinic.yaml: interrupted after ")
                .and_then(|r| r.split_whitespace().next())
                .and_then(|n| n.parse::<usize>().ok())
                .unwrap_or_else(|| panic!("not marked as interrupted: {stdout}"));
            assert!(first.contains(&format!("{n} of 24 patients")), "{first}");
            assert!(stdout.contains("failures"), "the whole table: {stdout}");
            n
        };
        assert!((6..24).contains(&finished), "{finished} finished: {stderr}");
        assert!(
            stderr.contains(&format!("swabplan: sweep: interrupted by SIGINT after {finished} of 24 patients")),
            "{stderr}"
        );
    }
}

#[test]
fn an_interrupted_suite_prints_the_finished_scenes_and_exits_1() {
    let total = std::fs::read_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/regression"))
        .expect("the suite")
        .filter(|e| e.as_ref().is_ok_and(|e| e.path().extension().is_some_and(|x| x == "yaml")))
        .count();
    for json in [false, true] {
        let mut args = vec!["suite", "scenes/regression"];
        if json {
            args.push("--json");
        }
        let (child, rx) = start(&args);
        // The second scene's line: the first has finished.
        let seen = wait_for(&rx, |l| l.starts_with(&format!("swabplan: [2/{total}] ")));
        sigint(&child);
        let (code, stdout, stderr) = finish(child, &rx, seen);
        assert_eq!(code, Some(1), "{stderr}");
        let lines: Vec<&str> = stdout.lines().collect();
        let finished = if json {
            let summary: serde_json::Value = serde_json::from_str(lines.last().expect("a summary")).expect("JSON");
            assert_eq!(summary["interrupted"], true, "{summary}");
            assert_eq!(summary["of"], total, "{summary}");
            assert_eq!(summary["success"], false, "{summary}");
            let finished = summary["finished"].as_u64().expect("finished") as usize;
            assert_eq!(summary["scenes"].as_u64(), Some(finished as u64));
            assert_eq!(lines.len(), finished + 1, "one line per finished scene, then the summary: {stdout}");
            finished
        } else {
            let last = lines.last().copied().unwrap_or_default();
            let n = last
                .strip_prefix("interrupted after ")
                .and_then(|r| r.split_whitespace().next())
                .and_then(|n| n.parse::<usize>().ok())
                .unwrap_or_else(|| panic!("not marked as interrupted: {stdout}"));
            assert_eq!(last, format!("interrupted after {n} of {total} scenes"));
            // The header, a row per finished scene, then the count line (`K of N scenes pass`) and
            // this one.
            let rows = lines.iter().filter(|l| l.ends_with("  pass") || l.ends_with("  FAIL")).count();
            assert_eq!(rows, n, "{stdout}");
            assert_eq!(lines[lines.len() - 2], format!("{n} of {n} scenes pass"), "{stdout}");
            n
        };
        assert!((2..total).contains(&finished), "{finished} finished: {stderr}");
        assert!(stderr.contains("suite: interrupted by SIGINT"), "{stderr}");
    }
}
