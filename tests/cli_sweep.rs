//! `swabplan sweep`: its JSON, its determinism (the same bytes for the same arguments, whatever
//! the number of threads) and its invalid-input exits. A handful of patients each, to stay fast.

use std::process::{Command, Output};

fn sweep(args: &[&str], threads: Option<&str>) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_swabplan"));
    cmd.arg("sweep").args(args).current_dir(env!("CARGO_MANIFEST_DIR"));
    if let Some(n) = threads {
        cmd.env("RAYON_NUM_THREADS", n);
    }
    cmd.output().expect("the binary runs")
}

fn json(out: &Output) -> serde_json::Value {
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(text.lines().count(), 1, "one line of JSON: {text}");
    serde_json::from_str(text.trim()).expect("JSON")
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn json_has_every_key_and_every_margin_asked_for() {
    let out = sweep(&["scenes/clinic.yaml", "--variants", "3", "--margins", "1,3", "--json"], None);
    assert!(out.status.success(), "{}", stderr(&out));
    let v = json(&out);
    assert_eq!(v["schema_version"], tasks::SCHEMA_VERSION);
    for key in ["scene", "variants", "success_rate", "by_margin", "failures", "clearance", "margin", "by_sex"] {
        assert!(v.get(key).is_some(), "{key} missing: {v}");
    }
    assert_eq!(v["variants"], 3);
    assert_eq!((v["men"].as_u64(), v["women"].as_u64()), (Some(2), Some(1)));
    let rate = v["success_rate"].as_f64().expect("a number");
    assert!((0.0..=1.0).contains(&rate), "{rate}");
    let margins: Vec<f64> =
        v["by_margin"].as_array().expect("a list").iter().map(|m| m["margin"].as_f64().unwrap()).collect();
    // The asked-for margins and the scene's own (2 mm), ascending.
    assert_eq!(margins, vec![1.0, 2.0, 3.0]);
    let at_scene = v["by_margin"].as_array().unwrap().iter().find(|m| m["margin"] == 2.0).unwrap();
    assert_eq!(at_scene["success_rate"], v["success_rate"]);
    for m in v["by_margin"].as_array().unwrap() {
        assert_eq!(m["runs"], 3);
        let r = m["success_rate"].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&r));
    }
    // At 3 mm the clinic's holder (4 mm half-side) would not load: the sweep says so.
    let refusal = v["by_margin"][2]["loader_refusal"].as_str().unwrap_or_default();
    assert!(refusal.starts_with("holder.hole_radius"), "{refusal}");
    for key in ["count", "min", "p5", "median", "p95", "max", "mean", "closest"] {
        assert!(v["clearance"].get(key).is_some(), "clearance.{key} missing");
    }
    let successes = at_scene["successes"].as_u64().unwrap();
    assert_eq!(v["clearance"]["count"].as_u64(), Some(successes));
    if successes > 0 {
        // Every successful run keeps the scene's margin.
        assert!(v["clearance"]["min"].as_f64().unwrap() >= 2.0, "{}", v["clearance"]);
    }
    let failed: u64 = v["failures"].as_array().unwrap().iter().map(|f| f["count"].as_u64().unwrap()).sum();
    let runs: u64 = v["by_margin"].as_array().unwrap().iter().map(|m| m["runs"].as_u64().unwrap()).sum();
    let ok: u64 = v["by_margin"].as_array().unwrap().iter().map(|m| m["successes"].as_u64().unwrap()).sum();
    assert_eq!(failed + ok, runs, "every failure is in a group");
    for f in v["failures"].as_array().unwrap() {
        for key in ["margin", "step", "reason", "count", "kind", "example"] {
            assert!(f.get(key).is_some(), "failures[].{key} missing: {f}");
        }
    }
}

#[test]
fn the_same_arguments_give_the_same_bytes_whatever_the_threads() {
    let args = ["scenes/clinic.yaml", "--variants", "4", "--seed", "3", "--margins", "1.5", "--json"];
    let one = sweep(&args, Some("1"));
    let two = sweep(&args, Some("2"));
    let again = sweep(&args, Some("2"));
    for o in [&one, &two, &again] {
        assert!(o.status.success(), "{}", stderr(o));
    }
    assert!(stderr(&one).contains("on 1 thread\n") && stderr(&two).contains("on 2 threads"));
    assert_eq!(String::from_utf8_lossy(&two.stdout), String::from_utf8_lossy(&again.stdout), "same arguments twice");
    assert_eq!(String::from_utf8_lossy(&one.stdout), String::from_utf8_lossy(&two.stdout), "1 thread vs 2");
    // Not a progress bar when stderr is not a terminal: plain lines, no cursor control.
    assert!(!stderr(&two).contains('\u{1b}'), "{}", stderr(&two));
}

