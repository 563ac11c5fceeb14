//! Time scaling on the cruciform robot (scenes/robots/cruciform.yaml): every cable's speed and
//! acceleration, the stage's, and the tip speed cap in a zone, verified independently by finite
//! differences of the resampled trajectory's cable lengths (kinematics::cable_map::cable_lengths).
//!
//! Tolerance: the time scaling promises its limits as measured by the differences of its samples
//! at its period (and so at integer multiples of it, whose differences are averages of those),
//! with the robot at rest before and after. Recomputing them here differs only by rounding, so
//! the tolerance is 1e-6 relative.

use kinematics::cable_map::cable_lengths;
use kinematics::forward::{base_from_tip, lever_arms};
use kinematics::{load_robot, Robot};
use nalgebra::{Isometry3, Point3, Vector3};
use planner::space::{Config, PlanningSpace};
use planner::timing::{
    evaluate, time_scale, BodySpeedLimit, DriveLimit, StageLimits, TimingError, TimingLimits, TimingSettings,
    TipSpeedLimit, Trajectory,
};

const TOL: f64 = 1e-6;

fn robot() -> Robot {
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/robots/cruciform.yaml");
    load_robot(&file).expect("robot file")
}

fn space(robot: &Robot, stage: bool) -> PlanningSpace {
    let limit = 85f64.to_radians();
    let mut s = PlanningSpace { lower: vec![-limit; 4], upper: vec![limit; 4], weights: lever_arms(robot, 150.0) };
    if stage {
        s.lower.push(0.0);
        s.upper.push(100.0);
        s.weights.push(1.0);
    }
    s
}

/// A path with sharp corners (unsmoothed) through the angle space.
fn corner_path() -> Vec<Config> {
    vec![
        vec![0.0, 0.0, 0.0, 0.0],
        vec![0.4, -0.2, 0.3, 0.1],
        vec![0.1, 0.5, -0.4, 0.6],
        vec![-0.5, 0.2, 0.2, -0.3],
        vec![-0.2, -0.4, 0.6, 0.2],
    ]
}

/// A smooth curve through the angle space, densely sampled (like smoothed knots).
fn curve_path() -> Vec<Config> {
    (0..=60)
        .map(|k| {
            let t = k as f64 / 60.0 * std::f64::consts::PI;
            vec![0.5 * t.sin(), 0.4 * (1.0 - t.cos()), -0.3 * (2.0 * t).sin(), 0.2 * t]
        })
        .collect()
}

/// Finite differences of `series` (one value per sample) at spacing `dt`, with rest outside:
/// (rates on intervals, accelerations at samples).
fn differences(series: &[f64], dt: f64) -> (Vec<f64>, Vec<f64>) {
    let v: Vec<f64> = series.windows(2).map(|w| (w[1] - w[0]) / dt).collect();
    let mut padded = vec![0.0];
    padded.extend(&v);
    padded.push(0.0);
    let a = padded.windows(2).map(|w| (w[1] - w[0]) / dt).collect();
    (v, a)
}

