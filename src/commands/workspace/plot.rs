//! Workspace plots (SVG): the three orthographic projections (x-z, y-z, x-y) of a point cloud
//! with the reachable-bounds box drawn in each, axes in mm. Hand-written SVG text, so no plotting
//! dependency; each projection keeps 1 mm the same length on both of its axes.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Context, Result};
use kinematics::{WorkspaceBounds, WorkspacePoint};
use tasks::plot::axes::{tick_label, tick_step};

/// Side of each projection's square plot area (px).
const PLOT: f64 = 300.0;
const MARGIN_LEFT: f64 = 64.0;
const MARGIN_RIGHT: f64 = 20.0;
const MARGIN_TOP: f64 = 40.0;
const MARGIN_BOTTOM: f64 = 52.0;
const CAPTION: f64 = 28.0;
const PANEL_WIDTH: f64 = MARGIN_LEFT + PLOT + MARGIN_RIGHT;
const PANEL_HEIGHT: f64 = MARGIN_TOP + PLOT + MARGIN_BOTTOM;
/// Points closer than this on the page are drawn once (px): a dense cloud would otherwise
/// repeat the same dot thousands of times and bloat the file.
const DOT_RESOLUTION: f64 = 0.5;

/// The projections: (horizontal axis, vertical axis, title).
const VIEWS: [(usize, usize, &str); 3] = [(0, 2, "x-z (side)"), (1, 2, "y-z (front)"), (0, 1, "x-y (top)")];
const AXIS_NAMES: [&str; 3] = ["x", "y", "z"];

/// The SVG document for `points` and `bounds`. Non-finite positions are left out.
pub fn render_svg(points: &[WorkspacePoint], bounds: &WorkspaceBounds) -> String {
    let width = 3.0 * PANEL_WIDTH;
    let height = PANEL_HEIGHT + CAPTION;
    let mut svg = String::new();
    // `write!` into a String cannot fail; the results are ignored on purpose throughout.
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" font-family="sans-serif" font-size="11">"#
    );
    let _ = writeln!(svg, r#"<rect width="{width}" height="{height}" fill="white"/>"#);
    for (panel, &(h, v, title)) in VIEWS.iter().enumerate() {
        render_panel(&mut svg, panel as f64 * PANEL_WIDTH, points, bounds, h, v, title);
    }
    let fmt = |r: [f64; 2]| format!("[{:.2}, {:.2}]", r[0], r[1]);
    let _ = writeln!(
        svg,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{} points; bounds (dashed): x {} mm, y {} mm, z {} mm</text>"#,
        width / 2.0,
        PANEL_HEIGHT + CAPTION / 2.0,
        points.len(),
        fmt(bounds.x),
        fmt(bounds.y),
        fmt(bounds.z)
    );
    svg.push_str("</svg>\n");
    svg
}

/// Writes [`render_svg`] to `path` whole or not at all (`files::atomic`).
pub fn write_svg(path: &Path, points: &[WorkspacePoint], bounds: &WorkspaceBounds) -> Result<()> {
    let text = render_svg(points, bounds);
    files::write_atomic(path, text.as_bytes()).with_context(|| format!("cannot write {}", path.display()))
}

