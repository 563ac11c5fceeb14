//! The tables of `dry-run` and `sweep`: columns that line up on every row, the dry run's retreat
//! column, the sweep's failure kinds and examples, counts in the singular and plural.

mod support;

use support::swabplan;

/// The byte offsets of the column separators (` | `) in a line.
fn separators(line: &str) -> Vec<usize> {
    line.match_indices(" | ").map(|(i, _)| i).collect()
}

#[test]
fn the_dry_run_table_lines_up_and_has_the_retreat_column() {
    for scene in ["scenes/clinic.yaml", "scenes/regression/narrow_tonsils.yaml"] {
        let table = swabplan(&["dry-run", scene]);
        assert!(table.status.success(), "{}", String::from_utf8_lossy(&table.stderr));
        let text = String::from_utf8_lossy(&table.stdout).into_owned();
        let json = support::json(&swabplan(&["dry-run", scene, "--json"]));
        let steps = json["steps"].as_array().expect("steps");
        let mut lines = text.lines();
        let header = lines.next().expect("a header");
        let heads: Vec<&str> = header.split(" | ").map(str::trim).collect();
        assert_eq!(
            heads,
            [
                "#",
                "step",
                "time s",
                "tip mm",
                "bound mm",
                "clear mm",
                "closest",
                "cable mm/s",
                "contacts (mm)",
                "retreat s",
                "result"
            ],
            "{text}"
        );
        // The rows: one per step (the lines under a step are indented, the stop line after).
        let rows: Vec<&str> = lines.filter(|l| l.trim_start().starts_with(|c: char| c.is_ascii_digit())).collect();
        assert_eq!(rows.len(), steps.len(), "{text}");
        let at = separators(header);
        assert_eq!(at.len(), heads.len() - 1);
        for (row, step) in rows.iter().zip(steps) {
            assert_eq!(separators(row)[..at.len()], at[..], "columns shifted in `{row}`\n{text}");
            let cells: Vec<&str> = row.split(" | ").map(str::trim).collect();
            assert_eq!(cells[1], step["step"], "{row}");
            // The retreat column: the JSON's worst retreat (as the table prints times: the
            // control period's two decimals) for the steps inside the mouth, `-` elsewhere.
            let retreat = match step["retreat"]["worst_s"].as_f64() {
                Some(worst) => format!("{worst:.2}"),
                None => "-".to_string(),
            };
            assert_eq!(cells[9], retreat, "{row}");
            let inside = ["insert", "sample", "retract"].contains(&cells[1]);
            assert_eq!(cells[9] != "-", inside, "{row}");
        }
    }
}

#[test]
fn the_sweep_table_names_each_failures_kind_and_an_example_in_the_right_number() {
    // One patient at one margin: singular throughout.
    let out = swabplan(&["sweep", "scenes/clinic.yaml", "--variants", "1"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(err.contains("sweep: 1 patient x 1 margin (2 mm) = 1 run on "), "{err}");
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(text.starts_with("sweep of scenes/clinic.yaml: 1 patient (1 man, 0 women), seed 0"), "{text}");

    // At a 3 mm margin the swab's lift out of the holder is not certified (found by running it):
    // one failing run, whose line the JSON of the same sweep tells.
    let args = ["sweep", "scenes/clinic.yaml", "--variants", "1", "--margins", "3"];
    let out = swabplan(&args);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    let json = support::json(&swabplan(&[&args[..], &["--json"]].concat()));
    let failures = json["failures"].as_array().expect("failures");
    assert!(!failures.is_empty(), "a failure at 3 mm: {json}");
    for f in failures {
        let (kind, step, count) =
            (f["kind"].as_str().unwrap(), f["step"].as_str().unwrap(), f["count"].as_u64().unwrap());
        let runs = if count == 1 { "1 run:".to_string() } else { format!("{count} runs:") };
        let line = text
            .lines()
            .find(|l| l.contains(&format!(" {step} ")) && l.contains(&format!(" {kind} ")))
            .unwrap_or_else(|| panic!("no failure line with step {step} and kind {kind}:\n{text}"));
        assert!(line.contains(&runs) && line.ends_with(f["reason"].as_str().unwrap()), "{line}");
        let example = format!("e.g. patient {}: {}", f["example_variant"], f["example"].as_str().unwrap());
        assert!(text.lines().any(|l| l.trim_start() == example), "no `{example}`:\n{text}");
    }
    assert!(!text.contains("1 runs") && !text.contains("1 patients"), "{text}");

    // Plural: two patients at two margins.
    let out = swabplan(&["sweep", "scenes/clinic.yaml", "--variants", "2", "--margins", "1"]);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(err.contains("sweep: 2 patients x 2 margins (1, 2 mm) = 4 runs on "), "{err}");
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(text.starts_with("sweep of scenes/clinic.yaml: 2 patients (1 man, 1 woman), seed 0"), "{text}");
}
