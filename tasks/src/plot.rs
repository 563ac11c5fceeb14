//! schedule.svg: cable lengths (top panel) and bending angles (bottom panel) over time, the
//! step boundaries as dashed lines with the step names, events as red lines. Hand-written SVG
//! text, like the workspace plot (`src/commands/workspace/plot.rs`), so no plotting dependency.

use std::fmt::Write as _;

use crate::schedule::Schedule;
use crate::sequencer::Event;

const WIDTH: f64 = 900.0;
const PANEL: f64 = 220.0;
const LEFT: f64 = 64.0;
const RIGHT: f64 = 120.0;
const TOP: f64 = 40.0;
const GAP: f64 = 50.0;
/// At most this many points per polyline: one per pixel column is all the page shows.
const MAX_POINTS: usize = 1000;
const COLOURS: [&str; 8] = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"];

/// The SVG document. `steps` are (start time, step name) in order.
pub fn render_schedule_svg(schedule: &Schedule, steps: &[(f64, String)], events: &[Event]) -> String {
    let height = TOP + 2.0 * PANEL + GAP + 40.0;
    let mut svg = String::new();
    // `write!` into a String cannot fail; the results are ignored on purpose throughout.
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{height}" viewBox="0 0 {WIDTH} {height}" font-family="sans-serif" font-size="11">"#
    );
    let _ = writeln!(svg, r#"<rect width="{WIDTH}" height="{height}" fill="white"/>"#);
    let duration = schedule.duration().max(1e-9);
    let plot_w = WIDTH - LEFT - RIGHT;
    let x = |t: f64| LEFT + t / duration * plot_w;
    let stride = schedule.rows.len().div_ceil(MAX_POINTS).max(1);
    let series_cables: Vec<(String, Vec<(f64, f64)>)> = schedule
        .cable_names
        .iter()
        .enumerate()
        .map(|(c, n)| {
            (n.clone(), schedule.rows.iter().step_by(stride).filter_map(|r| Some((r.t, *r.cables.get(c)?))).collect())
        })
        .collect();
    let series_angles: Vec<(String, Vec<(f64, f64)>)> = (0..schedule.dof())
        .map(|i| {
            let pts = schedule.rows.iter().step_by(stride).filter_map(|r| Some((r.t, r.angles.get(i)?.to_degrees())));
            (format!("alpha{}", i + 1), pts.collect())
        })
        .collect();
    panel(&mut svg, TOP, "cable length (mm)", &series_cables, &x);
    panel(&mut svg, TOP + PANEL + GAP, "bending angle (deg)", &series_angles, &x);
    let bottom = TOP + 2.0 * PANEL + GAP;
    for (t, name) in steps {
        let px = x(*t);
        let _ = writeln!(
            svg,
            r##"<line x1="{px:.1}" y1="{TOP}" x2="{px:.1}" y2="{bottom}" stroke="#999" stroke-dasharray="4 3"/><text x="{:.1}" y="{:.1}" transform="rotate(-90 {:.1} {:.1})">{}</text>"##,
            px + 3.0,
            TOP + 4.0,
            px + 3.0,
            TOP + 4.0,
            escape(name)
        );
    }
    for e in events {
        let px = x(e.t);
        let _ = writeln!(
            svg,
            r##"<line x1="{px:.1}" y1="{TOP}" x2="{px:.1}" y2="{bottom}" stroke="#d00"/><text x="{px:.1}" y="{:.1}" fill="#d00" text-anchor="middle">{}</text>"##,
            TOP - 6.0,
            escape(e.kind.name())
        );
    }
    let _ = writeln!(
        svg,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">time (s), 0 to {duration:.2}</text>"#,
        LEFT + plot_w / 2.0,
        bottom + 30.0
    );
    svg.push_str("</svg>\n");
    svg
}

fn panel(svg: &mut String, top: f64, title: &str, series: &[(String, Vec<(f64, f64)>)], x: &dyn Fn(f64) -> f64) {
    let values = series.iter().flat_map(|(_, p)| p.iter().map(|(_, v)| *v)).filter(|v| v.is_finite());
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    let (lo, hi) = if lo.is_finite() && hi > lo { (lo, hi) } else { (lo.min(0.0) - 1.0, hi.max(0.0) + 1.0) };
    let y = |v: f64| top + PANEL - (v - lo) / (hi - lo) * PANEL;
    let plot_w = WIDTH - LEFT - RIGHT;
    let _ = writeln!(
        svg,
        r##"<rect x="{LEFT}" y="{top}" width="{plot_w}" height="{PANEL}" fill="none" stroke="#333"/><text x="{LEFT}" y="{:.1}">{}</text><text x="{:.1}" y="{:.1}" text-anchor="end">{hi:.1}</text><text x="{:.1}" y="{:.1}" text-anchor="end">{lo:.1}</text>"##,
        top - 4.0,
        escape(title),
        LEFT - 4.0,
        top + 10.0,
        LEFT - 4.0,
        top + PANEL
    );
    for (i, (name, pts)) in series.iter().enumerate() {
        let colour = COLOURS[i % COLOURS.len()];
        let mut d = String::new();
        for (t, v) in pts.iter().filter(|(_, v)| v.is_finite()) {
            let _ = write!(d, "{:.1},{:.1} ", x(*t), y(*v));
        }
        let _ =
            writeln!(svg, r#"<polyline fill="none" stroke="{colour}" stroke-width="1" points="{}"/>"#, d.trim_end());
        let _ = writeln!(
            svg,
            r#"<text x="{:.1}" y="{:.1}" fill="{colour}">{}</text>"#,
            WIDTH - RIGHT + 8.0,
            top + 12.0 + 13.0 * i as f64,
            escape(name)
        );
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}