/// The data range shown on one axis: the bounds and every point, padded by 5 % (at least 1 mm)
/// so that the box does not sit on the frame.
fn view_range(points: &[WorkspacePoint], bounds: &WorkspaceBounds, axis: usize) -> [f64; 2] {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for v in bounds.axis(axis).into_iter().chain(points.iter().map(|p| p.position[axis])) {
        if v.is_finite() {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    if lo > hi {
        return [-1.0, 1.0];
    }
    let pad = (0.05 * (hi - lo)).max(1.0);
    [lo - pad, hi + pad]
}

fn render_panel(
    svg: &mut String,
    left: f64,
    points: &[WorkspacePoint],
    bounds: &WorkspaceBounds,
    h: usize,
    v: usize,
    title: &str,
) {
    let rh = view_range(points, bounds, h);
    let rv = view_range(points, bounds, v);
    // Equal scale on both axes, the data centred in the square plot area.
    let scale = (PLOT / (rh[1] - rh[0])).min(PLOT / (rv[1] - rv[0]));
    let ch = 0.5 * (rh[0] + rh[1]);
    let cv = 0.5 * (rv[0] + rv[1]);
    let ox = left + MARGIN_LEFT;
    let oy = MARGIN_TOP;
    let px = |x: f64| ox + 0.5 * PLOT + (x - ch) * scale;
    // SVG's y grows downward; the vertical axis grows upward.
    let py = |y: f64| oy + 0.5 * PLOT - (y - cv) * scale;
    // What the square area actually shows on each axis (the narrower range is widened).
    let shown_h = [ch - 0.5 * PLOT / scale, ch + 0.5 * PLOT / scale];
    let shown_v = [cv - 0.5 * PLOT / scale, cv + 0.5 * PLOT / scale];

    let _ = writeln!(svg, r#"<g>"#);
    let _ = writeln!(
        svg,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle" font-size="13" font-weight="bold">{title}</text>"#,
        ox + 0.5 * PLOT,
        oy - 16.0
    );
    // Grid lines and tick labels.
    let step = tick_step(PLOT / scale, 6.0);
    let mut grid = String::new();
    let mut k = (shown_h[0] / step).ceil();
    while k * step <= shown_h[1] {
        let x = px(k * step);
        let _ = write!(grid, "M{x:.1},{oy:.1}V{:.1}", oy + PLOT);
        let _ = writeln!(
            svg,
            r#"<text x="{x:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
            oy + PLOT + 14.0,
            tick_label(k * step, step)
        );
        k += 1.0;
    }
    let mut k = (shown_v[0] / step).ceil();
    while k * step <= shown_v[1] {
        let y = py(k * step);
        let _ = write!(grid, "M{ox:.1},{y:.1}H{:.1}", ox + PLOT);
        let _ = writeln!(
            svg,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="end">{}</text>"#,
            ox - 4.0,
            y + 4.0,
            tick_label(k * step, step)
        );
        k += 1.0;
    }
    let _ = writeln!(svg, r##"<path d="{grid}" stroke="#e0e0e0" stroke-width="1" fill="none"/>"##);
    // Axis labels.
    let _ = writeln!(
        svg,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{} (mm)</text>"#,
        ox + 0.5 * PLOT,
        oy + PLOT + 34.0,
        AXIS_NAMES[h]
    );
    let (lx, ly) = (ox - 46.0, oy + 0.5 * PLOT);
    let _ = writeln!(
        svg,
        r#"<text x="{lx:.1}" y="{ly:.1}" text-anchor="middle" transform="rotate(-90 {lx:.1} {ly:.1})">{} (mm)</text>"#,
        AXIS_NAMES[v]
    );
    // The cloud: one path of zero-length round-capped segments, one per distinct dot.
    let mut seen = std::collections::HashSet::new();
    let mut dots = String::new();
    for p in points {
        let (a, b) = (p.position[h], p.position[v]);
        if !(a.is_finite() && b.is_finite()) {
            continue;
        }
        let (x, y) = (px(a), py(b));
        if seen.insert(((x / DOT_RESOLUTION).round() as i64, (y / DOT_RESOLUTION).round() as i64)) {
            let _ = write!(dots, "M{x:.1},{y:.1}h0");
        }
    }
    if !dots.is_empty() {
        let _ = writeln!(
            svg,
            r##"<path d="{dots}" stroke="#1f77b4" stroke-opacity="0.5" stroke-width="2" stroke-linecap="round" fill="none"/>"##
        );
    }
    // The bounds box.
    let [h0, h1] = bounds.axis(h);
    let [v0, v1] = bounds.axis(v);
    if [h0, h1, v0, v1].iter().all(|x| x.is_finite()) {
        let _ = writeln!(
            svg,
            r##"<rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="none" stroke="#d62728" stroke-width="1.2" stroke-dasharray="5,3"/>"##,
            px(h0),
            py(v1),
            (h1 - h0) * scale,
            (v1 - v0) * scale
        );
    }
    // Frame last, over the dots at the edge.
    let _ = writeln!(
        svg,
        r##"<rect x="{ox:.1}" y="{oy:.1}" width="{PLOT}" height="{PLOT}" fill="none" stroke="#444" stroke-width="1"/>"##
    );
    let _ = writeln!(svg, "</g>");
}

#[cfg(test)]
mod tests {
    use super::super::tests::{names_in, scratch_dir, series_unit};
    use super::*;
    use kinematics::workspace::{random_points, sample_points, tip_bounds};
    use nalgebra::Isometry3;

    #[test]
    fn svg_shows_three_projections_with_bounds_and_labelled_axes() {
        let cruciform = super::super::tests::robot("cruciform.yaml");
        for robot in [series_unit(), cruciform] {
            let bounds = tip_bounds(&robot);
            let points = random_points(&robot, &Isometry3::identity(), 20_000, 11).unwrap_or_else(|e| panic!("{e}"));
            let svg = render_svg(&points, &bounds);
            assert!(svg.starts_with("<svg xmlns=\"http://www.w3.org/2000/svg\"") && svg.trim_end().ends_with("</svg>"));
            for title in ["x-z", "y-z", "x-y"] {
                assert!(svg.contains(title), "{title}");
            }
            assert_eq!(svg.matches("x (mm)").count(), 2);
            assert_eq!(svg.matches("y (mm)").count(), 2);
            assert_eq!(svg.matches("z (mm)").count(), 2);
            // One dashed bounds box per projection.
            assert_eq!(svg.matches("stroke-dasharray").count(), 3);
            assert!(svg.contains(&format!("x [{:.2}, {:.2}] mm", bounds.x[0], bounds.x[1])));
            // Balanced tags, a cheap well-formedness check.
            assert_eq!(svg.matches("<g>").count(), svg.matches("</g>").count());

            let dir = scratch_dir(&format!("svg-{}", robot.name));
            let path = dir.join("workspace.svg");
            write_svg(&path, &points, &bounds).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(std::fs::read_to_string(&path).unwrap_or_default(), svg);
            assert_eq!(names_in(&dir), ["workspace.svg"]);
            let _ = std::fs::remove_dir_all(&dir);
        }
    }

    #[test]
    fn a_failed_write_leaves_nothing_behind() {
        let robot = series_unit();
        let points = sample_points(&robot, 3).unwrap_or_else(|e| panic!("{e}"));
        let dir = scratch_dir("svg-fail");
        let err = write_svg(&dir.join("no-such-dir").join("w.svg"), &points, &tip_bounds(&robot)).expect_err("no dir");
        assert!(err.to_string().contains("w.svg"), "{err:#}");
        assert!(names_in(&dir).is_empty());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
