//! One panel of the plot: a framed area sharing the time axis, with its grid, y ticks, series,
//! horizontal reference lines, shaded time intervals, and its legend (title first) in the
//! column on the right.

use std::fmt::Write as _;

use super::axes::{tick_label, Axis};
use super::{escape, palette, Layout, LEGEND_FS, TICK_FS, TITLE_FS};

/// A line over time.
pub struct Series {
    pub name: String,
    pub colour: &'static str,
    pub dash: Option<&'static str>,
    /// (time s, value), decimated already.
    pub points: Vec<(f64, f64)>,
}

/// A horizontal reference line (the margin, a travel limit).
pub struct Guide {
    pub name: String,
    pub value: f64,
}

/// Time intervals shaded across the panel, with their legend name.
pub struct Shade {
    pub name: String,
    pub intervals: Vec<(f64, f64)>,
}

pub struct Panel {
    /// The group's id (`panel-<id>`).
    pub id: &'static str,
    /// The legend's title: what is plotted and its unit.
    pub title: String,
    pub height: f64,
    /// The value range shown; values beyond it are drawn at its edge.
    pub range: (f64, f64),
    pub series: Vec<Series>,
    /// Drawn in [`palette::LIMIT`], dashed; the legend names the first.
    pub guides: Vec<Guide>,
    pub shade: Option<Shade>,
    /// Lines of text under the legend.
    pub notes: Vec<String>,
}

/// Pixels between two y tick labels, at least.
const TICK_GAP: f64 = 24.0;
/// Pixels between two legend entries.
const LEGEND_ROW: f64 = 14.0;