/// Checks every cable of `traj` resampled at `dt` (a multiple of the period) independently.
/// When the duration is not a whole number of `dt`, the last interval is shorter: its rate is
/// still an average of the period's rates and is checked, the accelerations next to it are not
/// (their uneven differences are not what a controller at `dt` would run).
fn check_cables(robot: &Robot, traj: &Trajectory, dt: f64, angles_of: impl Fn(&[f64]) -> Vec<f64>) -> (f64, f64) {
    let resampled = traj.resample(dt).expect("resample");
    let n = resampled.times.len();
    let h: Vec<f64> = resampled.times.windows(2).map(|w| w[1] - w[0]).collect();
    let uneven_end = (h[h.len() - 1] - dt).abs() > 1e-9;
    for w in &h[..h.len() - 1] {
        assert!((w - dt).abs() < 1e-9, "uneven sample spacing {w}");
    }
    let lengths: Vec<Vec<f64>> =
        resampled.configs.iter().map(|q| cable_lengths(robot, &angles_of(q)).unwrap()).collect();
    let (mut peak_v, mut peak_a) = (0.0f64, 0.0f64);
    for (c, cable) in robot.cables().iter().enumerate() {
        let drive = cable.drive.expect("drive");
        let series: Vec<f64> = lengths.iter().map(|l| l[c]).collect();
        let v: Vec<f64> = series.windows(2).zip(&h).map(|(w, h)| (w[1] - w[0]) / h).collect();
        for (k, v) in v.iter().enumerate() {
            assert!(v.abs() <= drive.max_speed * (1.0 + TOL), "cable {} speed {v} at sample {k}/{n}", cable.name);
            peak_v = peak_v.max(v.abs() / drive.max_speed);
        }
        let checked = if uneven_end { n - 2 } else { n };
        let (_, a) = differences(&series[..checked], dt);
        let a = if uneven_end { &a[..a.len() - 1] } else { &a[..] };
        for (k, a) in a.iter().enumerate() {
            assert!(a.abs() <= drive.max_accel * (1.0 + TOL), "cable {} accel {a} at sample {k}/{n}", cable.name);
            peak_a = peak_a.max(a.abs() / drive.max_accel);
        }
        // At rest at both ends: the first and last steps are at most a_max·dt of speed.
        assert!(v[0].abs() <= drive.max_accel * dt * (1.0 + TOL));
        assert!(v[v.len() - 1].abs() <= drive.max_accel * h[h.len() - 1] * (1.0 + TOL));
    }
    (peak_v, peak_a)
}

#[test]
fn cable_limits_hold_on_a_path_with_sharp_corners() {
    let robot = robot();
    let space = space(&robot, false);
    let limits = TimingLimits::from_robot(&robot).expect("limits");
    let path = corner_path();
    let out = time_scale(&space, &path, &limits, &TimingSettings::default()).expect("timing");
    let traj = &out.trajectory;
    assert_eq!(traj.configs.first(), path.first());
    assert_eq!(traj.configs.last(), path.last());
    let (pv, pa) = check_cables(&robot, traj, 0.01, |q| q.to_vec());
    check_cables(&robot, traj, 0.02, |q| q.to_vec());
    // Not needlessly slow: some cable uses most of a limit.
    assert!(pv.max(pa) > 0.8, "peak use {pv} / {pa}");
    let report = &out.report;
    assert!(report.worst_ratio() <= 1.0 + 1e-9);
    let peak = report.peak_cable_speed.as_ref().expect("cable peak");
    assert!(robot.cables().iter().any(|c| c.name == peak.name));
    assert!((report.duration - traj.duration()).abs() < 1e-12 && report.duration > 0.0);
    eprintln!(
        "corners: {:.3} s, {} nodes, {} repairs, stretch {:.3}, peak speed {:.2}/{:.0} ({}), accel {:.1}/{:.0} ({})",
        report.duration,
        out.grid_nodes,
        out.repairs,
        out.stretch,
        peak.value,
        peak.limit,
        peak.name,
        report.peak_cable_accel.as_ref().map_or(0.0, |p| p.value),
        report.peak_cable_accel.as_ref().map_or(0.0, |p| p.limit),
        report.peak_cable_accel.as_ref().map_or("", |p| &p.name)
    );
}

#[test]
fn cable_limits_hold_on_a_smooth_dense_path() {
    let robot = robot();
    let space = space(&robot, false);
    let limits = TimingLimits::from_robot(&robot).expect("limits");
    let out = time_scale(&space, &curve_path(), &limits, &TimingSettings::default()).expect("timing");
    let (pv, pa) = check_cables(&robot, &out.trajectory, 0.01, |q| q.to_vec());
    assert!(pv.max(pa) > 0.8, "peak use {pv} / {pa}");
    eprintln!("curve: {:.3} s, {} repairs, stretch {:.3}", out.report.duration, out.repairs, out.stretch);
}

