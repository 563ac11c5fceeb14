//! Golden files: a compact record of a run, stored next to the tests and compared line by line,
//! so that any change in a schedule is seen and only a deliberate update changes the record.
//!
//! A whole schedule.csv is about 1 MB (50 s at 100 Hz); a golden file keeps instead the row
//! count, the 64-bit FNV-1a hash of the whole CSV text (change detection, not security), the
//! per-step summary (kind, result, duration, path length, smallest clearance, 6 decimals), the
//! header, the sum of every numeric column, every [`ROW_STRIDE`]th row and the last row
//! verbatim. Numbers are compared within a tolerance far above rounding ([`compare_golden`]). A failed run records its kind,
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
                ": duration_s {:.6}, displacement_bound_mm {:.6}, min_clearance {clearance}",
                r.duration_s, r.displacement_bound_mm
            );
        }
        out.push('\n');
    }
    if !run.steps.is_empty() {
        let m = &run.measured;
        let clearance = m.min_clearance.map_or_else(|| "-".to_string(), |c| format!("{c:.6}"));
        let _ = writeln!(
            out,
            "total: duration_s {:.6}, displacement_bound_mm {:.6}, min_clearance {clearance}",
            m.duration_s, m.displacement_bound_mm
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
        let _ = writeln!(out, "csv column sums: {}", column_sums(&rows));
        let last = rows.len().saturating_sub(1);
        for (i, row) in rows.iter().enumerate() {
            if i % ROW_STRIDE == 0 || i == last {
                let _ = writeln!(out, "csv row {i}: {row}");
            }
        }
    }
    out
}

/// The sum of every numeric column over all rows (a column that is not numeric throughout,
/// the step name, shows `-`): with the tolerant comparison, this catches a change in any row,
/// not only in the rows kept verbatim.
fn column_sums(rows: &[&str]) -> String {
    let mut sums: Vec<Option<f64>> = Vec::new();
    for row in rows {
        for (k, cell) in row.split(',').enumerate() {
            if sums.len() <= k {
                sums.push(Some(0.0));
            }
            sums[k] = match (sums[k], cell.parse::<f64>()) {
                (Some(s), Ok(v)) => Some(s + v),
                _ => None,
            };
        }
    }
    sums.iter().map(|s| s.map_or_else(|| "-".to_string(), |v| format!("{v:e}"))).collect::<Vec<_>>().join(",")
}

/// Relative tolerance of a number in the tolerant comparison: a million times the rounding
/// error of one f64 operation, so a machine whose libm rounds a last bit differently passes,
/// and a change of a micrometre in any cable length (1e-3 mm in a column sum of ~5e5 mm) does
/// not.
pub const GOLDEN_RELATIVE_TOLERANCE: f64 = 1e-10;

/// Whether two numbers agree within [`GOLDEN_RELATIVE_TOLERANCE`] (of the larger, with an
/// absolute floor of the same size for values near zero).
fn close(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= GOLDEN_RELATIVE_TOLERANCE * a.abs().max(b.abs()).max(1.0)
}

/// Whether two golden lines agree: the same text, or the same text with every number within
/// the tolerance. The lines of the CSV's exact bytes (hash and byte count) are not compared this
/// way: their tolerant counterpart is the column sums.
fn lines_agree(a: &str, b: &str) -> bool {
    if a == b || (a.starts_with("csv fnv1a64:") && b.starts_with("csv fnv1a64:")) {
        return true;
    }
    if a.starts_with("csv bytes:") && b.starts_with("csv bytes:") {
        return true;
    }
    let split = |l: &str| -> Vec<String> {
        l.split([',', ' ', ':', '[', ']', '(', ')']).filter(|t| !t.is_empty()).map(str::to_string).collect()
    };
    let (ta, tb) = (split(a), split(b));
    ta.len() == tb.len()
        && ta.iter().zip(&tb).all(|(x, y)| match (x.parse::<f64>(), y.parse::<f64>()) {
            (Ok(u), Ok(v)) => close(u, v),
            _ => x == y,
        })
}

