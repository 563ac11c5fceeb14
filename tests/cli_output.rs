//! Where the commands write (issue 14, the command line): `run --out` is checked before any
//! planning (a file, a directory holding other files without `--force`, a directory that takes
//! no file), each failure one line naming the user's path; `run` replaces its own files; every
//! command creates the missing directories on the way to its output (`plan`, `abort`,
//! `workspace`).

mod support;

use support::{swabplan, temp_dir};

use std::process::Output;

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Failed before the first step was planned: no progress line, one error line naming `path`.
fn refused_before_planning(o: &Output, status: i32, path: &str, what: &str) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(status), "{err}");
    assert!(!err.contains("planning `"), "planned first: {err}");
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "{err}");
    assert!(lines[0].starts_with(&format!("swabplan: --out {path}: ")), "{err}");
    assert!(lines[0].contains(what), "{err}");
    assert!(!err.contains(".tmp-") && !err.contains("os error"), "{err}");
}

#[test]
fn run_out_at_a_file_is_refused_before_planning() {
    let dir = temp_dir("cli-output-file");
    let file = dir.join("out");
    std::fs::write(&file, "mine").expect("file");
    let p = file.to_str().expect("utf-8");
    let o = swabplan(&["run", "scenes/clinic.yaml", "--out", p]);
    refused_before_planning(&o, 2, p, "is a file, not a directory");
    assert_eq!(std::fs::read_to_string(&file).expect("kept"), "mine");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn run_refuses_a_directory_holding_other_files_unless_forced_and_replaces_its_own() {
    let dir = temp_dir("cli-output-other");
    std::fs::write(dir.join("notes.txt"), "keep me").expect("file");
    let p = dir.to_str().expect("utf-8");
    let o = swabplan(&["run", "scenes/clinic.yaml", "--out", p]);
    refused_before_planning(&o, 2, p, "notes.txt");
    assert!(stderr(&o).contains("--force"), "{}", stderr(&o));
    let names = |d: &std::path::Path| {
        let mut v: Vec<String> = std::fs::read_dir(d)
            .expect("dir")
            .map(|e| e.expect("entry").file_name().to_string_lossy().into())
            .collect();
        v.sort();
        v
    };
    assert_eq!(names(&dir), ["notes.txt"]);

    // With --force it writes beside the other file and leaves it alone.
    let o = swabplan(&["run", "scenes/clinic.yaml", "--out", p, "--force"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(dir.join("notes.txt")).expect("kept"), "keep me");
    assert_eq!(names(&dir).len(), 7, "{:?}", names(&dir));

    // A directory holding only run's files is run's: replaced without --force, same bytes.
    let own = temp_dir("cli-output-own");
    for f in ["schedule.csv", "schedule.svg", "report.json"] {
        std::fs::write(own.join(f), "old").expect("file");
    }
    let q = own.to_str().expect("utf-8");
    let o = swabplan(&["run", "scenes/clinic.yaml", "--out", q]);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in ["schedule.csv", "schedule.svg", "report.json", "procedure.mcap", "contacts.csv"] {
        assert_eq!(std::fs::read(own.join(f)).expect("written"), std::fs::read(dir.join(f)).expect("written"), "{f}");
    }
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&own);
}

#[test]
fn run_into_a_directory_that_takes_no_file_fails_before_planning() {
    // Root may write into a directory without write permission, so the test uses one no one
    // can create a file in: /proc/self (Linux).
    let o = swabplan(&["run", "scenes/clinic.yaml", "--out", "/proc/self", "--force"]);
    refused_before_planning(&o, 1, "/proc/self", "cannot write there");
    let o = swabplan(&["run", "scenes/clinic.yaml", "--out", "/proc/self/swabplan-out"]);
    refused_before_planning(&o, 1, "/proc/self/swabplan-out", "cannot create the directory");
}

#[test]
fn every_command_creates_the_missing_directories_of_its_output() {
    let dir = temp_dir("cli-output-parents");
    // workspace --plot and --points (as before).
    let plot = dir.join("w/plot.svg");
    let points = dir.join("w/p/points.csv");
    let o = swabplan(&[
        "workspace",
        "--robot",
        "scenes/robots/cruciform.yaml",
        "--plot",
        plot.to_str().expect("utf-8"),
        "--points",
        points.to_str().expect("utf-8"),
        "--per-axis",
        "3",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(plot.is_file() && points.is_file());
    // plan --out (failed with "No such file or directory" after planning before).
    let csv = dir.join("plans/a/b/plan.csv");
    let o = swabplan(&[
        "plan",
        "scenes/clinic.yaml",
        "--from-start",
        "--to",
        "10,0,0,0",
        "--deg",
        "--out",
        csv.to_str().expect("utf-8"),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(std::fs::read_to_string(&csv).expect("written").starts_with("t,"));
    // An output file that is a directory: one line, before any work.
    let o = swabplan(&["plan", "scenes/clinic.yaml", "--from-start", "--to", "10,0,0,0", "--deg", "--out", "."]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert_eq!(stderr(&o).trim_end(), "swabplan: --out .: is a directory, not a file");
    let o = swabplan(&["abort", "scenes/clinic.yaml", "no-such.csv", "--at", "1", "--out", "."]);
    assert_eq!(stderr(&o).trim_end(), "swabplan: --out .: is a directory, not a file");
    let _ = std::fs::remove_dir_all(&dir);
}
