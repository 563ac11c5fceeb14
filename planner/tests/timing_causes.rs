//! `timing::time_by_cause` on hand-built trajectories whose binding limit is known by
//! construction: a stage-only motion at a given speed, a dwell, a cable-driven bend at a chosen
//! cable speed (the cable rate recomputed here from `cable_lengths`, not from the module).

use kinematics::cable_map::cable_lengths;
use kinematics::{load_robot, Robot};
use nalgebra::Vector3;
use planner::timing::{time_by_cause, DriveLimit, StageLimits, TimingLimits, Trajectory, AT_LIMIT};

fn robot() -> Robot {
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/robots/cruciform.yaml");
    load_robot(&file).expect("robot file")
}

const STAGE: DriveLimit = DriveLimit { max_speed: 40.0, max_accel: 200.0 };

fn limits(robot: &Robot) -> TimingLimits<'_> {
    TimingLimits::from_robot(robot).expect("cable drives").with_stage(StageLimits {
        index: 4,
        limit: STAGE,
        axis: Vector3::z(),
    })
}

/// `n` intervals of 10 ms along `f(k)`.
fn trajectory(n: usize, f: impl Fn(usize) -> Vec<f64>) -> Trajectory {
    Trajectory::new((0..=n).map(|k| k as f64 * 0.01).collect(), (0..=n).map(f).collect()).expect("trajectory")
}

#[test]
fn a_stage_motion_at_its_limit_is_stage_time_and_a_slower_one_is_ramp() {
    let robot = robot();
    let limits = limits(&robot);
    // 0.38 mm per 10 ms = 38 mm/s = 0.95 of the stage's 40 mm/s: at the limit for 50 intervals.
    let fast = trajectory(50, |k| vec![0.0, 0.0, 0.0, 0.0, 0.38 * k as f64]);
    let c = time_by_cause(&fast, &limits).expect("causes");
    assert!((c.stage_speed - 0.5).abs() < 1e-9, "{c:?}");
    assert_eq!((c.cable_speed, c.ramp, c.still), (0.0, 0.0, 0.0));
    // 20 mm/s, half the limit, below AT_LIMIT: moving, not at a limit.
    const { assert!(0.5 < AT_LIMIT) };
    let slow = trajectory(50, |k| vec![0.0, 0.0, 0.0, 0.0, 0.2 * k as f64]);
    let c = time_by_cause(&slow, &limits).expect("causes");
    assert!((c.ramp - 0.5).abs() < 1e-9 && c.stage_speed == 0.0, "{c:?}");
    assert!((c.total() - 0.5).abs() < 1e-9);
}

#[test]
fn a_dwell_is_still_and_a_bend_at_cable_speed_is_cable_time() {
    let robot = robot();
    let limits = limits(&robot);
    let dwell = trajectory(30, |_| vec![0.1, 0.0, 0.0, 0.0, 5.0]);
    let c = time_by_cause(&dwell, &limits).expect("causes");
    assert!((c.still - 0.3).abs() < 1e-9 && c.total() == c.still, "{c:?}");
    // Bend section 1 by 0.3 rad in n intervals, n chosen so that its fastest cable runs at
    // about 0.9 of the drive's limit; every interval's rate recomputed from the cable map.
    let lengths = |a: f64| cable_lengths(&robot, &[a, 0.0, 0.0, 0.0]).expect("lengths");
    let change = lengths(0.0).iter().zip(&lengths(0.3)).map(|(a, b)| (b - a).abs()).fold(0.0, f64::max);
    let max_speed = limits.cables.iter().map(|d| d.max_speed).fold(f64::INFINITY, f64::min);
    let n = (change / (0.9 * max_speed * 0.01)).round() as usize;
    assert!(n >= 5, "{n}");
    let angle = |k: usize| 0.3 * k as f64 / n as f64;
    for k in 0..n {
        let (a, b) = (lengths(angle(k)), lengths(angle(k + 1)));
        let ratio = a.iter().zip(&b).map(|(x, y)| (y - x).abs() / 0.01 / max_speed).fold(0.0, f64::max);
        assert!((AT_LIMIT..=1.0).contains(&ratio), "interval {k}: {ratio}");
    }
    let bend = trajectory(n, |k| vec![angle(k), 0.0, 0.0, 0.0, 0.0]);
    let c = time_by_cause(&bend, &limits).expect("causes");
    assert!((c.cable_speed - n as f64 * 0.01).abs() < 1e-9 && c.total() == c.cable_speed, "{c:?}");
}
