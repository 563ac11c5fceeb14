//! `swabplan sweep --shard K/N` and `swabplan sweep-merge`: three shards merged give the single
//! run's bytes; shards that disagree, a missing or duplicated shard and a bad line are refused
//! with exit 2 naming the file; bad `--shard` values are invalid input. Three patients, one
//! margin, to stay fast.

mod support;

use std::path::Path;
use std::process::Output;

use support::{swabplan, temp_dir};

const SCENE: &str = "scenes/clinic.yaml";

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Runs `sweep --shard K/3` with `seed` and writes its stdout to `dir/NAME`.
fn shard(dir: &Path, name: &str, k: usize, seed: &str) -> String {
    let spec = format!("{k}/3");
    let out = swabplan(&["sweep", SCENE, "--variants", "3", "--seed", seed, "--shard", &spec]);
    assert!(out.status.success(), "shard {spec}: {}", stderr(&out));
    let path = dir.join(name);
    std::fs::write(&path, &out.stdout).expect("write the shard");
    path.display().to_string()
}

fn merge(files: &[&str], json: bool) -> Output {
    let mut args = vec!["sweep-merge"];
    args.extend_from_slice(files);
    if json {
        args.push("--json");
    }
    swabplan(&args)
}

fn refused(out: &Output, says: &[&str]) {
    assert_eq!(out.status.code(), Some(2), "{}", stderr(out));
    assert!(out.stdout.is_empty(), "no output on refusal");
    let err = stderr(out);
    assert_eq!(err.lines().count(), 1, "{err}");
    for s in says {
        assert!(err.contains(s), "`{s}` not in: {err}");
    }
}

#[test]
fn three_shards_merge_to_the_single_runs_bytes_and_bad_shards_are_refused() {
    let dir = temp_dir("sweep-shard");
    let single = swabplan(&["sweep", SCENE, "--variants", "3", "--seed", "1", "--json"]);
    assert!(single.status.success(), "{}", stderr(&single));
    let files: Vec<String> = (1..=3).map(|k| shard(&dir, &format!("s{k}.jsonl"), k, "1")).collect();

    // Each shard: a header, then its patients (3 variants over 3 shards: variant K − 1 only).
    for (k, f) in files.iter().enumerate() {
        let text = std::fs::read_to_string(f).expect("the shard");
        let lines: Vec<serde_json::Value> =
            text.lines().map(|l| serde_json::from_str(l).expect("a JSON line")).collect();
        assert_eq!(lines.len(), 2, "{text}");
        let h = &lines[0];
        assert_eq!(h["schema_version"], tasks::SCHEMA_VERSION);
        assert_eq!(h["record"], "header");
        assert_eq!(
            (h["shard"].as_u64(), h["shards"].as_u64(), h["patients"].as_u64()),
            (Some(k as u64 + 1), Some(3), Some(1))
        );
        let scene = std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join(SCENE)).expect("the scene");
        assert_eq!(h["scene_sha256"], tasks::mcap_export::sha256_hex(&scene));
        assert_eq!((h["seed"].as_u64(), h["variants"].as_u64()), (Some(1), Some(3)));
        assert_eq!(h["margins"], serde_json::json!([2.0]));
        assert_eq!((h["spread"].as_str(), h["place"].as_bool()), (Some("clinic"), Some(false)));
        let p = &lines[1];
        assert_eq!(p["schema_version"], tasks::SCHEMA_VERSION);
        assert_eq!((p["record"].as_str(), p["variant"].as_u64()), (Some("patient"), Some(k as u64)));
        assert_eq!(p["runs"].as_array().map(Vec::len), Some(1));
    }

    // In any order: the single run's bytes.
    let merged = merge(&[&files[2], &files[0], &files[1]], true);
    assert!(merged.status.success(), "{}", stderr(&merged));
    assert_eq!(String::from_utf8_lossy(&merged.stdout), String::from_utf8_lossy(&single.stdout));
    assert_eq!(support::json(&merged)["schema_version"], tasks::SCHEMA_VERSION);

    // Without --json: the single run's table.
    let table = swabplan(&["sweep", SCENE, "--variants", "3", "--seed", "1"]);
    assert!(table.status.success(), "{}", stderr(&table));
    let merged = merge(&[&files[1], &files[2], &files[0]], false);
    assert!(merged.status.success(), "{}", stderr(&merged));
    assert_eq!(String::from_utf8_lossy(&merged.stdout), String::from_utf8_lossy(&table.stdout));

    // A shard of another seed: refused, naming the file and the field.
    let other = shard(&dir, "s2-seed2.jsonl", 2, "2");
    refused(&merge(&[&files[0], &other, &files[2]], true), &[&other, "`seed` is 2", &files[0]]);
    // A shard missing, a shard twice.
    refused(&merge(&[&files[0], &files[2]], true), &["shard 2/3 is missing"]);
    refused(&merge(&[&files[0], &files[1], &files[2], &files[1]], true), &["both shard 2/3"]);
    // A patient line cut short: FILE:LINE:COLUMN.
    let text = std::fs::read_to_string(&files[1]).expect("the shard");
    let cut = dir.join("s2-cut.jsonl");
    std::fs::write(&cut, &text[..text.len() - 10]).expect("write");
    let cut = cut.display().to_string();
    refused(&merge(&[&files[0], &cut, &files[2]], true), &[&format!("{cut}:2:")]);
    // A patient line dropped: the header's count no longer matches.
    let header_only = dir.join("s2-header.jsonl");
    std::fs::write(&header_only, text.lines().next().expect("a header")).expect("write");
    let header_only = header_only.display().to_string();
    refused(&merge(&[&files[0], &header_only, &files[2]], true), &[&header_only, "variant 1 is missing"]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_shard_values_are_invalid_input() {
    for (spec, says) in
        [("0/3", "1 ≤ K ≤ N"), ("4/3", "1 ≤ K ≤ N"), ("2", "K/N"), ("a/3", "whole numbers"), ("1/0", "1 ≤ K ≤ N")]
    {
        let out = swabplan(&["sweep", SCENE, "--variants", "3", "--shard", spec]);
        refused(&out, &["--shard", says]);
    }
    refused(&swabplan(&["sweep-merge", "tests/missing.jsonl"]), &["tests/missing.jsonl"]);
}
