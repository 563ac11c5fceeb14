//! Greedy placement of the labels of vertical lines (steps, events) into rows of a band above
//! the panels, so that no two labels overlap and no line crosses a label.
//!
//! A label sits beside its line, on the right (text starting just after it) or, for events, on
//! the left; its line runs from the label's row down to the panels. Labels are placed one by
//! one, each in the lowest row and first side where its box meets no placed box or line and
//! its line meets no placed box. One that fits nowhere within [`MAX_ROWS`] gets a row of its
//! own above all others, without a line through the band, and its time in its text.
//! [`Band::place_at`] places a text without a line (the steps' names in their strip).
//! Boxes are estimated from the monospace font's advance, as the plot's test does.

/// Advance of one character of the monospace font, in em.
pub const CHAR_EM: f64 = 0.6;
/// Height of a text box, in em.
pub const LINE_EM: f64 = 1.2;
/// Height of one row of the band (px).
pub const ROW: f64 = 15.0;
/// Rows tried before a label gets a row of its own.
pub const MAX_ROWS: usize = 6;
/// Gap between a line and its label's text (px).
const BESIDE: f64 = 3.0;
/// Space kept around each box (px).
const PAD: f64 = 2.0;

/// Which side of its line a label's text is on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    Right,
    Left,
}

/// Where a label went. Rows count upward from the band's bottom (row 0 touches the panels).
#[derive(Debug, Clone, PartialEq)]
pub struct Placed {
    pub text: String,
    pub row: usize,
    pub side: Side,
    /// The line's x (px).
    pub x: f64,
    /// The text's anchor x: its start for [`Side::Right`], its end for [`Side::Left`].
    pub text_x: f64,
    /// Whether the line runs up through the band to the label (false for a label that fitted
    /// nowhere and got a row of its own).
    pub leader: bool,
}

/// A box in band coordinates: x in px, y in px upward from the band's bottom.
#[derive(Debug, Clone, Copy)]
struct Rect {
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
}

impl Rect {
    fn meets(&self, o: &Rect) -> bool {
        self.x0 < o.x1 && o.x0 < self.x1 && self.y0 < o.y1 && o.y0 < self.y1
    }
}

/// The band being filled.
pub struct Band {
    font_size: f64,
    /// Labels may not go left of this or right of `max_x` (px).
    min_x: f64,
    max_x: f64,
    boxes: Vec<Rect>,
    lines: Vec<Rect>,
    rows: usize,
}

impl Band {
    pub fn new(font_size: f64, min_x: f64, max_x: f64) -> Self {
        Self { font_size, min_x, max_x, boxes: Vec::new(), lines: Vec::new(), rows: 0 }
    }

    /// Rows used so far.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Estimated width of `text` (px).
    pub fn width(&self, text: &str) -> f64 {
        text.chars().count() as f64 * CHAR_EM * self.font_size
    }

    /// Places `text` beside the line at `x`, trying `sides` in order in each row; `fallback`
    /// is the text for a row of its own (saying where the label belongs).
    pub fn place(&mut self, x: f64, text: &str, fallback: &str, sides: &[Side]) -> Placed {
        for row in 0..MAX_ROWS {
            for &side in sides {
                let (text_box, line) = self.boxes_of(x, self.width(text), row, side);
                let free = text_box.x0 >= self.min_x
                    && text_box.x1 <= self.max_x
                    && !self.boxes.iter().chain(&self.lines).any(|b| b.meets(&text_box))
                    && !self.boxes.iter().any(|b| b.meets(&line));
                if free {
                    return self.keep(text.to_string(), x, row, side, text_box, Some(line));
                }
            }
        }
        // A row of its own, above every other: nothing there to meet (no line reaches above
        // the highest label). The line stops at the panels, so the text says where it belongs.
        let text = fallback.to_string();
        let row = self.rows;
        let (mut text_box, _) = self.boxes_of(x, self.width(&text), row, Side::Right);
        // Shifted left as far as needed to stay inside the band.
        let shift = (text_box.x1 - self.max_x).max(0.0).min(text_box.x0 - self.min_x).max(0.0);
        text_box.x0 -= shift;
        text_box.x1 -= shift;
        self.keep(text, x, row, Side::Right, text_box, None)
    }