#[test]
fn stage_limits_hold() {
    let robot = robot();
    let space = space(&robot, true);
    let stage = StageLimits { index: 4, limit: DriveLimit { max_speed: 8.0, max_accel: 40.0 }, axis: Vector3::z() };
    let limits = TimingLimits::from_robot(&robot).expect("limits").with_stage(stage);
    let path: Vec<Config> = corner_path()
        .into_iter()
        .enumerate()
        .map(|(k, mut q)| {
            q.push(10.0 * k as f64);
            q
        })
        .collect();
    let out = time_scale(&space, &path, &limits, &TimingSettings::default()).expect("timing");
    let traj = &out.trajectory;
    check_cables(&robot, traj, 0.01, |q| q[..4].to_vec());
    let series: Vec<f64> = traj.configs.iter().map(|q| q[4]).collect();
    let (v, a) = differences(&series, 0.01);
    assert!(v.iter().all(|v| v.abs() <= 8.0 * (1.0 + TOL)));
    assert!(a.iter().all(|a| a.abs() <= 40.0 * (1.0 + TOL)));
    let peak = out.report.peak_stage_speed.as_ref().expect("stage peak");
    assert!(peak.value <= 8.0 * (1.0 + TOL) && peak.name == "stage");
}

#[test]
fn tip_speed_cap_holds_inside_the_zone() {
    let robot = robot();
    let space = space(&robot, false);
    let tool = *robot.tip_from_tool().expect("tool");
    // The swab's end 150 mm beyond the suction cup along the tool axis.
    let tip_from_point = tool * Isometry3::translation(0.0, 0.0, 150.0);
    let point = |q: &[f64]| (base_from_tip(&robot, q).unwrap() * tip_from_point).translation.vector;
    let path = curve_path();
    // A "mouth" zone: the half-space beyond the middle of the path's x range.
    let xs: Vec<f64> = path.iter().map(|q| point(q).x).collect();
    let x_mid =
        0.5 * (xs.iter().cloned().fold(f64::INFINITY, f64::min) + xs.iter().cloned().fold(f64::NEG_INFINITY, f64::max));
    let cap = 5.0;
    let zone = move |p: &Point3<f64>, _: &[f64]| (p.x > x_mid).then_some(cap);
    let tip = TipSpeedLimit { tip_from_point, world_from_base: Isometry3::identity(), zone_cap: &zone };
    let free = TimingLimits::from_robot(&robot).expect("limits");
    let capped = free.clone().with_tip(tip);
    let settings = TimingSettings::default();
    let fast = time_scale(&space, &path, &free, &settings).expect("free");
    let slow = time_scale(&space, &path, &capped, &settings).expect("capped");
    assert!(slow.report.duration > fast.report.duration);
    let traj = &slow.trajectory;
    let mut inside = 0;
    for (k, w) in traj.configs.windows(2).enumerate() {
        let (a, b) = (point(&w[0]), point(&w[1]));
        if a.x > x_mid || b.x > x_mid {
            inside += 1;
            let speed = (b - a).norm() / (traj.times[k + 1] - traj.times[k]);
            assert!(speed <= cap * (1.0 + TOL), "tip speed {speed} in the zone at sample {k}");
        }
    }
    assert!(inside > 10, "the path should spend time in the zone");
    let peak = slow.report.peak_tip_speed_in_zones.as_ref().expect("tip peak");
    assert!(peak.value <= cap * (1.0 + TOL) && peak.value > 0.8 * cap, "tip peak {}", peak.value);
    check_cables(&robot, traj, 0.01, |q| q.to_vec());
    // The report of the free trajectory, evaluated against the capped limits, shows the excess.
    let excess = evaluate(&fast.trajectory, &capped).expect("evaluate");
    assert!(excess.peak_tip_speed_in_zones.expect("in zone").ratio() > 1.0);
}