#[test]
fn the_table_names_the_margins_and_the_failures() {
    let out = sweep(&["scenes/clinic.yaml", "--variants", "1", "--margins", "0.5"], None);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.starts_with("sweep of scenes/clinic.yaml: 1 patient (1 man, 0 women), seed 0"), "{text}");
    assert!(text.contains("margin") && text.contains("  0.5 ") && text.contains("  2* "), "{text}");
}

#[test]
fn bad_margins_and_no_variants_are_invalid_input() {
    for (args, says) in [
        (vec!["--variants", "2", "--margins", "1,x"], "`x` is not a number"),
        (vec!["--variants", "2", "--margins=-1"], "at least 0 mm"),
        (vec!["--variants", "2", "--margins", "1,,2"], "is not a number"),
        (vec!["--variants", "2", "--margins", "inf"], "finite margin"),
        (vec!["--variants", "0"], "--variants"),
        (vec!["--margins", "1"], "--variants"),
    ] {
        let mut all = vec!["scenes/clinic.yaml"];
        all.extend(args.iter().copied());
        let out = sweep(&all, None);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stderr(&out));
        let err = stderr(&out);
        assert!(err.starts_with("swabplan: ") && err.contains(says), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(out.stdout.is_empty());
    }
    let out = sweep(&["scenes/missing.yaml", "--variants", "1"], None);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
}

#[test]
fn place_finds_placements_where_the_fixed_layout_fails_and_reports_their_statistics() {
    // Seed 0's first 8 patients, found by running them: with the file's layout 6 of 8 plan;
    // patient 6 fails at insert (the corridor not followable), a placement plans it; patient
    // 0's left tonsil has no stroke window wherever the platform stands (a sample failure).
    let args = ["scenes/clinic.yaml", "--variants", "8", "--json"];
    let fixed = json(&sweep(&args, None));
    let out = sweep(&[&args[..], &["--place"]].concat(), None);
    assert!(out.status.success(), "{}", stderr(&out));
    let placed = json(&out);
    assert_eq!(placed["place"], true);
    assert_eq!(placed["spread"], "clinic");
    assert!(fixed.get("placement").is_none(), "no placement key without --place");
    let p = &placed["placement"];
    let n = |v: &serde_json::Value| v.as_u64().expect("a count");
    let ok = |v: &serde_json::Value| n(&v["by_margin"][0]["successes"]);
    assert!(ok(&placed) > ok(&fixed), "placement plans more: {} vs {}", ok(&placed), ok(&fixed));
    assert_eq!(n(&p["placed"]), ok(&placed));
    assert_eq!(n(&p["runs"]), 8);
    // The nominal candidate is tried first and wins whenever it plans: a placement away from
    // the layout is a patient the layout failed.
    assert!(n(&p["nominal"]) < n(&p["placed"]));
    assert_eq!(n(&p["nominal"]), ok(&fixed), "the fixed layout's successes are the nominal placements");
    let names: Vec<&str> = p["adjustments"]
        .as_array()
        .expect("adjustments")
        .iter()
        .map(|a| a["adjustment"].as_str().unwrap_or(""))
        .collect();
    assert_eq!(names, ["x", "y", "height", "yaw", "tilt"]);
    for a in p["adjustments"].as_array().into_iter().flatten() {
        for key in ["unit", "travel", "moved", "at_min", "at_max", "at_min_all", "at_max_all"] {
            assert!(a.get(key).is_some(), "{key} in {a}");
        }
        assert_eq!(n(&a["travel"]["count"]), n(&p["placed"]));
        assert!(n(&a["at_min"]) <= n(&a["at_min_all"]) && n(&a["at_max"]) <= n(&a["at_max_all"]));
    }
    assert!(p["adjustments"].as_array().into_iter().flatten().any(|a| n(&a["moved"]) > 0));
    assert_eq!(n(&p["candidates_tried"]["count"]), 8);
    assert!(p["candidates_tried"]["max"].as_f64().unwrap_or(0.0) > 1.0);
    for f in placed["failures"].as_array().into_iter().flatten() {
        assert_eq!(f["kind"], "no_placement");
        assert!(f["example"].as_str().is_some_and(|e| e.starts_with("best candidate (")), "{f}");
    }
    let unplaced: u64 = p["unplaced_by_kind"].as_array().into_iter().flatten().map(|k| n(&k["count"])).sum();
    assert_eq!(unplaced, 8 - n(&p["placed"]));
}

#[test]
fn spread_is_a_value_enum() {
    let out = sweep(&["scenes/clinic.yaml", "--variants", "1", "--spread", "huge"], None);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("clinic") && stderr(&out).contains("wide"), "{}", stderr(&out));
}
