//! schedule.svg of the clinic procedure, checked as a person would look at it: rasterised with
//! resvg (its declared size, something drawn, every series' colour on the page), every text's
//! box estimated from the SVG's own attributes (a monospace font: 0.6 em per character, 1.2 em
//! high), independently of the plot's placement code, and no two boxes overlapping; series and
//! events in distinct colours. No system font is needed: the boxes come from the attributes and
//! the pixels checked are the lines'. The rasterised page is written as a PNG (with whatever
//! monospace fonts the machine has, for a person to look at) and its path printed.

mod support;

use std::collections::{BTreeMap, BTreeSet};
use std::sync::OnceLock;

use resvg::{tiny_skia, usvg};
use tasks::plot::{render_schedule_svg, PlotInput};
use tasks::validate::Profile;

fn profile() -> &'static Profile {
    static P: OnceLock<Profile> = OnceLock::new();
    P.get_or_init(|| {
        let (planner, procedure) = support::planned_clinic();
        tasks::validate::profile_with_plan(
            planner.scene(),
            planner.collision(),
            procedure,
            &procedure.schedule,
            &Default::default(),
        )
        .unwrap_or_else(|e| panic!("{e}"))
    })
}

/// The step starts as `run` gives them.
fn steps() -> Vec<(f64, f64, String)> {
    let (_, p) = support::planned_clinic();
    p.steps
        .iter()
        .filter_map(|m| {
            let (t0, t1) = p.step_interval(m.plan.index)?;
            Some((t0, t1, m.plan.step.kind().to_string()))
        })
        .collect()
}

fn clinic_svg() -> &'static str {
    static S: OnceLock<String> = OnceLock::new();
    S.get_or_init(|| {
        let (planner, procedure) = support::planned_clinic();
        let steps = steps();
        render_schedule_svg(&PlotInput {
            scene: "scenes/clinic.yaml",
            seed: 0,
            schedule: &procedure.schedule,
            steps: &steps,
            events: &procedure.events,
            stage_travel: planner.scene().stage.as_ref().map(|s| s.travel),
            profile: Some(profile()),
        })
    })
}

fn number(node: roxmltree::Node, name: &str) -> f64 {
    let v = node.attribute(name).unwrap_or_else(|| panic!("<{}> without {name}", node.tag_name().name()));
    v.parse().unwrap_or_else(|_| panic!("{name}={v:?} is not a number"))
}

fn sized(svg: &str) -> (u32, u32) {
    let doc = roxmltree::Document::parse(svg).unwrap_or_else(|e| panic!("{e}"));
    let root = doc.root_element();
    (number(root, "width") as u32, number(root, "height") as u32)
}

fn rgb(hex: &str) -> [u8; 3] {
    let h = hex.trim_start_matches('#');
    assert_eq!(h.len(), 6, "colour {hex}");
    let c = |i: usize| u8::from_str_radix(&h[i..i + 2], 16).unwrap_or_else(|_| panic!("colour {hex}"));
    [c(0), c(2), c(4)]
}

fn render(svg: &str, fonts: bool) -> tiny_skia::Pixmap {
    let mut options = usvg::Options::default();
    if fonts {
        load_monospace_fonts(options.fontdb_mut());
    }
    let tree = usvg::Tree::from_str(svg, &options).unwrap_or_else(|e| panic!("usvg: {e}"));
    let (w, h) = sized(svg);
    assert_eq!((tree.size().width(), tree.size().height()), (w as f32, h as f32));
    let mut pixmap = tiny_skia::Pixmap::new(w, h).expect("a non-empty size");
    resvg::render(&tree, tiny_skia::Transform::default(), &mut pixmap.as_mut());
    pixmap
}

/// The machine's monospace fonts, if it has any (only for the PNG a person looks at).
fn load_monospace_fonts(db: &mut usvg::fontdb::Database) {
    let mut dirs = vec![std::path::PathBuf::from("/usr/share/fonts")];
    while let Some(d) = dirs.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else { continue };
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                dirs.push(p);
            } else if p.file_name().and_then(|n| n.to_str()).is_some_and(|n| n.contains("Mono") && n.ends_with(".ttf"))
            {
                if let Ok(data) = std::fs::read(&p) {
                    db.load_font_data(data);
                }
            }
        }
    }
}

