//! `swabplan plan` and `swabplan bench`: the schedule a plan writes, checked independently of the
//! planner (cable lengths recomputed from the angles, limits by finite differences), its
//! determinism, and the failure kinds and exit statuses.

mod support;

use support::{json, swabplan};

use std::path::{Path, PathBuf};
use std::process::Output;
use std::time::{Duration, Instant};

fn temp_dir() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("swabplan-cli-plan-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The robot straight up at the origin (no stage), the head, holder and tube far away, and the
/// given obstacle list items.
fn scene(name: &str, obstacles: &[String]) -> PathBuf {
    let robot = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes/robots/cruciform.yaml");
    let mut text = format!(
        "robot: {}\nbase: {{ position: [0, 0, 0] }}\nhead: {{ pose: {{ position: [3000, 0, 0] }} }}\n\
         holder: {{ pose: {{ position: [-3000, 0, 0] }}, size: [40, 40, 70], hole_radius: 4, hole_depth: 35 }}\n\
         tube: {{ pose: {{ position: [0, 3000, 0] }}, inner_radius: 7, outer_radius: 8, height: 100, medium_height: 20, rack: {{ size: [60, 60, 50] }} }}\n",
        robot.display()
    );
    if !obstacles.is_empty() {
        text.push_str("obstacles:\n");
        for o in obstacles {
            text.push_str(&format!("  - {o}\n"));
        }
    }
    let file = temp_dir().join(format!("{name}.yaml"));
    // Tests run in parallel and share the file: write aside, then rename (atomic), so no
    // reader sees half a file.
    static N: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = N.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let tmp = file.with_extension(format!("{n}.tmp"));
    std::fs::write(&tmp, text).unwrap();
    std::fs::rename(&tmp, &file).unwrap();
    file
}

/// A ball over the straight robot's tool, between the two bent configurations below (Fig. 10b).
fn ball_scene() -> PathBuf {
    scene("ball", &["{ name: ball, pose: { position: [0, 0, 275] }, shape: { sphere: { radius: 10 } } }".into()])
}

const START: &str = "0.6,0,0.6,0";
const GOAL: &str = "-0.6,0,-0.6,0";

fn robot() -> kinematics::Robot {
    kinematics::load_robot(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/robots/cruciform.yaml")).unwrap()
}

/// Header and numeric rows of a schedule CSV.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(str::to_string).collect();
    let rows = lines.map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect()).collect();
    (header, rows)
}

fn plan_to(out: &Path, seed: &str) -> Output {
    let scene = ball_scene();
    swabplan(&[
        "plan",
        scene.to_str().unwrap(),
        "--from",
        START,
        "--to",
        GOAL,
        "--seed",
        seed,
        "--out",
        out.to_str().unwrap(),
    ])
}

#[test]
fn plan_around_the_ball_prints_the_summary() {
    let out_file = temp_dir().join("summary.csv");
    let out = plan_to(&out_file, "1");
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let v = json(&out);
    assert_eq!(v["schema_version"], tasks::SCHEMA_VERSION);
    assert_eq!(v["success"], true);
    assert_eq!(v["planner"], "rrt-connect");
    assert_eq!(v["seed"], 1);
    for key in [
        "planning_ms",
        "smoothing_ms",
        "displacement_bound_mm",
        "tip_travel_mm",
        "duration_s",
        "min_clearance",
        "max_cable_speed",
    ] {
        assert!(v[key].as_f64().is_some_and(|x| x.is_finite() && x >= 0.0), "{key}: {v}");
    }
    assert!(v["min_clearance"].as_f64().unwrap() >= 2.0, "the scene's margin: {v}");
    assert!(v["max_cable_speed"].as_f64().unwrap() <= 30.0 + 1e-9);
}

#[test]
fn same_seed_same_csv_bytes() {
    let dir = temp_dir();
    let (a, b, c) = (dir.join("same-a.csv"), dir.join("same-b.csv"), dir.join("same-c.csv"));
    for (file, seed) in [(&a, "5"), (&b, "5"), (&c, "6")] {
        let out = plan_to(file, seed);
        assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    }
    let (a, b, c) = (std::fs::read(a).unwrap(), std::fs::read(b).unwrap(), std::fs::read(c).unwrap());
    assert_eq!(a, b, "the same seed must write the same bytes");
    assert_ne!(a, c, "another seed, another path");
}

