//! schedule.svg: the procedure over time in stacked panels sharing one time axis: cable
//! lengths, bending angles, the stage (with its travel) and the smallest clearance (with the
//! margin and the mouth zone shaded), each with ticks, a grid and its legend on the right;
//! the events as black vertical lines labelled in a band above (placed so that no label meets
//! another or a line), the steps as dashed grey lines and named blocks in a strip below, where
//! no event line reaches; a title with the scene and the seed.
//! Hand-written SVG text, like the workspace plot (`src/commands/workspace/plot.rs`), so no
//! plotting dependency. Every text has its own font size in a monospace font, so its box is
//! known from its length (the test checks the boxes from the SVG alone).
//!
//! - [`axes`]: value-to-pixel maps and nice ticks (shared with `workspace --plot`);
//! - [`labels`]: the greedy placement of the line labels;
//! - `panels`: drawing one panel and its legend;
//! - `palette`: the colour-blind-safe colours.

pub mod axes;
pub mod labels;
mod palette;
mod panels;

use std::fmt::Write as _;

use axes::{padded_range, tick_label, Axis};
use labels::{Band, Side, ROW};
use panels::{Guide, Panel, Series, Shade};

use crate::schedule::Schedule;
use crate::sequencer::Event;
use crate::validate::Profile;

const WIDTH: f64 = 1000.0;
const LEFT: f64 = 64.0;
/// The legend column.
const RIGHT: f64 = 150.0;
/// Space above the label band, for the title.
const TITLE_SPACE: f64 = 34.0;
/// Between two panels: room for the tick labels at their edges.
const GAP: f64 = 18.0;
/// Below the last panel: the time ticks and the axis name.
const BOTTOM_SPACE: f64 = 44.0;
/// At most this many points per polyline: one per pixel column is all the page shows.
const MAX_POINTS: usize = 1000;
/// Font sizes (px).
const HEADING_FS: f64 = 14.0;
const TITLE_FS: f64 = 11.0;
const LEGEND_FS: f64 = 11.0;
const LABEL_FS: f64 = 11.0;
const TICK_FS: f64 = 10.0;
/// Pixels between two time ticks, at least.
const TIME_TICK_GAP: f64 = 70.0;
/// The clearance panel shows at most this many margins (and at least 10 mm): what is farther
/// is far, and a linear axis to the largest clearance would squeeze the margin to a pixel.
const CLEARANCE_MARGINS: f64 = 8.0;

/// What the plot shows.
pub struct PlotInput<'a> {
    /// The scene file as the user named it (the title shows it and its stem).
    pub scene: &'a str,
    pub seed: u64,
    pub schedule: &'a Schedule,
    /// (start s, end s, step name), in order.
    pub steps: &'a [(f64, f64, String)],
    pub events: &'a [Event],
    /// The stage's travel `[min, max]` (mm), when the scene has a stage.
    pub stage_travel: Option<[f64; 2]>,
    /// The clearance and mouth zone (`validate::profile_with_plan`); without it, no clearance
    /// panel.
    pub profile: Option<&'a Profile>,
}

/// Where the panels' shared parts are.
pub(crate) struct Layout {
    left: f64,
    plot_width: f64,
    time: Axis,
    time_ticks: Vec<f64>,
}

