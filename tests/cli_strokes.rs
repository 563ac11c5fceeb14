//! The dry run reports the stroke achieved at each sampled region: in the JSON always, in the
//! table under the step when one was adapted (`narrow_tonsils`: the posterior wall's stroke
//! turned between the tonsils).

mod support;

use support::swabplan;

#[test]
fn dry_run_reports_each_regions_stroke() {
    let out = swabplan(&["dry-run", "scenes/regression/narrow_tonsils.yaml", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let steps = v["steps"].as_array().expect("steps");
    let sample = steps.iter().find(|s| s["step"] == "sample").expect("a sample step");
    let strokes = sample["strokes"].as_array().expect("strokes");
    let regions: Vec<&str> = strokes.iter().filter_map(|k| k["region"].as_str()).collect();
    assert_eq!(regions, ["posterior_wall", "tonsil_left", "tonsil_right"]);
    for k in strokes {
        for key in ["length_mm", "direction_deg", "press_depth_mm", "window_mm"] {
            assert!(k[key].is_number(), "{key} in {k}");
        }
        assert_eq!(k["stroke_reduced"], k["length_mm"].as_f64().is_some_and(|l| l < 10.0));
    }
    // The wall's full stroke did not fit across (between the 11.2 mm apart tonsils); turned it does.
    assert_ne!(strokes[0]["direction_deg"], 0.0);
    assert!(steps.iter().filter(|s| s["step"] != "sample").all(|s| s.get("strokes").is_none()));
    let table = swabplan(&["dry-run", "scenes/regression/narrow_tonsils.yaml"]);
    let text = String::from_utf8_lossy(&table.stdout);
    assert!(text.lines().any(|l| l.trim_start().starts_with("posterior_wall   stroke 10 mm, turned +")), "{text}");
}