impl Panel {
    /// Draws the panel with its top edge at `top`.
    pub fn draw(&self, svg: &mut String, layout: &Layout, top: f64) {
        let (left, right, bottom) = (layout.left, layout.left + layout.plot_width, top + self.height);
        let y = Axis::new(self.range.0, self.range.1, bottom, top);
        let x = &layout.time;
        let _ = writeln!(svg, r#"<g id="panel-{}">"#, self.id);
        let _ = writeln!(
            svg,
            r#"<clipPath id="clip-{}"><rect x="{left:.1}" y="{top:.1}" width="{:.1}" height="{:.1}"/></clipPath>"#,
            self.id, layout.plot_width, self.height
        );
        // Grid: the time ticks and this panel's value ticks.
        let (y_ticks, y_step) = y.ticks(TICK_GAP);
        let mut grid = String::new();
        for t in &layout.time_ticks {
            let _ = write!(grid, "M{:.1},{top:.1}V{bottom:.1}", x.px(*t));
        }
        for v in &y_ticks {
            let _ = write!(grid, "M{left:.1},{:.1}H{right:.1}", y.px(*v));
        }
        let _ = writeln!(svg, r#"<path d="{grid}" stroke="{}" stroke-width="1" fill="none"/>"#, palette::GRID);
        if let Some(shade) = &self.shade {
            for (t0, t1) in &shade.intervals {
                let (a, b) = (x.px(*t0), x.px(*t1).max(x.px(*t0) + 1.0));
                let _ = writeln!(
                    svg,
                    r#"<rect class="shade" x="{a:.1}" y="{top:.1}" width="{:.1}" height="{:.1}" fill="{}" fill-opacity="0.45"/>"#,
                    b - a,
                    self.height,
                    palette::ZONE
                );
            }
        }
        for v in &y_ticks {
            let _ = writeln!(
                svg,
                r#"<text x="{:.1}" y="{:.1}" text-anchor="end" font-size="{TICK_FS}" fill="{}">{}</text>"#,
                left - 5.0,
                y.px(*v) + 3.5,
                palette::TEXT,
                tick_label(*v, y_step)
            );
        }
        let _ = writeln!(svg, r#"<g clip-path="url(#clip-{})">"#, self.id);
        for g in &self.guides {
            let py = y.px(g.value);
            let _ = writeln!(
                svg,
                r#"<path class="guide" d="M{left:.1},{py:.1}H{right:.1}" stroke="{}" stroke-width="1.2" stroke-dasharray="3 3" fill="none"/>"#,
                palette::LIMIT
            );
        }
        for s in &self.series {
            let mut d = String::new();
            for (t, v) in s.points.iter().filter(|(_, v)| !v.is_nan()) {
                let _ = write!(d, "{:.1},{:.1} ", x.px(*t), y.px_clamped(*v));
            }
            let dash = s.dash.map(|d| format!(r#" stroke-dasharray="{d}""#)).unwrap_or_default();
            let _ = writeln!(
                svg,
                r#"<polyline class="series" data-name="{}" fill="none" stroke="{}" stroke-width="1.5"{dash} points="{}"/>"#,
                escape(&s.name),
                s.colour,
                d.trim_end()
            );
        }
        let _ = writeln!(svg, "</g>");
        let _ = writeln!(
            svg,
            r#"<rect x="{left:.1}" y="{top:.1}" width="{:.1}" height="{:.1}" fill="none" stroke="{}" stroke-width="1"/>"#,
            layout.plot_width,
            self.height,
            palette::FRAME
        );
        self.legend(svg, right + 10.0, top);
        let _ = writeln!(svg, "</g>");
    }

    /// The legend: the title, one entry per series (a line sample), the first guide, the
    /// shade, then the notes.
    fn legend(&self, svg: &mut String, lx: f64, top: f64) {
        let mut row = top + 11.0;
        let _ = writeln!(
            svg,
            r#"<text x="{lx:.1}" y="{row:.1}" font-size="{TITLE_FS}" font-weight="bold" fill="{}">{}</text>"#,
            palette::TEXT,
            escape(&self.title)
        );
        let text = |svg: &mut String, row: f64, name: &str| {
            let _ = writeln!(
                svg,
                r#"<text x="{:.1}" y="{row:.1}" font-size="{LEGEND_FS}" fill="{}">{}</text>"#,
                lx + 26.0,
                palette::TEXT,
                escape(name)
            );
        };
        let line = |svg: &mut String, row: f64, colour: &str, dash: Option<&str>, width: f64| {
            let dash = dash.map(|d| format!(r#" stroke-dasharray="{d}""#)).unwrap_or_default();
            let _ = writeln!(
                svg,
                r#"<path d="M{lx:.1},{:.1}h20" stroke="{colour}" stroke-width="{width}"{dash} fill="none"/>"#,
                row - 3.5
            );
        };
        for s in &self.series {
            row += LEGEND_ROW;
            line(svg, row, s.colour, s.dash, 2.0);
            text(svg, row, &s.name);
        }
        if let Some(g) = self.guides.first() {
            row += LEGEND_ROW;
            line(svg, row, palette::LIMIT, Some("3 3"), 1.2);
            text(svg, row, &g.name);
        }
        if let Some(shade) = &self.shade {
            row += LEGEND_ROW;
            let _ = writeln!(
                svg,
                r#"<rect x="{lx:.1}" y="{:.1}" width="20" height="9" fill="{}" fill-opacity="0.45"/>"#,
                row - 8.0,
                palette::ZONE
            );
            text(svg, row, &shade.name);
        }
        for note in &self.notes {
            row += LEGEND_ROW;
            let _ = writeln!(
                svg,
                r#"<text x="{lx:.1}" y="{row:.1}" font-size="{LEGEND_FS}" fill="{}">{}</text>"#,
                palette::TEXT,
                escape(note)
            );
        }
    }

    /// Height the legend needs (px), for the layout to keep it inside the panel.
    pub fn legend_height(&self) -> f64 {
        let entries = self.series.len() + usize::from(!self.guides.is_empty()) + usize::from(self.shade.is_some());
        11.0 + LEGEND_ROW * (entries + self.notes.len()) as f64 + 4.0
    }
}