/// The SVG document.
pub fn render_schedule_svg(input: &PlotInput) -> String {
    let schedule = input.schedule;
    let duration = schedule.duration().max(1e-9);
    let plot_width = WIDTH - LEFT - RIGHT;
    let time = Axis::new(0.0, duration, LEFT, LEFT + plot_width);
    let (time_ticks, time_step) = time.ticks(TIME_TICK_GAP);
    let layout = Layout { left: LEFT, plot_width, time, time_ticks };

    // The event labels first: the band's height decides where the panels start.
    let mut band = Band::new(LABEL_FS, LEFT, WIDTH - 4.0);
    let both = [Side::Right, Side::Left];
    let events: Vec<_> = input
        .events
        .iter()
        .map(|e| {
            let name = e.kind.name();
            band.place(time.px(e.t), name, &format!("{name} ({:.2} s)", e.t), &both)
        })
        .collect();
    let band_bottom = TITLE_SPACE + band.rows().max(1) as f64 * ROW + 2.0;

    let panels = panels(input);
    let mut tops = Vec::new();
    let mut top = band_bottom;
    for p in &panels {
        tops.push(top);
        top += p.height + GAP;
    }
    let bottom = top - GAP;
    // The steps' strip under the panels, where no event line reaches: each step a block over
    // its interval with its name inside, or, when the name is wider, in a row below.
    let mut strip = Band::new(LABEL_FS, LEFT, WIDTH - 4.0);
    let step_names: Vec<_> = input
        .steps
        .iter()
        .map(|(t0, t1, name)| {
            let (a, b) = (time.px(*t0), time.px(*t1));
            let w = strip.width(name);
            if w + 6.0 <= b - a {
                strip.place_at(0.5 * (a + b) - 0.5 * w, name, 0)
            } else {
                strip.place_at(a + 3.0, name, 1)
            }
        })
        .collect();
    let strip_top = bottom + 4.0;
    let strip_bottom = strip_top + strip.rows().max(1) as f64 * ROW;
    let height = (strip_bottom + BOTTOM_SPACE).ceil();

    let mut svg = String::new();
    // `write!` into a String cannot fail; the results are ignored on purpose throughout.
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{height}" viewBox="0 0 {WIDTH} {height}" font-family="DejaVu Sans Mono, monospace">"#
    );
    let _ = writeln!(svg, r#"<rect width="{WIDTH}" height="{height}" fill="white"/>"#);
    let _ = writeln!(
        svg,
        r#"<text x="{LEFT}" y="22" font-size="{HEADING_FS}" font-weight="bold" fill="{}">{}</text>"#,
        palette::TEXT,
        escape(&title(input))
    );
    for (p, top) in panels.iter().zip(&tops) {
        p.draw(&mut svg, &layout, *top);
    }
    // The step lines through the panels, the blocks and names in the strip.
    let mut step_lines = String::new();
    for (i, ((t0, t1, _), s)) in input.steps.iter().zip(&step_names).enumerate() {
        let (a, b) = (time.px(*t0), time.px(*t1));
        let _ = write!(step_lines, "M{a:.1},{band_bottom:.1}V{bottom:.1}");
        let fill = if i % 2 == 0 { palette::STRIP[0] } else { palette::STRIP[1] };
        let _ = writeln!(
            svg,
            r#"<rect class="step-block" x="{a:.1}" y="{strip_top:.1}" width="{:.1}" height="{ROW}" fill="{fill}"/>"#,
            (b - a).max(1.0)
        );
        if s.row > 0 {
            // A name below its block: a tick from the block's start down to it.
            let _ = writeln!(
                svg,
                r#"<path d="M{a:.1},{:.1}V{:.1}" stroke="{}" stroke-width="1" fill="none"/>"#,
                strip_top + ROW,
                strip_top + (s.row + 1) as f64 * ROW - 2.0,
                palette::STEP
            );
        }
        let _ = writeln!(
            svg,
            r#"<text x="{:.1}" y="{:.1}" font-size="{LABEL_FS}" fill="{}">{}</text>"#,
            s.text_x,
            strip_top + (s.row + 1) as f64 * ROW - 3.5,
            palette::STEP_TEXT,
            escape(&s.text)
        );
    }
    let _ = writeln!(
        svg,
        r#"<path class="step" d="{step_lines}" stroke="{}" stroke-width="1" stroke-dasharray="4 3" fill="none"/>"#,
        palette::STEP
    );
    // The event lines over everything, each from its label's row down to the last panel.
    let line_top = |row: usize, leader: bool| if leader { band_bottom - (row + 1) as f64 * ROW } else { band_bottom };
    let label_y = |row: usize| band_bottom - row as f64 * ROW - 3.5;
    let anchor = |side: Side| match side {
        Side::Right => "start",
        Side::Left => "end",
    };
    for s in &events {
        let _ = writeln!(
            svg,
            r#"<path class="event" d="M{:.1},{:.1}V{bottom:.1}" stroke="{}" stroke-width="1.2" fill="none"/>"#,
            s.x,
            line_top(s.row, s.leader),
            palette::EVENT
        );
        let _ = writeln!(
            svg,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="{}" font-size="{LABEL_FS}" font-weight="bold" fill="{}">{}</text>"#,
            s.text_x,
            label_y(s.row),
            anchor(s.side),
            palette::EVENT,
            escape(&s.text)
        );
    }
    for t in &layout.time_ticks {
        let _ = writeln!(
            svg,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle" font-size="{TICK_FS}" fill="{}">{}</text>"#,
            time.px(*t),
            strip_bottom + 14.0,
            palette::TEXT,
            tick_label(*t, time_step)
        );
    }
    let _ = writeln!(
        svg,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle" font-size="{TITLE_FS}" fill="{}">time (s)</text>"#,
        LEFT + plot_width / 2.0,
        strip_bottom + 32.0,
        palette::TEXT
    );
    svg.push_str("</svg>\n");
    svg
}

fn title(input: &PlotInput) -> String {
    let stem = std::path::Path::new(input.scene).file_stem().map_or_else(String::new, |s| s.to_string_lossy().into());
    format!(
        "{stem}: {}, seed {} ({:.2} s, {} rows)",
        input.scene,
        input.seed,
        input.schedule.duration(),
        input.schedule.rows.len()
    )
}