#[test]
fn it_renders_at_its_declared_size_with_every_series_drawn() {
    let svg = clinic_svg();
    let (w, h) = sized(svg);
    assert!(w >= 800 && h >= 600, "{w} x {h}");
    let pixmap = render(svg, false);
    assert_eq!((pixmap.width(), pixmap.height()), (w, h));
    let pixels: Vec<[u8; 3]> = pixmap.pixels().iter().map(|p| [p.red(), p.green(), p.blue()]).collect();
    let drawn = pixels.iter().filter(|p| **p != [255, 255, 255]).count();
    assert!(drawn > pixels.len() / 50, "only {drawn} of {} pixels drawn", pixels.len());
    // Each series' and the events' colour is on the page itself (fully covered pixels of a
    // 1.5 px line), not only named in the SVG.
    let doc = roxmltree::Document::parse(svg).unwrap_or_else(|e| panic!("{e}"));
    let strokes: BTreeSet<&str> = doc
        .descendants()
        .filter(|n| matches!(n.attribute("class"), Some("series" | "event")))
        .filter_map(|n| n.attribute("stroke"))
        .collect();
    assert!(strokes.len() >= 8, "{strokes:?}");
    for s in strokes {
        let c = rgb(s);
        let n = pixels.iter().filter(|p| **p == c).count();
        assert!(n >= 20, "{n} pixels of {s}");
    }

    let dir = support::temp_dir("plot");
    let png = dir.join("schedule.png");
    render(svg, true).save_png(&png).unwrap_or_else(|e| panic!("{e}"));
    std::fs::write(dir.join("schedule.svg"), svg).unwrap_or_else(|e| panic!("{e}"));
    eprintln!("schedule plot rasterised: {}", png.display());
}

/// A text's box (x0, y0, x1, y1) in px, from its attributes alone.
fn text_box(n: roxmltree::Node) -> (f64, f64, f64, f64, String) {
    let text: String = n.descendants().filter(|d| d.is_text()).filter_map(|d| d.text()).collect();
    let size = number(n, "font-size");
    let (x, y) = (number(n, "x"), number(n, "y"));
    for a in n.ancestors() {
        assert!(a.attribute("transform").is_none(), "{text:?}: a transform, its box is not known");
    }
    let width = 0.6 * size * text.chars().count() as f64;
    let x0 = match n.attribute("text-anchor").unwrap_or("start") {
        "start" => x,
        "middle" => x - width / 2.0,
        "end" => x - width,
        other => panic!("{text:?}: text-anchor {other}"),
    };
    (x0, y - 0.95 * size, x0 + width, y + 0.25 * size, text)
}

#[test]
fn no_two_text_boxes_overlap_and_every_text_is_on_the_page() {
    let svg = clinic_svg();
    let doc = roxmltree::Document::parse(svg).unwrap_or_else(|e| panic!("{e}"));
    let family = doc.root_element().attribute("font-family").unwrap_or_default();
    assert!(family.contains("monospace"), "the estimate assumes a monospace font: {family:?}");
    let (w, h) = sized(svg);
    let boxes: Vec<_> = doc.descendants().filter(|n| n.has_tag_name("text")).map(text_box).collect();
    assert!(boxes.len() > 40, "{} texts", boxes.len());
    for (x0, y0, x1, y1, t) in &boxes {
        assert!(*x0 >= 0.0 && *y0 >= 0.0 && *x1 <= f64::from(w) && *y1 <= f64::from(h), "{t:?} off the page");
    }
    let mut overlaps = Vec::new();
    for (i, a) in boxes.iter().enumerate() {
        for b in &boxes[i + 1..] {
            if a.0 < b.2 && b.0 < a.2 && a.1 < b.3 && b.1 < a.3 {
                overlaps.push(format!("{:?} / {:?}", a.4, b.4));
            }
        }
    }
    assert!(overlaps.is_empty(), "overlapping texts: {overlaps:#?}");
}

