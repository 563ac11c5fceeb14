//! Usage errors (issue 14, the command line): bare `swabplan` is a usage error (status 2, the
//! help on stderr), `--help` is not; a scene file given to `--robot` is named as one, with the
//! robot file it uses; `bench --queries` beyond the fixed set is refused.

mod support;

use support::swabplan;

#[test]
fn bare_swabplan_is_a_usage_error_and_help_is_not() {
    let o = swabplan(&[]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("Usage: swabplan") && err.contains("Commands:"), "{err}");
    assert!(o.stdout.is_empty());
    let o = swabplan(&["--help"]);
    assert_eq!(o.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&o.stdout).contains("Usage: swabplan"));
}

#[test]
fn a_scene_file_given_as_the_robot_is_named_as_one() {
    for cmd in [
        &["fk", "--robot", "scenes/clinic.yaml", "--angles", "0,0,0,0"][..],
        &["workspace", "--robot", "scenes/clinic.yaml"],
    ] {
        let o = swabplan(cmd);
        assert_eq!(o.status.code(), Some(2), "{cmd:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(
            err.trim_end(),
            "swabplan: scenes/clinic.yaml: this is a scene file; --robot wants a robot file (sections, cables, \
             drive), such as this scene's robot scenes/robots/cruciform.yaml",
            "{cmd:?}"
        );
    }
    // The robot it names is one.
    let o = swabplan(&["fk", "--robot", "scenes/robots/cruciform.yaml", "--angles", "0,0,0,0"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn bench_refuses_more_queries_than_the_fixed_set_has() {
    let o = swabplan(&["bench", "scenes/clinic.yaml", "--queries", "9", "--seeds", "1"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.starts_with("swabplan: --queries 9: the fixed set has 4 queries ("), "{err}");
    assert!(o.stdout.is_empty(), "nothing benchmarked");
}
