//! Text tables whose columns line up on every row: each column as wide as its widest cell
//! (the header's included), columns joined by [`SEPARATOR`], the last column unpadded (it
//! holds free text: a failure's reason).

/// Between two columns; cells do not contain it.
pub const SEPARATOR: &str = " | ";

/// How a column's cells are padded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Align {
    Left,
    Right,
}

/// A table's columns and rows, laid out once every row is known.
pub struct Table {
    heads: Vec<(&'static str, Align)>,
    rows: Vec<Vec<String>>,
}

impl Table {
    pub fn new(heads: &[(&'static str, Align)]) -> Self {
        Self { heads: heads.to_vec(), rows: Vec::new() }
    }

    /// Adds a row of one cell per column (missing cells are empty, extra ones dropped).
    pub fn push(&mut self, mut cells: Vec<String>) {
        cells.resize(self.heads.len(), String::new());
        // A separator inside a cell would break the columns' offsets.
        for c in &mut cells {
            if c.contains(SEPARATOR.trim()) {
                *c = c.replace(SEPARATOR.trim(), "/");
            }
        }
        self.rows.push(cells);
    }

    /// The header line, then one line per row, in the order pushed.
    pub fn lines(&self) -> (String, Vec<String>) {
        let widths: Vec<usize> = (0..self.heads.len())
            .map(|i| {
                let cells = self.rows.iter().map(|r| r[i].chars().count());
                cells.chain(std::iter::once(self.heads[i].0.chars().count())).max().unwrap_or(0)
            })
            .collect();
        let line = |cells: Vec<&str>| -> String {
            let last = cells.len().saturating_sub(1);
            let padded: Vec<String> = cells
                .iter()
                .enumerate()
                .map(|(i, c)| match (i == last, self.heads[i].1) {
                    (true, _) => c.to_string(),
                    (false, Align::Left) => format!("{c:<w$}", w = widths[i]),
                    (false, Align::Right) => format!("{c:>w$}", w = widths[i]),
                })
                .collect();
            padded.join(SEPARATOR).trim_end().to_string()
        };
        let header = line(self.heads.iter().map(|h| h.0).collect());
        let rows = self.rows.iter().map(|r| line(r.iter().map(String::as_str).collect())).collect();
        (header, rows)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_are_as_wide_as_their_widest_cell() {
        let mut t = Table::new(&[("#", Align::Right), ("name", Align::Left), ("result", Align::Left)]);
        t.push(vec!["1".into(), "a_long_name".into(), "ok".into()]);
        t.push(vec!["10".into(), "b".into(), "failed: x | y".into()]);
        let (header, rows) = t.lines();
        assert_eq!(header, " # | name        | result");
        assert_eq!(rows, [" 1 | a_long_name | ok", "10 | b           | failed: x / y"]);
    }
}