#[test]
fn series_and_events_use_distinct_colours() {
    let svg = clinic_svg();
    let doc = roxmltree::Document::parse(svg).unwrap_or_else(|e| panic!("{e}"));
    let mut by_panel: BTreeMap<&str, Vec<(&str, &str)>> = BTreeMap::new();
    for n in doc.descendants().filter(|n| n.attribute("class") == Some("series")) {
        let panel = n.ancestors().find_map(|a| a.attribute("id").filter(|i| i.starts_with("panel-")));
        let panel = panel.unwrap_or_else(|| panic!("a series outside a panel"));
        by_panel
            .entry(panel)
            .or_default()
            .push((n.attribute("data-name").unwrap_or("?"), n.attribute("stroke").unwrap_or("?")));
    }
    let names: Vec<&str> = by_panel.keys().copied().collect();
    assert_eq!(names, ["panel-angles", "panel-cables", "panel-clearance", "panel-stage"]);
    assert_eq!(by_panel["panel-cables"].len(), 8);
    assert_eq!(by_panel["panel-angles"].len(), 4);
    let events: BTreeSet<&str> = doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("event"))
        .filter_map(|n| n.attribute("stroke"))
        .collect();
    assert_eq!(events.len(), 1, "one colour for the events: {events:?}");
    let event = rgb(events.iter().next().copied().unwrap_or_default());
    let distance = |a: [u8; 3], b: [u8; 3]| {
        a.iter().zip(&b).map(|(x, y)| (f64::from(*x) - f64::from(*y)).powi(2)).sum::<f64>().sqrt()
    };
    for (panel, series) in &by_panel {
        for (i, (name, colour)) in series.iter().enumerate() {
            // Far from the events' colour, and from every other series of the panel.
            assert!(distance(rgb(colour), event) > 80.0, "{panel}: {name} {colour} too near the events'");
            for (other, c) in &series[i + 1..] {
                assert!(distance(rgb(colour), rgb(c)) > 40.0, "{panel}: {name} {colour} / {other} {c}");
            }
        }
    }
}

#[test]
fn the_plot_names_the_scene_seed_steps_events_and_the_clearance_the_validator_finds() {
    let svg = clinic_svg();
    let doc = roxmltree::Document::parse(svg).unwrap_or_else(|e| panic!("{e}"));
    let texts: Vec<String> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.descendants().filter(|d| d.is_text()).filter_map(|d| d.text()).collect())
        .collect();
    assert!(texts.iter().any(|t| t.starts_with("clinic: scenes/clinic.yaml, seed 0")), "{texts:?}");
    let (planner, procedure) = support::planned_clinic();
    for (_, _, step) in steps() {
        assert!(texts.iter().any(|t| t.starts_with(&step)), "step {step}");
    }
    for e in &procedure.events {
        assert!(texts.iter().any(|t| t.starts_with(e.kind.name())), "event {}", e.kind.name());
    }
    let travel = planner.scene().stage.as_ref().map(|s| s.travel).expect("the clinic has a stage");
    assert!(texts.contains(&format!("travel {}-{}", travel[0], travel[1])), "{texts:?}");
    // The lowest clearance shown is the one `validate --procedure` reports.
    let report = tasks::validate::validate_with_plan(
        planner.scene(),
        planner.collision(),
        procedure,
        &procedure.schedule,
        &Default::default(),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let min = report.summary.min_clearance.expect("a minimum");
    let note = format!("min {:.2} at {:.2} s", min.mm, 0.5 * (min.t + min.t_end));
    assert!(texts.contains(&note), "{note:?} not in {texts:?}");
    assert!(texts.contains(&format!("margin {:.1}", planner.scene().margin)));
}

#[test]
fn the_mouth_zone_covers_the_sampling_and_lies_within_insert_to_retract() {
    let (_, p) = support::planned_clinic();
    let zone = &profile().mouth_zone;
    assert!(!zone.is_empty());
    let interval = |kind: &str| {
        let m = p.steps.iter().find(|m| m.plan.step.kind().to_string() == kind).expect(kind);
        p.step_interval(m.plan.index).expect(kind)
    };
    let (sample0, sample1) = interval("sample");
    let (insert0, insert1) = interval("insert");
    let (_, tube1) = interval("tube");
    // One visit: the swab's end enters during `insert`, is in the mouth for the whole sampling
    // (the strokes touch the throat) and has left by the end of `tube` (it is at the tube then;
    // `retract` draws it back only to just outside the lips, still inside the zone's 20 mm in
    // front of them).
    assert_eq!(zone.len(), 1, "{zone:?}");
    let (a, b) = zone[0];
    assert!(a > insert0 && a < insert1, "enters at {a}, insert {insert0}..{insert1}");
    assert!(a <= sample0 && b >= sample1, "{a}..{b}, sample {sample0}..{sample1}");
    assert!(b < tube1, "leaves at {b}, tube ends {tube1}");
    // Every motion of the schedule was measured, in order.
    let c = &profile().clearance;
    assert_eq!(c.len(), p.schedule.rows.len() - 1);
    assert!(c.windows(2).all(|w| w[0].t1 == w[1].t0));
}
