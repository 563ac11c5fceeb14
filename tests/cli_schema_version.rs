//! Every JSON object the quick commands print carries the one current `schema_version`
//! (`tasks::SCHEMA_VERSION`); the planning commands' objects are checked against the same
//! constant in their own tests (cli_plan, cli_run, cli_abort, cli_sweep, cli_validate, regression).

use std::process::Command;

fn lines(args: &[&str]) -> Vec<serde_json::Value> {
    let out = Command::new(env!("CARGO_BIN_EXE_swabplan"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the binary runs");
    assert_eq!(out.status.code(), Some(0), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    let v: Vec<serde_json::Value> = if args[0] == "schema" {
        vec![serde_json::from_str(&text).expect("one JSON document")]
    } else {
        text.lines().map(|l| serde_json::from_str(l).expect("each line is JSON")).collect()
    };
    assert!(!v.is_empty(), "{args:?} printed nothing");
    v
}

#[test]
fn every_quick_command_prints_the_current_schema_version() {
    const UNIT: &str = "scenes/robots/series-unit.yaml";
    let fk = lines(&["fk", "--robot", UNIT, "--angles", "30,-20", "--deg"]);
    let tip: Vec<String> =
        fk[0]["tip"]["position"].as_array().expect("fk's tip").iter().map(|x| x.to_string()).collect();
    let cables: Vec<String> = fk[0]["cables"]
        .as_array()
        .expect("fk's cables")
        .iter()
        .map(|c| c["length"].as_f64().expect("a cable length").to_string())
        .collect();
    let mut all = fk;
    all.extend(lines(&["ik", "--robot", UNIT, "--target", &tip.join(",")]));
    all.extend(lines(&["cables", "--robot", UNIT, "--lengths", &cables.join(",")]));
    all.extend(lines(&["workspace", "--robot", UNIT]));
    all.extend(lines(&["check", "scenes/clinic.yaml"]));
    all.extend(lines(&["clearance", "scenes/clinic.yaml", "--angles", "0,0,0,0,0"]));
    all.extend(lines(&["schema"]));
    assert!(all.len() >= 6);
    for v in &all {
        assert_eq!(v["schema_version"], tasks::SCHEMA_VERSION, "{v}");
    }
    assert_eq!(tasks::SCHEMA_VERSION, 2, "the rename of path_length bumped it to 2");
}