fn panels(input: &PlotInput) -> Vec<Panel> {
    let schedule = input.schedule;
    let stride = schedule.rows.len().div_ceil(MAX_POINTS).max(1);
    // Every stride-th row and the last one.
    let sample = |value: &dyn Fn(&crate::schedule::ScheduleRow) -> Option<f64>| -> Vec<(f64, f64)> {
        let last = schedule.rows.len().saturating_sub(1);
        let rows = schedule.rows.iter().enumerate().filter(|(i, _)| i % stride == 0 || *i == last);
        rows.filter_map(|(_, r)| Some((r.t, value(r)?))).collect()
    };
    let range_of = |series: &[Series], extra: &[f64]| {
        let values = series.iter().flat_map(|s| s.points.iter().map(|p| p.1)).chain(extra.iter().copied());
        padded_range(values, 0.05, 1.0)
    };
    let mut out = Vec::new();

    let cables: Vec<Series> = schedule
        .cable_names
        .iter()
        .enumerate()
        .map(|(c, name)| Series {
            name: name.clone(),
            colour: palette::CABLES[c % palette::CABLES.len()],
            dash: (c % 2 == 1).then_some(palette::DASH),
            points: sample(&|r| r.cables.get(c).copied()),
        })
        .collect();
    out.push(Panel {
        id: "cables",
        title: "cable length (mm)".into(),
        height: 210.0,
        range: range_of(&cables, &[]),
        series: cables,
        guides: Vec::new(),
        shade: None,
        notes: Vec::new(),
    });

    let angles: Vec<Series> = (0..schedule.dof())
        .map(|i| Series {
            name: format!("alpha{}", i + 1),
            colour: palette::SERIES[i % palette::SERIES.len()],
            // Sections 2 and 4 rest at 0 together for most of the procedure.
            dash: (i % 2 == 1).then_some(palette::DASH),
            points: sample(&|r| r.angles.get(i).map(|a| a.to_degrees())),
        })
        .collect();
    out.push(Panel {
        id: "angles",
        title: "bending angle (deg)".into(),
        height: 150.0,
        range: range_of(&angles, &[]),
        series: angles,
        guides: Vec::new(),
        shade: None,
        notes: Vec::new(),
    });

    if schedule.has_stage {
        let stage =
            vec![Series { name: "stage".into(), colour: palette::SERIES[0], dash: None, points: sample(&|r| r.stage) }];
        let travel = input.stage_travel;
        let guides: Vec<Guide> = travel
            .map(|[a, b]| {
                let name = format!("travel {}-{}", tick_label(a, 1.0), tick_label(b, 1.0));
                vec![Guide { name: name.clone(), value: a }, Guide { name, value: b }]
            })
            .unwrap_or_default();
        let limits: Vec<f64> = guides.iter().map(|g| g.value).collect();
        out.push(Panel {
            id: "stage",
            title: "stage (mm)".into(),
            height: 120.0,
            range: range_of(&stage, &limits),
            series: stage,
            guides,
            shade: None,
            notes: Vec::new(),
        });
    }

    if let Some(profile) = input.profile {
        out.push(clearance_panel(profile));
    }
    for p in &mut out {
        p.height = p.height.max(p.legend_height());
    }
    out
}

/// The smallest clearance per motion, decimated to the smallest of each bucket (a dip is never
/// thinned away), the margin, the mouth zone shaded.
fn clearance_panel(profile: &Profile) -> Panel {
    let motions = &profile.clearance;
    let bucket = motions.len().div_ceil(MAX_POINTS).max(1);
    let points: Vec<(f64, f64)> = motions
        .chunks(bucket)
        .filter_map(|c| c.iter().min_by(|a, b| a.mm.total_cmp(&b.mm)))
        .map(|m| (0.5 * (m.t0 + m.t1), m.mm))
        .collect();
    let lowest = motions.iter().min_by(|a, b| a.mm.total_cmp(&b.mm));
    let finite_max = motions.iter().map(|m| m.mm).filter(|v| v.is_finite()).fold(f64::NEG_INFINITY, f64::max);
    let cap = (CLEARANCE_MARGINS * profile.margin).max(10.0);
    let shown_max = if finite_max.is_finite() { finite_max.min(cap) } else { cap };
    let lo = lowest.map_or(0.0, |m| m.mm.min(0.0));
    let hi = shown_max.max(profile.margin) * 1.05;
    let mut notes = Vec::new();
    if let Some(m) = lowest {
        notes.push(format!("min {:.2} at {:.2} s", m.mm, 0.5 * (m.t0 + m.t1)));
    }
    if finite_max > cap || motions.iter().any(|m| m.mm.is_infinite()) {
        notes.push(format!("cut at {} mm", tick_label(cap, 1.0)));
    }
    Panel {
        id: "clearance",
        title: "clearance (mm)".into(),
        height: 130.0,
        range: (lo, hi),
        series: vec![Series { name: "smallest".into(), colour: palette::SERIES[0], dash: None, points }],
        guides: vec![Guide { name: format!("margin {}", tick_label(profile.margin, 0.1)), value: profile.margin }],
        shade: Some(Shade { name: "mouth zone".into(), intervals: profile.mouth_zone.clone() }),
        notes,
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}
