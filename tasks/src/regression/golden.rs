//! Golden files: a compact record of a run, stored next to the tests and compared line by line,
//! so that any change in a schedule is seen and only a deliberate update changes the record.
//!
//! A whole schedule.csv is about 1 MB (50 s at 100 Hz); a golden file keeps instead the row
//! count, the 64-bit FNV-1a hash of the whole CSV text (change detection, not security), the
//! per-step summary (kind, result, duration, path length, smallest clearance, 6 decimals), the
//! header, every [`ROW_STRIDE`]th row and the last row verbatim. A failed run records its kind,
//! step and reason and the steps before; an invalid scene its (located) reason.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use super::run::{Observed, SceneRun};

/// The environment variable that lets the tests rewrite the golden files (`1`).
pub const UPDATE_ENV: &str = "SWABPLAN_UPDATE_GOLDEN";

/// Every how many CSV rows one is kept verbatim.
pub const ROW_STRIDE: usize = 50;

/// Whether [`UPDATE_ENV`] asks for an update (its value is exactly `1`).
pub fn update_requested() -> bool {
    std::env::var(UPDATE_ENV).is_ok_and(|v| v == "1")
}

/// 64-bit FNV-1a (offset basis 0xcbf29ce484222325, prime 0x100000001b3). For change detection
/// only: it is not a cryptographic hash.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// The golden file of `run` in `dir`: `<scene>.golden`.
pub fn golden_path(dir: &Path, run: &SceneRun) -> PathBuf {
    dir.join(format!("{}.golden", run.name))
}

/// The golden text of a run. Everything in it is deterministic (no wall times).
pub fn golden_text(run: &SceneRun) -> String {
    let mut out = String::new();
    // Writing into a String cannot fail.
    let _ = writeln!(out, "# swabplan regression record of {}.yaml (seed {}).", run.name, run.expectation.seed);
    let _ = writeln!(out, "# Recorded output, for change detection; compared by tests/regression.rs. Rewrite it");
    let _ = writeln!(out, "# deliberately: {UPDATE_ENV}=1 cargo test --test regression");
    let _ = writeln!(out, "outcome: {}", run.observed.label());
    match &run.observed {
        Observed::Success => {}
        Observed::Failure { kind, index, step, reason } => {
            let _ = writeln!(out, "failure: {kind}");
            let _ = writeln!(out, "step: {index} {step}");
            let _ = writeln!(out, "reason: {}", one_line(reason));
        }
        Observed::InvalidScene { reason } => {
            let _ = writeln!(out, "reason: {}", one_line(reason));
        }
    }
    for r in &run.steps {
        let _ = write!(out, "step {} {} {}", r.index, r.step, r.result);
        if r.result == "ok" {
            let clearance = r.min_clearance.map_or_else(|| "-".to_string(), |c| format!("{c:.6}"));
            let _ = write!(
                out,
                ": duration_s {:.6}, path_length {:.6}, min_clearance {clearance}",
                r.duration_s, r.path_length
            );
        }
        out.push('\n');
    }
    if !run.steps.is_empty() {
        let m = &run.measured;
        let clearance = m.min_clearance.map_or_else(|| "-".to_string(), |c| format!("{c:.6}"));
        let _ = writeln!(
            out,
            "total: duration_s {:.6}, path_length {:.6}, min_clearance {clearance}",
            m.duration_s, m.path_length
        );
    }
    if let Some(csv) = &run.csv {
        let mut lines = csv.lines();
        let header = lines.next().unwrap_or_default();
        let rows: Vec<&str> = lines.collect();
        let _ = writeln!(out, "csv rows: {}", rows.len());
        let _ = writeln!(out, "csv bytes: {}", csv.len());
        let _ = writeln!(out, "csv fnv1a64: {:016x}", fnv1a64(csv.as_bytes()));
        let _ = writeln!(out, "csv header: {header}");
        let last = rows.len().saturating_sub(1);
        for (i, row) in rows.iter().enumerate() {
            if i % ROW_STRIDE == 0 || i == last {
                let _ = writeln!(out, "csv row {i}: {row}");
            }
        }
    }
    out
}

fn one_line(s: &str) -> String {
    s.replace('\n', " ")
}

/// Compares a stored golden text with a fresh one; on a difference, says where: the first line
/// that differs (1-based), with both versions.
pub fn compare_golden(stored: &str, fresh: &str) -> Result<(), String> {
    if stored == fresh {
        return Ok(());
    }
    let (a, b): (Vec<&str>, Vec<&str>) = (stored.lines().collect(), fresh.lines().collect());
    for i in 0..a.len().max(b.len()) {
        match (a.get(i), b.get(i)) {
            (Some(x), Some(y)) if x == y => continue,
            (x, y) => {
                let show = |l: Option<&&str>| l.map_or_else(|| "(no line)".to_string(), |l| format!("`{l}`"));
                return Err(format!("line {}: stored {}, now {}", i + 1, show(x), show(y)));
            }
        }
    }
    // Same lines, other line ends or final newline.
    Err("the texts differ only in their line ends".into())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a64_matches_the_published_test_vectors() {
        // From the FNV reference test suite (Fowler, Noll, Vo; fnv_test.c, FNV-1a 64-bit).
        assert_eq!(fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a64(b"foobar"), 0x8594_4171_f739_67e8);
    }

    #[test]
    fn compare_names_the_first_differing_line() {
        assert_eq!(compare_golden("a\nb\nc\n", "a\nb\nc\n"), Ok(()));
        assert_eq!(compare_golden("a\nb\nc\n", "a\nB\nc\n"), Err("line 2: stored `b`, now `B`".into()));
        assert_eq!(compare_golden("a\nb\n", "a\nb\nc\n"), Err("line 3: stored (no line), now `c`".into()));
        assert_eq!(compare_golden("a\nb\nc\n", "a\n"), Err("line 2: stored `b`, now (no line)".into()));
        assert!(compare_golden("a\nb\n", "a\r\nb\n").is_err());
    }
}