/// Where a fresh golden text differs from the stored one.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum GoldenMismatch {
    /// The first line (1-based) that differs beyond the tolerance; `None` where a text has no
    /// such line.
    #[error("line {line}: stored {}, now {}", shown(stored), shown(fresh))]
    Line { line: usize, stored: Option<String>, fresh: Option<String> },
    /// The same lines, other line ends or final newline.
    #[error("the texts differ only in their line ends")]
    LineEnds,
}

fn shown(line: &Option<String>) -> String {
    line.as_ref().map_or_else(|| "(no line)".to_string(), |l| format!("`{l}`"))
}

fn one_line(s: &str) -> String {
    s.replace('\n', " ")
}

/// Compares a stored golden text with a fresh one; on a difference, says where: the first line
/// that differs (1-based), with both versions. Numbers agree within
/// [`GOLDEN_RELATIVE_TOLERANCE`] (see `lines_agree`): the golden files are recorded on one
/// machine and checked on others, whose libm may round a last bit differently; the runs on one
/// machine are compared byte for byte by the determinism test instead.
pub fn compare_golden(stored: &str, fresh: &str) -> Result<(), GoldenMismatch> {
    if stored == fresh {
        return Ok(());
    }
    let (a, b): (Vec<&str>, Vec<&str>) = (stored.lines().collect(), fresh.lines().collect());
    let mut differ = false;
    for i in 0..a.len().max(b.len()) {
        match (a.get(i), b.get(i)) {
            (Some(x), Some(y)) if x == y => continue,
            (Some(x), Some(y)) if lines_agree(x, y) => {
                differ = true;
                continue;
            }
            (x, y) => {
                let owned = |l: Option<&&str>| l.map(|l| l.to_string());
                return Err(GoldenMismatch::Line { line: i + 1, stored: owned(x), fresh: owned(y) });
            }
        }
    }
    if differ {
        // Within the tolerance.
        return Ok(());
    }
    // Same lines, other line ends or final newline.
    Err(GoldenMismatch::LineEnds)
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
        let text = |a: &str, b: &str| compare_golden(a, b).map_err(|e| e.to_string());
        assert_eq!(compare_golden("a\nb\nc\n", "a\nb\nc\n"), Ok(()));
        assert_eq!(
            compare_golden("a\nb\nc\n", "a\nB\nc\n"),
            Err(GoldenMismatch::Line { line: 2, stored: Some("b".into()), fresh: Some("B".into()) })
        );
        assert_eq!(text("a\nb\nc\n", "a\nB\nc\n"), Err("line 2: stored `b`, now `B`".into()));
        assert_eq!(text("a\nb\n", "a\nb\nc\n"), Err("line 3: stored (no line), now `c`".into()));
        assert_eq!(text("a\nb\nc\n", "a\n"), Err("line 2: stored `b`, now (no line)".into()));
        assert_eq!(compare_golden("a\nb\n", "a\r\nb\n"), Err(GoldenMismatch::LineEnds));
    }

    #[test]
    fn numbers_agree_within_the_tolerance_and_not_beyond() {
        // A last-bit difference (another machine's libm) passes; a micrometre does not.
        let a = "csv row 50: 0.5,grasp,0.28371971839157484,123.83246683216767";
        let b = "csv row 50: 0.5,grasp,0.2837197183915749,123.83246683216769";
        assert_eq!(compare_golden(a, b), Ok(()));
        let c = "csv row 50: 0.5,grasp,0.28371971839157484,123.83346683216767";
        assert!(compare_golden(a, c).is_err());
        // Text still has to match.
        assert!(compare_golden(a, "csv row 50: 0.5,insert,0.28371971839157484,123.83246683216767").is_err());
        // A micrometre in a column sum of 5e5 mm is beyond the tolerance.
        assert!(compare_golden("csv column sums: 5e5", "csv column sums: 5.00000001e5").is_err());
    }
}