#[test]
fn schedule_rows_match_the_kinematics_and_respect_the_cable_limits() {
    let file = temp_dir().join("limits.csv");
    let out = plan_to(&file, "2");
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let robot = robot();
    let (header, rows) = read_csv(&file);
    let dof = robot.dof();
    let cables = robot.cables().len();
    assert_eq!(header[0], "t");
    assert_eq!(header[1..=dof], ["alpha1", "alpha2", "alpha3", "alpha4"]);
    assert_eq!(header.len(), 1 + dof + cables, "no stage in this scene: {header:?}");
    // Each row's cable lengths are the cable map of its angles.
    let lengths: Vec<Vec<f64>> =
        rows.iter().map(|r| kinematics::cable_map::cable_lengths(&robot, &r[1..=dof]).unwrap()).collect();
    for (r, l) in rows.iter().zip(&lengths) {
        for c in 0..cables {
            assert!((r[1 + dof + c] - l[c]).abs() < 1e-9, "row t={}: cable {c}", r[0]);
        }
    }
    // Speeds and accelerations by finite differences of the recomputed lengths, at rest before
    // and after; a hair of slack for the rounding of the written times.
    let times: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    assert!(times.windows(2).all(|w| w[1] > w[0]));
    assert!((times[1] - 0.01).abs() < 1e-12, "control period 0.01 s");
    for (c, cable) in robot.cables().iter().enumerate() {
        let drive = cable.drive.expect("drive limits");
        let mut v = vec![0.0];
        for k in 0..rows.len() - 1 {
            v.push((lengths[k + 1][c] - lengths[k][c]) / (times[k + 1] - times[k]));
        }
        v.push(0.0);
        for (k, s) in v.iter().enumerate() {
            assert!(s.abs() <= drive.max_speed * (1.0 + 1e-6), "cable {c} interval {k}: {s} mm/s");
        }
        for k in 0..rows.len() {
            let h0 = if k == 0 { times[1] - times[0] } else { times[k] - times[k - 1] };
            let h1 = if k + 1 == rows.len() { h0 } else { times[k + 1] - times[k] };
            let a = (v[k + 1] - v[k]) / (0.5 * (h0 + h1));
            assert!(a.abs() <= drive.max_accel * (1.0 + 1e-6), "cable {c} sample {k}: {a} mm/s²");
        }
    }
    // From the start to the goal.
    let first: Vec<f64> = START.split(',').map(|v| v.parse().unwrap()).collect();
    let last: Vec<f64> = GOAL.split(',').map(|v| v.parse().unwrap()).collect();
    assert_eq!(rows[0][1..=dof], first[..]);
    assert_eq!(rows.last().unwrap()[1..=dof], last[..]);
}

fn failure(args: &[&str], kind: &str, within: Duration) -> serde_json::Value {
    let t = Instant::now();
    let out = swabplan(args);
    assert!(t.elapsed() < within, "{kind}: took {:?}", t.elapsed());
    assert_eq!(out.status.code(), Some(3), "{kind}: {}", String::from_utf8_lossy(&out.stderr));
    let v = json(&out);
    assert_eq!(v["schema_version"], tasks::SCHEMA_VERSION);
    assert_eq!(v["success"], false);
    assert_eq!(v["kind"], kind, "{v}");
    assert!(!v["reason"].as_str().unwrap().is_empty());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.lines().count(), 1, "one line on stderr: {err}");
    v
}