/// The body cap (the speed of every point of a capsule fixed to the tip, as near the face),
/// checked on points sampled over the capsule's surface, not with the bound the time scaling
/// uses.
#[test]
fn body_speed_cap_holds_for_every_point_of_the_body() {
    let robot = robot();
    let space = space(&robot, false);
    let tool = *robot.tip_from_tool().expect("tool");
    let (a, b, r) = (tool * Point3::origin(), tool * Point3::new(0.0, 0.0, 150.0), 2.0);
    let far = |q: &[f64]| base_from_tip(&robot, q).unwrap() * b;
    let path = curve_path();
    let xs: Vec<f64> = path.iter().map(|q| far(q).x).collect();
    let x_mid =
        0.5 * (xs.iter().cloned().fold(f64::INFINITY, f64::min) + xs.iter().cloned().fold(f64::NEG_INFINITY, f64::max));
    let cap = 6.0;
    let body_cap = move |q: &[f64]| (far(q).x > x_mid).then_some(cap);
    let free = TimingLimits::from_robot(&robot).expect("limits");
    let capped = free.clone().with_body(BodySpeedLimit {
        capsules: vec![(a, b, r)],
        world_from_base: Isometry3::identity(),
        cap: &body_cap,
        floor: 1.0,
        bands: None,
    });
    let settings = TimingSettings::default();
    let fast = time_scale(&space, &path, &free, &settings).expect("free");
    let slow = time_scale(&space, &path, &capped, &settings).expect("capped");
    assert!(slow.report.duration > fast.report.duration);
    // Surface points: rings along the axis and the two end caps' poles.
    let mut points = Vec::new();
    for i in 0..=30 {
        let z = f64::from(i) / 30.0;
        for j in 0..24 {
            let phi = f64::from(j) * std::f64::consts::TAU / 24.0;
            let axis = a + (b - a) * z;
            points.push(axis + tool.rotation * Vector3::new(r * phi.cos(), r * phi.sin(), 0.0));
        }
    }
    points.push(a - (b - a).normalize() * r);
    points.push(b + (b - a).normalize() * r);
    let traj = &slow.trajectory;
    let mut capped_intervals = 0;
    let mut fastest: f64 = 0.0;
    for (k, w) in traj.configs.windows(2).enumerate() {
        if !(far(&w[0]).x > x_mid || far(&w[1]).x > x_mid) {
            continue;
        }
        capped_intervals += 1;
        let (t0, t1) = (base_from_tip(&robot, &w[0]).unwrap(), base_from_tip(&robot, &w[1]).unwrap());
        let h = traj.times[k + 1] - traj.times[k];
        for p in &points {
            let speed = ((t1 * p) - (t0 * p)).norm() / h;
            fastest = fastest.max(speed);
            assert!(speed <= cap * (1.0 + TOL), "a body point at {speed} mm/s in interval {k}");
        }
    }
    assert!(capped_intervals > 10, "the path should spend time capped");
    assert!(fastest > 0.8 * cap, "the cap should bind: fastest point {fastest}");
    let peak = slow.report.peak_body_speed.as_ref().expect("body peak");
    assert!(peak.value <= cap * (1.0 + TOL), "body peak {}", peak.value);
    let excess = evaluate(&fast.trajectory, &capped).expect("evaluate");
    assert!(excess.peak_body_speed.expect("capped").ratio() > 1.0);
}

#[test]
fn time_scaling_is_deterministic() {
    let robot = robot();
    let space = space(&robot, false);
    let limits = TimingLimits::from_robot(&robot).expect("limits");
    let a = time_scale(&space, &corner_path(), &limits, &TimingSettings::default()).expect("a");
    let b = time_scale(&space, &corner_path(), &limits, &TimingSettings::default()).expect("b");
    assert_eq!(a, b);
}

#[test]
fn degenerate_and_bad_input() {
    let robot = robot();
    let space = space(&robot, false);
    let limits = TimingLimits::from_robot(&robot).expect("limits");
    let settings = TimingSettings::default();
    let still = vec![vec![0.1, 0.2, 0.3, 0.4]; 3];
    let out = time_scale(&space, &still, &limits, &settings).expect("still");
    assert_eq!(out.trajectory.times, vec![0.0]);
    assert_eq!(time_scale(&space, &[], &limits, &settings), Err(TimingError::EmptyPath));
    let bad = vec![vec![0.0; 4], vec![0.0; 5]];
    assert!(matches!(time_scale(&space, &bad, &limits, &settings), Err(TimingError::Dimension { index: 1, .. })));
    let nan = vec![vec![0.0; 4], vec![f64::NAN, 0.0, 0.0, 0.0]];
    assert!(matches!(time_scale(&space, &nan, &limits, &settings), Err(TimingError::NonFinite { index: 1 })));
    let zero_period = TimingSettings { period: 0.0, ..TimingSettings::default() };
    assert!(matches!(time_scale(&space, &corner_path(), &limits, &zero_period), Err(TimingError::BadSettings(_))));
    let no_time = TimingSettings { max_duration: 0.0, ..TimingSettings::default() };
    assert!(matches!(time_scale(&space, &corner_path(), &limits, &no_time), Err(TimingError::BadSettings(_))));
}