    /// Places `text` starting at `x0` (moved inside the band's bounds), without a line, in the
    /// lowest row from `min_row` on where its box meets no placed box or line.
    pub fn place_at(&mut self, x0: f64, text: &str, min_row: usize) -> Placed {
        let width = self.width(text);
        let x0 = x0.min(self.max_x - width - PAD).max(self.min_x + PAD);
        let mut row = min_row;
        loop {
            let y0 = row as f64 * ROW;
            let text_box = Rect { x0: x0 - PAD, x1: x0 + width + PAD, y0, y1: y0 + ROW };
            // Rows above every placed box are free: the loop ends.
            if !self.boxes.iter().chain(&self.lines).any(|b| b.meets(&text_box)) {
                return self.keep(text.to_string(), x0, row, Side::Right, text_box, None);
            }
            row += 1;
        }
    }

    fn boxes_of(&self, x: f64, width: f64, row: usize, side: Side) -> (Rect, Rect) {
        let (x0, x1) = match side {
            Side::Right => (x + BESIDE, x + BESIDE + width),
            Side::Left => (x - BESIDE - width, x - BESIDE),
        };
        let y0 = row as f64 * ROW;
        let text_box = Rect { x0: x0 - PAD, x1: x1 + PAD, y0, y1: y0 + ROW };
        let line = Rect { x0: x - 1.0, x1: x + 1.0, y0: 0.0, y1: y0 + ROW };
        (text_box, line)
    }

    fn keep(&mut self, text: String, x: f64, row: usize, side: Side, text_box: Rect, line: Option<Rect>) -> Placed {
        self.boxes.push(text_box);
        self.lines.extend(line);
        self.rows = self.rows.max(row + 1);
        let text_x = match side {
            Side::Right => text_box.x0 + PAD,
            Side::Left => text_box.x1 - PAD,
        };
        Placed { text, row, side, x, text_x, leader: line.is_some() }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_at_one_line_stack_into_rows_and_sides() {
        let mut band = Band::new(10.0, 0.0, 1000.0);
        let a = band.place(500.0, "aaaa", "", &[Side::Right, Side::Left]);
        let b = band.place(500.0, "bbbb", "", &[Side::Right, Side::Left]);
        // Same line: the left side of row 0 is free (the line is between the two texts).
        assert_eq!((a.row, a.side, b.row, b.side), (0, Side::Right, 0, Side::Left));
        assert_eq!(a.text_x, 503.0);
        assert_eq!(b.text_x, 497.0);
        // A third at x = 510 cannot go in row 0 (it would cover "aaaa", 503..527), nor in row 1
        // or above: its line would cross "aaaa" in row 0.
        // Nor in any row above: a row of its own (row 1, the first unused), its fallback text.
        let c = band.place(510.0, "cccc", "cccc at 510", &[Side::Right]);
        assert_eq!((c.row, c.text.as_str(), c.leader), (1, "cccc at 510", false));
        assert_eq!(band.rows(), 2);
    }

    #[test]
    fn free_texts_take_the_lowest_free_row() {
        let mut band = Band::new(10.0, 0.0, 100.0);
        // "abc" is 18 px wide, its box padded by 2 px.
        assert_eq!(band.place_at(10.0, "abc", 0).row, 0); // 8..30
        assert_eq!(band.place_at(25.0, "abc", 0).row, 1); // 23..45 meets it
        assert_eq!(band.place_at(33.0, "abc", 0).row, 0); // 31..53 does not
        let end = band.place_at(95.0, "abc", 0); // moved left to end inside the band
        assert_eq!((end.row, end.text_x), (0, 80.0));
        assert_eq!(band.place_at(0.0, "abc", 2).row, 2);
    }

    #[test]
    fn an_event_takes_the_left_side_or_a_higher_row_whose_line_is_clear() {
        // "step" at 100 covers 103..127 (+pad) in row 0; an event at 90 with its text on the
        // right would cover "step": row 0 left side instead.
        let mut band = Band::new(10.0, 0.0, 1000.0);
        band.place(100.0, "step", "", &[Side::Right]);
        let e = band.place(90.0, "event", "", &[Side::Right, Side::Left]);
        assert_eq!((e.row, e.side), (0, Side::Left));
        // At 20 there is no room on the left (min_x 0): on the right it would cover "event"
        // (55..89 with its padding): row 1, its line at 20 crossing nothing in row 0.
        let f = band.place(20.0, "event2", "", &[Side::Right, Side::Left]);
        assert_eq!((f.row, f.side, f.leader), (1, Side::Right, true));
    }
}