#[test]
fn failure_kinds() {
    let ball = ball_scene();
    let s = ball.to_str().unwrap();
    let limit = Duration::from_secs(10);
    let v = failure(
        &["plan", s, "--from", START, "--to", "0,0,0,0", "--time-limit-ms", "5000"],
        "goal_in_collision",
        limit,
    );
    assert!(v["reason"].as_str().unwrap().contains("ball"), "{v}");
    let v = failure(&["plan", s, "--from", "0,0,0,0", "--to", GOAL], "start_in_collision", limit);
    assert!(v["reason"].as_str().unwrap().contains("tool against ball"), "{v}");
    let v =
        failure(&["plan", s, "--from", START, "--to-tool", "0,0,400", "--time-limit-ms", "5000"], "unreachable", limit);
    assert!(v["reason"].as_str().unwrap().contains("mm away"), "{v}");
    // Four walls around the straight robot: free, but no way in.
    let wall = |name: &str, x: f64, y: f64, sx: f64, sy: f64| {
        format!("{{ name: {name}, pose: {{ position: [{x}, {y}, 215] }}, shape: {{ box: {{ size: [{sx}, {sy}, 170] }} }} }}")
    };
    let sealed = scene(
        "sealed",
        &[
            wall("wall_px", 29.0, 0.0, 10.0, 68.0),
            wall("wall_nx", -29.0, 0.0, 10.0, 68.0),
            wall("wall_py", 0.0, 29.0, 68.0, 10.0),
            wall("wall_ny", 0.0, -29.0, 68.0, 10.0),
        ],
    );
    let s = sealed.to_str().unwrap();
    failure(
        &["plan", s, "--from", "1,0,0,0", "--to", "0,0,0,0", "--iterations", "1500", "--time-limit-ms", "8000"],
        "no_path",
        limit,
    );
    failure(
        &["plan", s, "--from", "1,0,0,0", "--to", "0,0,0,0", "--iterations", "100000000", "--time-limit-ms", "300"],
        "time_limit",
        Duration::from_secs(3),
    );
}