#[test]
fn a_motion_longer_than_max_duration_is_an_error_and_never_sampled() {
    let robot = robot();
    let space = space(&robot, false);
    let limits = TimingLimits::from_robot(&robot).expect("limits");
    let timed = time_scale(&space, &corner_path(), &limits, &TimingSettings::default()).expect("timed");
    let duration = timed.report.duration;
    assert!(duration > 0.1, "{duration}");
    let short = TimingSettings { max_duration: 0.5 * duration, ..TimingSettings::default() };
    match time_scale(&space, &corner_path(), &limits, &short) {
        Err(TimingError::TooLong { duration: d, max }) => {
            assert_eq!(max, 0.5 * duration);
            // Whichever pass ran over the bound (the first, or one after a repair) reports it.
            assert!(d > max && d <= duration, "{d} vs {duration}");
        }
        other => panic!("expected TooLong, got {other:?}"),
    }
    let ample = TimingSettings { max_duration: 2.0 * duration, ..TimingSettings::default() };
    assert_eq!(time_scale(&space, &corner_path(), &limits, &ample).expect("timed").trajectory, timed.trajectory);
}

#[test]
fn resampling_interpolates_linearly_and_ends_at_the_goal() {
    let traj =
        Trajectory::new(vec![0.0, 1.0, 2.5], vec![vec![0.0, 0.0], vec![1.0, 2.0], vec![4.0, 2.0]]).expect("trajectory");
    let r = traj.resample(0.5).expect("resample");
    assert_eq!(r.times, vec![0.0, 0.5, 1.0, 1.5, 2.0, 2.5]);
    assert_eq!(r.configs[1], vec![0.5, 1.0]);
    assert_eq!(r.configs[3], vec![2.0, 2.0]);
    assert_eq!(r.configs[5], vec![4.0, 2.0]);
    let odd = traj.resample(1.0).expect("resample");
    assert_eq!(odd.times, vec![0.0, 1.0, 2.0, 2.5]);
    assert!(Trajectory::new(vec![0.0, 0.0], vec![vec![0.0], vec![1.0]]).is_err());
    assert!(traj.resample(0.0).is_err());
}

#[test]
fn a_path_shorter_than_one_grid_step_is_timed_not_stalled() {
    // Pins the abort from the end of the grasp's lift: the lift's last hundredth of a
    // millimetre was a two-node grid, both nodes at rest, and the time scaling reported
    // "the path speed is zero at grid node 0".
    let robot = robot();
    let space = space(&robot, false);
    let limits = TimingLimits::from_robot(&robot).expect("limits");
    let path = vec![vec![0.1, 0.0, 0.0, 0.0], vec![0.1 + 1e-5, 0.0, 0.0, 0.0]];
    assert!(space.distance(&path[0], &path[1]) < TimingSettings::default().max_step);
    let out = time_scale(&space, &path, &limits, &TimingSettings::default()).expect("timed");
    assert!(out.trajectory.duration() > 0.0);
    assert_eq!(out.trajectory.configs.last(), path.last());
    check_cables(&robot, &out.trajectory, 0.01, |q| q.to_vec());
}

