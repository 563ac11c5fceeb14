//! contacts.csv: a header, then one line per contact tick, `t,stroke,region,press_mm,force_n,
//! abort_force_n` (s, 0-based block index, region name, mm, N, N). Numbers print as the shortest
//! decimal that reads back as the same double (times as their tick's decimal, like the
//! schedule's), `\n` line ends and a final newline, so the file is deterministic. The reader is
//! strict: exactly that header, six cells a line, finite numbers, a known region; every error
//! names the file, the 1-based line and column and what was expected there.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use planner::scene::task::Region;

use super::{ContactRow, ContactsError};

/// The header line's columns.
pub const CONTACTS_HEADER: [&str; 6] = ["t", "stroke", "region", "press_mm", "force_n", "abort_force_n"];

/// The CSV text of `rows`.
pub fn to_csv(rows: &[ContactRow]) -> String {
    let mut out = CONTACTS_HEADER.join(",");
    out.push('\n');
    for r in rows {
        // Writing into a String cannot fail.
        let _ =
            writeln!(out, "{},{},{},{},{},{}", r.t, r.stroke, r.region.name(), r.press_mm, r.force_n, r.abort_force_n);
    }
    out
}

/// A contacts file as read: its rows and where each is.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactsFile {
    pub path: PathBuf,
    pub rows: Vec<ContactRow>,
    /// The 1-based line of each row.
    pub lines: Vec<usize>,
}

impl ContactsFile {
    /// Reads and checks a contacts file.
    pub fn read(path: &Path) -> Result<Self, ContactsError> {
        let text =
            std::fs::read_to_string(path).map_err(|source| ContactsError::Io { path: path.to_path_buf(), source })?;
        Self::parse(&text, path)
    }

    /// Parses contacts-file text; `path` names the file in errors.
    pub fn parse(text: &str, path: &Path) -> Result<Self, ContactsError> {
        let bad = |line: usize, column: usize, what: String| ContactsError::Parse {
            path: path.to_path_buf(),
            line,
            column,
            what,
        };
        let mut lines = text.split('\n').map(|l| l.strip_suffix('\r').unwrap_or(l)).enumerate();
        let header = lines.next().map(|(_, l)| l).unwrap_or("");
        if header != CONTACTS_HEADER.join(",") {
            return Err(bad(1, 1, format!("expected the header `{}`", CONTACTS_HEADER.join(","))));
        }
        let mut rows = Vec::new();
        let mut at = Vec::new();
        for (i, line) in lines {
            let n = i + 1;
            if line.is_empty() {
                // Only the final newline may leave an empty last "line".
                if text.split('\n').count() == n {
                    break;
                }
                return Err(bad(n, 1, "expected a row, got an empty line".into()));
            }
            let mut cells = Vec::with_capacity(6);
            let mut column = 1;
            for cell in line.split(',') {
                cells.push((column, cell));
                column += cell.chars().count() + 1;
            }
            if cells.len() != CONTACTS_HEADER.len() {
                return Err(bad(n, 1, format!("expected {} cells, got {}", CONTACTS_HEADER.len(), cells.len())));
            }
            let num = |k: usize| -> Result<f64, ContactsError> {
                let (c, s) = cells[k];
                match s.parse::<f64>() {
                    Ok(x) if x.is_finite() => Ok(x),
                    _ => Err(bad(n, c, format!("{}: expected a finite number, got `{s}`", CONTACTS_HEADER[k]))),
                }
            };
            let t = num(0)?;
            if t < 0.0 {
                return Err(bad(n, cells[0].0, format!("t: expected a time ≥ 0, got {t}")));
            }
            let stroke = cells[1].1.parse::<usize>().map_err(|_| {
                bad(n, cells[1].0, format!("stroke: expected a whole number ≥ 0, got `{}`", cells[1].1))
            })?;
            let region = Region::parse(cells[2].1).ok_or_else(|| {
                bad(
                    n,
                    cells[2].0,
                    format!(
                        "region: unknown region `{}`; expected {}",
                        cells[2].1,
                        Region::ALL.map(Region::name).join(", ")
                    ),
                )
            })?;
            let (press_mm, force_n, abort_force_n) = (num(3)?, num(4)?, num(5)?);
            if let Some(&ContactRow { t: before, .. }) = rows.last() {
                if t <= before {
                    return Err(bad(n, cells[0].0, format!("t: expected a time after the row before's {before} s")));
                }
            }
            rows.push(ContactRow { t, stroke, region, press_mm, force_n, abort_force_n });
            at.push(n);
        }
        Ok(Self { path: path.to_path_buf(), rows, lines: at })
    }
}