#[test]
fn invalid_input_exits_2() {
    let ball = ball_scene();
    let s = ball.to_str().unwrap();
    for args in [
        vec!["plan", s, "--from", "0.6,0,0.6", "--to", GOAL],
        vec!["plan", s, "--from", "2,0,0,0", "--to", GOAL],
        vec!["plan", s, "--from", START, "--to-tool", "1,2"],
        vec!["plan", s, "--from", START],
        vec!["plan", s, "--from", START, "--from-start", "--to", GOAL],
        vec!["plan", s, "--from", START, "--to", GOAL, "--roadmap", "x.json"],
        vec!["plan", s, "--from", START, "--to", GOAL, "--planner", "dijkstra"],
        vec!["plan", "no-such-scene.yaml", "--from-start", "--to", GOAL],
    ] {
        let out = swabplan(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
        assert_eq!(String::from_utf8_lossy(&out.stderr).lines().count(), 1, "{args:?}");
    }
}

#[test]
fn degrees_and_cable_lengths_as_the_start() {
    let ball = ball_scene();
    let s = ball.to_str().unwrap();
    let robot = robot();
    let lengths = kinematics::cable_map::cable_lengths(&robot, &[0.6, 0.0, 0.6, 0.0]).unwrap();
    let text = lengths.iter().map(|l| l.to_string()).collect::<Vec<_>>().join(",");
    let dir = temp_dir();
    let (a, b) = (dir.join("cables.csv"), dir.join("deg.csv"));
    let out = swabplan(&["plan", s, "--from-cables", &text, "--to", GOAL, "--out", a.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let (_, rows) = read_csv(&a);
    for (got, want) in rows[0][1..5].iter().zip([0.6, 0.0, 0.6, 0.0]) {
        assert!((got - want).abs() < 1e-6, "{:?}", &rows[0]);
    }
    let deg = |v: f64| v.to_degrees().to_string();
    let from = [deg(0.6), "0".into(), deg(0.6), "0".into()].join(",");
    let to = [deg(-0.6), "0".into(), deg(-0.6), "0".into()].join(",");
    let out = swabplan(&["plan", s, "--from", &from, "--to", &to, "--deg", "--out", b.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    // Inconsistent cable lengths: no configuration has them.
    let mut bad = lengths.clone();
    bad[0] += 3.0;
    let text = bad.iter().map(|l| l.to_string()).collect::<Vec<_>>().join(",");
    let out = swabplan(&["plan", s, "--from-cables", &text, "--to", GOAL]);
    assert_eq!(out.status.code(), Some(3), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn clinic_park_to_the_front_of_the_mouth_with_the_swab() {
    // The tool on the corridor axis, the swab tip 30 mm before the mouth centre (see
    // planner::pipeline::mouth_approach): the straight robot at stage 70, per the scene's notes.
    let out_file = temp_dir().join("clinic.csv");
    let scene = planner::scene::load_scene(Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/clinic.yaml")).unwrap();
    let region = planner::pipeline::mouth_approach(&scene, 30.0);
    let (p, u) = (region.position, region.axis.unwrap());
    let to = format!("{},{},{},{},{},{}", p.x, p.y, p.z, u.x, u.y, u.z);
    let args = [
        "plan",
        "scenes/clinic.yaml",
        "--from-start",
        "--to-tool",
        &to,
        "--attached",
        "--out",
        out_file.to_str().unwrap(),
    ];
    let out = swabplan(&args);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let v = json(&out);
    let goal: Vec<f64> = v["goal"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    assert!(goal[..4].iter().all(|a| a.abs() < 0.02) && (goal[4] - 70.0).abs() < 1.5, "{v}");
    let (header, rows) = read_csv(&out_file);
    assert_eq!(header.last().unwrap(), "stage");
    assert!((rows.last().unwrap().last().unwrap() - goal[4]).abs() < 1e-9);
    // The stage's own limit (40 mm/s) holds on the samples.
    for w in rows.windows(2) {
        let v = (w[1].last().unwrap() - w[0].last().unwrap()) / (w[1][0] - w[0][0]);
        assert!(v.abs() <= 40.0 * (1.0 + 1e-6), "{v}");
    }
}

#[test]
fn prm_roadmap_is_saved_and_reused() {
    let ball = ball_scene();
    let s = ball.to_str().unwrap();
    let dir = temp_dir();
    let roadmap = dir.join("roadmap.json");
    let _ = std::fs::remove_file(&roadmap);
    let (a, b) = (dir.join("prm-a.csv"), dir.join("prm-b.csv"));
    for file in [&a, &b] {
        let out = swabplan(&[
            "plan",
            s,
            "--from",
            START,
            "--to",
            GOAL,
            "--planner",
            "prm",
            "--roadmap",
            roadmap.to_str().unwrap(),
            "--out",
            file.to_str().unwrap(),
        ]);
        assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
        assert_eq!(json(&out)["planner"], "prm");
        assert!(roadmap.exists());
    }
    let text = std::fs::read_to_string(&roadmap).unwrap();
    assert!(text.contains("swabplan-roadmap"));
}

#[test]
fn bench_prints_a_table_and_json() {
    let out = swabplan(&["bench", "scenes/clinic.yaml", "--queries", "1", "--seeds", "2", "--json"]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    let rows: Vec<serde_json::Value> = text.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(rows.len(), 4, "one object per planner, then one per query");
    assert_eq!(rows[3]["query"], "park-to-mouth");
    assert_eq!(rows[3]["solved"], 6);
    assert_eq!(rows[3]["expect"], serde_json::Value::Null, "the fixed set states no expectation");
    for r in &rows[..3] {
        assert_eq!(r["schema_version"], tasks::SCHEMA_VERSION);
        assert_eq!(r["success_rate"], 1.0);
        assert_eq!(r["runs"], 2);
    }
    let out = swabplan(&["bench", "scenes/clinic.yaml", "--queries", "1", "--seeds", "1"]);
    assert_eq!(out.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&out.stdout).contains("rrt-connect"));
}

#[test]
fn the_plan_around_the_ball_passes_the_independent_validator() {
    // The planner's schedule, checked by `swabplan validate` (kinematics, limits and the
    // certified clearance of every row-to-row motion, none of the planner's own code).
    let out_file = temp_dir().join("validated.csv");
    let out = plan_to(&out_file, "3");
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let scene = ball_scene();
    let check = swabplan(&["validate", scene.to_str().unwrap(), out_file.to_str().unwrap(), "--json"]);
    assert_eq!(check.status.code(), Some(0), "{}", String::from_utf8_lossy(&check.stdout));
    let v = json(&check);
    assert_eq!(v["valid"], true);
    assert!(v["violations"].as_array().unwrap().is_empty());
    // And the same schedule is not valid in a scene where the ball sits on its path.
    let blocked = scene_with_ball_on_the_way();
    let check = swabplan(&["validate", blocked.to_str().unwrap(), out_file.to_str().unwrap(), "--json"]);
    assert_eq!(check.status.code(), Some(3), "{}", String::from_utf8_lossy(&check.stdout));
}

/// A big ball around the straight tool position, which every motion from START to GOAL passes
/// near: the schedule planned around the small ball must hit it.
fn scene_with_ball_on_the_way() -> PathBuf {
    scene("ball-big", &["{ name: ball, pose: { position: [0, 0, 275] }, shape: { sphere: { radius: 60 } } }".into()])
}