/// The shortest stop from a motion (`stop_along`): a stage-only straight line (the cables do
/// not move), entered at 30 mm/s. Hand-worked: braking at the planned fraction `safety` of the
/// stage's 200 mm/s² takes v0/(0.95·200) = 0.158 s over v0²/(2·0.95·200) = 2.368 mm; the samples
/// keep the start speed (first interval within a·h of it) and end at rest.
#[test]
fn a_stop_from_motion_brakes_to_rest_as_the_closed_form_says() {
    use planner::timing::stop_along;
    let robot = robot();
    let space = space(&robot, true);
    let stage = StageLimits { index: 4, limit: DriveLimit { max_speed: 40.0, max_accel: 200.0 }, axis: Vector3::z() };
    let limits = TimingLimits::from_robot(&robot).expect("limits").with_stage(stage);
    let settings = TimingSettings::default();
    let (v0, h, a) = (30.0, settings.period, 200.0 * settings.safety);
    let at = |x: f64| vec![0.0, 0.0, 0.0, 0.0, x];
    let before = at(10.0 - v0 * h);
    let path = vec![at(10.0), at(60.0)];
    let out = stop_along(&space, &path, &limits, &settings, &before).expect("a stop");
    let x: Vec<f64> = out.trajectory.configs.iter().map(|q| q[4]).collect();
    let travelled = x.last().expect("samples") - 10.0;
    let distance = v0 * v0 / (2.0 * a);
    assert!((travelled - distance).abs() < 1e-6 * distance, "stopped after {travelled} mm, closed form {distance}");
    let duration = out.trajectory.duration();
    assert!(duration >= v0 / a - 1e-12 && duration <= v0 / a + h, "{duration} s against {}", v0 / a);
    // Independently: the stage's differences with the incoming interval before the first sample.
    let mut series = vec![before[4]];
    series.extend(&x);
    let v: Vec<f64> = series.windows(2).map(|w| (w[1] - w[0]) / h).collect();
    assert!((v[0] - v0).abs() < 1e-9 && (v[1] - v0).abs() <= 200.0 * h * (1.0 + TOL), "{v:?}");
    let mut padded = v.clone();
    padded.push(0.0);
    for w in padded.windows(2) {
        assert!(((w[1] - w[0]) / h).abs() <= 200.0 * (1.0 + TOL), "{padded:?}");
        assert!(w[0] <= v0 + 1e-9 && w[0] >= -1e-12);
    }
    // A path shorter than the braking distance cannot stop: an error, not a violation.
    let short = vec![at(10.0), at(11.0)];
    let err = stop_along(&space, &short, &limits, &settings, &before).expect_err("too short");
    assert!(matches!(err, TimingError::CannotStop { .. }), "{err}");
    // From rest: nothing to stop, one sample.
    let still = stop_along(&space, &path, &limits, &settings, &at(10.0)).expect("at rest");
    assert_eq!(still.trajectory.configs, vec![at(10.0)]);
}

/// A trajectory cut while moving on the corner path, continued from its motion along the rest
/// of its own samples, both ways: traversing the rest (`time_scale_from`) and stopping as soon
/// as possible (`stop_along`). Every cable's speed and acceleration of the joined samples (the
/// original up to the cut, then the continuation), by the cable map, within the limits; the
/// stop ends at rest sooner than the original would.
#[test]
fn a_cut_trajectory_continued_from_its_motion_keeps_every_cable_limit_across_the_join() {
    use planner::timing::{stop_along, time_scale_from, Start};
    let robot = robot();
    let space = space(&robot, false);
    let limits = TimingLimits::from_robot(&robot).expect("limits");
    let settings = TimingSettings::default();
    // The original keeps 10 % of every limit spare; the continuation may use all of it (its grid
    // is the original's samples, which estimate the cable map's derivatives differently).
    let planned = TimingSettings { safety: 0.9, ..settings.clone() };
    let full = TimingSettings { safety: 1.0, ..settings.clone() };
    for (path, cut) in [(corner_path(), 0.2), (curve_path(), 0.2), (curve_path(), 0.5), (curve_path(), 0.8)] {
        let original = time_scale(&space, &path, &limits, &planned).expect("timing").trajectory;
        let n = original.configs.len();
        let cut = (cut * n as f64) as usize;
        let rest: Vec<Config> = original.configs[cut..].to_vec();
        let before = original.configs[cut - 1].clone();
        let moving = Start::Moving { before: before.clone() };
        let go_on = time_scale_from(&space, &rest, &limits, &full, &moving).expect("continued");
        let stop = stop_along(&space, &rest, &limits, &full, &before).expect("stopped");
        let remaining = original.duration() - original.times[cut];
        assert!(stop.trajectory.duration() <= remaining + 1e-9, "cut {cut}");
        assert!(stop.trajectory.duration() < go_on.trajectory.duration(), "cut {cut}");
        for continued in [go_on, stop] {
            assert_eq!(continued.trajectory.configs[0], original.configs[cut]);
            let mut joined: Vec<Config> = original.configs[..=cut].to_vec();
            joined.extend(continued.trajectory.configs[1..].iter().cloned());
            let times = (0..joined.len()).map(|k| k as f64 * settings.period).collect();
            let traj = Trajectory::new(times, joined).expect("trajectory");
            check_cables(&robot, &traj, settings.period, |q| q.to_vec());
        }
    }
}
