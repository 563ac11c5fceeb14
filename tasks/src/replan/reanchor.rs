//! Re-anchoring: the rest of the steps under way that live in the head's frame (`insert`,
//! `sample`, `retract`: the corridor and the strokes are placed from the head's landmarks)
//! carried along with the head's motion, instead of planned again.
//!
//! First the robot stops along the current path from its motion (the abort's stop, as a
//! hold does). Then every configuration the plan had left in those steps is moved: the swab
//! tip's point and axis (the guided paths' controlled point) go where the head's motion takes
//! them, and the configuration is solved again there by the guided paths' local solve
//! ([`crate::guided::Guide::refine`]) warm-started from the previous one's correction. The
//! stop's rest point is joined to its moved image by a motion of its own, then the rest of the
//! interrupted motion along the moved path is time-scaled again from rest to rest; every later
//! motion keeps its timing when the moved path stays within the limits with it, else runs
//! uniformly slower by what its worst limit asks (whole control periods), else is time-scaled
//! again.
//! After the last head-frame step, a motion back to where the plan went on (rest to rest,
//! time-scaled and certified like any path) joins the rest of the plan unchanged.
//!
//! Refused (the ladder goes on to retreat and retry) when the head moved more than
//! [`MAX_SHIFT_MM`] at the mouth's centre or turned more than [`MAX_TURN_DEG`], when a moved
//! pose is out of reach, or when no stop or timing is found. The caller certifies the result
//! against the reported head with the widening, like every new plan.

use nalgebra::{Isometry3, Point3};

use planner::collision::SceneCollision;
use planner::scene::task::StepKind;
use planner::scene::Scene;
use planner::space::Config;
use planner::timing::{ControlPeriod, Tick, TimingError, Trajectory};

use super::decide::Refusal;
use crate::abort::stop::{certify, plan_stop};
use crate::guided::{GuideOptions, Handle, Waypoint};
use crate::hold::{euclid, remaining_path};
use crate::sequencer::sequence::SegmentTiming;
use crate::sequencer::{join_steps, Piece, Procedure, SequenceOptions};
use crate::steps::{Context, Holding};
use kinematics::inverse::RefineOptions;

/// Largest head motion re-anchored, at the mouth's centre (mm): beyond it the strokes' start
/// poses may need another branch of the solution, which a warm start does not find.
pub const MAX_SHIFT_MM: f64 = 5.0;
/// Largest head turn re-anchored (degrees).
pub const MAX_TURN_DEG: f64 = 5.0;
/// Whether a step's motion is placed in the head's frame.
pub fn in_head_frame(kind: StepKind) -> bool {
    matches!(kind, StepKind::Insert | StepKind::Sample | StepKind::Retract)
}

/// The head's motion as the world sees it: `world_from_head_now · head_from_world_before`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct HeadMotion {
    pub moved: Isometry3<f64>,
    /// The mouth's centre before the motion (world).
    pub mouth_centre: Point3<f64>,
}

impl HeadMotion {
    pub fn new(
        world_from_head_before: &Isometry3<f64>,
        world_from_head_now: &Isometry3<f64>,
        mouth_centre: Point3<f64>,
    ) -> Self {
        Self { moved: world_from_head_now * world_from_head_before.inverse(), mouth_centre }
    }

    /// How far the mouth's centre moved (mm).
    pub fn shift_mm(&self) -> f64 {
        (self.moved * self.mouth_centre - self.mouth_centre).norm()
    }

    /// How far the head turned (degrees).
    pub fn turn_deg(&self) -> f64 {
        self.moved.rotation.angle().to_degrees()
    }
}

/// The current plan from `at_tick` with its head-frame steps re-anchored (see the module
/// documentation): a procedure whose first row is the plan's state at `at_tick` and whose time
/// 0 is that tick. `scene` and `collision` hold the reported head.
pub(crate) fn reanchor(
    scene: &Scene,
    collision: &SceneCollision,
    current: &Procedure,
    at_tick: Tick,
    motion: &HeadMotion,
    options: &SequenceOptions,
) -> Result<Procedure, Refusal> {
    let (shift_mm, turn_deg) = (motion.shift_mm(), motion.turn_deg());
    if !(shift_mm <= MAX_SHIFT_MM && turn_deg <= MAX_TURN_DEG) {
        return Err(Refusal::TooFar { shift_mm, turn_deg });
    }
    let period = current.period;
    let (index, span) =
        current.spans.iter().enumerate().find(|(_, s)| at_tick <= s.ticks.1).ok_or(Refusal::NotHeadFrame)?;
    if !in_head_frame(span.kind) || span.holding != Holding::Swab {
        return Err(Refusal::NotHeadFrame);
    }
    let (m, j) = current.motion_place(index).ok_or(Refusal::NotHeadFrame)?;
    let last = m + current.steps[m..].iter().take_while(|s| in_head_frame(s.plan.step.kind())).count() - 1;
    let internal = |what: &str, e: &dyn std::fmt::Display| Refusal::Planning(format!("re-anchoring: {what}: {e}"));
    // The local solve stops well inside the guided paths' acceptance (0.05 mm, 0.2°) instead of
    // at rounding: from the previous configuration's correction it is there in a step or two.
    let refine = RefineOptions { position_tolerance: 1e-4, axis_tolerance: 1e-6, ..options.guide.refine };
    let guide = GuideOptions { refine, ..options.guide };
    let ctx = Context::new(scene, collision, guide).map_err(|e| internal("the guide", &e))?;
    let timing = SegmentTiming { ctx: &ctx, scene, collision, options };
    let row = current.schedule.rows.get(at_tick as usize).ok_or(Refusal::NotHeadFrame)?;
    let first: Config = config_of(scene, &row.angles, row.stage);
    let origin = collision.model.state(&row.angles, row.stage.unwrap_or(scene.start_stage));
    let origin = origin.map_err(|e| internal("the state", &e))?;

    // 1. The stop along the current path.
    let stop = plan_stop(&timing, (scene, collision), (current, &current.schedule), (at_tick, period), index, &origin)
        .map_err(|e| internal("the stop", &e))?;
    let rest = timing.config(&stop.end);
    let interrupted = &current.steps[m].pieces[j];
    let old_rest = remaining_path(&current.schedule, period, (at_tick, &rest), span.ticks.1)
        .ok_or_else(|| internal("the stop", &"its rest point is not on the path"))?;

    // 2. Every configuration left in the head-frame steps, moved with the head: the rest of
    // the interrupted motion, then each later motion (each one's first sample is the previous
    // one's last, solved once).
    let mut mover = Mover::new(&ctx, scene, motion);
    let moved_rest: Vec<Config> = old_rest.iter().map(|q| mover.moved(q)).collect::<Result<_, _>>()?;
    // Over to the moved path, then along it: two motions from rest to rest, so that the corner
    // between them is a rest point (one time scaling through it would have to brake to a
    // near stop there anyway, and near a very short first segment may not converge).
    let mut over = vec![rest.clone()];
    over.extend(moved_rest.first().cloned().filter(|q| euclid(&rest, q) > 1e-9));
    let path = distinct(moved_rest);
    let holding = Holding::Swab;
    // An interrupted dwell (still, pressing say) keeps its remaining time, and its event.
    let dwell_left = (interrupted.displacement_bound_mm == 0.0 && at_tick < span.ticks.1)
        .then(|| period.seconds(span.ticks.1 - at_tick));
    let label = format!("re-anchored {}", interrupted.label);
    let mut pieces: Vec<(usize, Piece)> = Vec::new();
    let over_piece = timing
        .timed_path(&over, holding, (&label, interrupted.phase, &interrupted.allowed), None)
        .map_err(|e| internal("timing the move over to the moved path", &e))?;
    pieces.extend(over_piece.map(|p| (m, p)));
    let first_piece = timing
        .timed_path(
            &path,
            holding,
            (&label, interrupted.phase, &interrupted.allowed),
            dwell_left.map_or(interrupted.event_at_end, |_| None),
        )
        .map_err(|e| internal("timing the moved rest of the motion", &e))?;
    pieces.extend(first_piece.map(|p| (m, p)));
    if let (Some(left), Some(end)) = (dwell_left, path.last()) {
        let trajectory = Trajectory::new(vec![0.0, left], vec![end.clone(), end.clone()])
            .map_err(|e| internal("the rest of the dwell", &e))?;
        pieces.push((m, Piece { trajectory, label: label.clone(), ..interrupted.clone() }));
    }
    for (k, step) in current.steps.iter().enumerate().take(last + 1).skip(m) {
        let from = if k == m { j + 1 } else { 0 };
        for piece in step.pieces.iter().skip(from) {
            if piece.holding != holding {
                return Err(Refusal::NotHeadFrame);
            }
            let configs: Vec<Config> =
                piece.trajectory.configs.iter().map(|q| mover.moved(q)).collect::<Result<_, _>>()?;
            let kept = Trajectory::new(piece.trajectory.times.clone(), configs.clone())
                .map_err(|e| internal("a moved motion", &e))?;
            let evaluate = |t: &Trajectory| timing.evaluate(t, holding, None).map_err(|e| internal("its limits", &e));
            let report = evaluate(&kept)?;
            if piece.displacement_bound_mm == 0.0 || report.worst_ratio() <= 1.0 {
                pieces.push((k, Piece { trajectory: kept, ..piece.clone() }));
                continue;
            }
            // Slowed down as a whole first (microseconds), time-scaled again only when that is
            // not enough.
            if let Some(slow) = dilated(&kept, &report, period) {
                let report = evaluate(&slow)?;
                if report.worst_ratio() <= 1.0 {
                    pieces.push((k, Piece { trajectory: slow, ..piece.clone() }));
                    continue;
                }
            }
            let path = distinct(configs);
            let timed = timing
                .timed_path(&path, holding, (&piece.label, piece.phase, &piece.allowed), piece.event_at_end)
                .map_err(|e| internal("timing a moved motion", &e))?;
            pieces.extend(timed.map(|p| (k, p)));
        }
    }

    // 3. Back to where the plan goes on, then the rest unchanged.
    let (_, end_piece) = pieces.last().ok_or(Refusal::NotHeadFrame)?;
    let moved_end = end_piece.trajectory.configs.last().cloned().unwrap_or_else(|| rest.clone());
    let planned_end = current.steps[last].pieces.last().and_then(|p| p.trajectory.configs.last()).cloned();
    let planned_end = planned_end.ok_or(Refusal::NotHeadFrame)?;
    let back = timing
        .timed_path(
            &[moved_end, planned_end],
            end_piece.holding,
            ("back to the plan", end_piece.phase, &end_piece.allowed),
            None,
        )
        .map_err(|e| internal("the way back to the plan", &e))?;
    if let Some(b) = &back {
        if !certify(scene, collision, &timing, b) {
            return Err(Refusal::BackNotFree);
        }
    }

    pieces.extend(back.map(|b| (last, b)));

    // Where two motions join, the rows go straight from one's last interval to the next's
    // first: where that asks more than a limit, the robot rests one control period between
    // them (each motion's own timing starts and ends at rest). And it rests one at the end,
    // before the plan goes on unchanged.
    let mut before = stop.piece.as_ref().and_then(|p| p.trajectory.configs.iter().rev().nth(1)).cloned();
    for (_, piece) in pieces.iter_mut() {
        if let Some(b) = &before {
            let report = timing.evaluate(&piece.trajectory, holding, Some(b)).map_err(|e| internal("a join", &e))?;
            if report.worst_ratio() > 1.0 {
                piece.trajectory = rest_first(&piece.trajectory, period).map_err(|e| internal("a join", &e))?;
            }
        }
        before = piece.trajectory.configs.iter().rev().nth(1).cloned();
    }
    if let Some((_, piece)) = pieces.last_mut() {
        piece.trajectory = rest_last(&piece.trajectory, period).map_err(|e| internal("the end", &e))?;
    }

    let mut steps = Vec::with_capacity(current.steps.len() - m);
    for k in m..=last {
        let mut s = current.steps[k].clone();
        s.pieces = Vec::new();
        if k == m {
            s.pieces.extend(stop.piece.clone());
        }
        s.pieces.extend(pieces.iter().filter(|(i, _)| *i == k).map(|(_, p)| p.clone()));
        if !s.pieces.is_empty() {
            steps.push(s);
        }
    }
    steps.extend(current.steps[last + 1..].iter().cloned());
    let stops = stop.piece.iter().count();
    let moved = pieces.len();
    let joined =
        join_steps(scene, collision, period.as_seconds(), first, steps).map_err(|f| internal("joining", &f.error))?;

    // 4. The rows as a controller steps through them, from the stop's end to the motion back:
    // every limit, measured across the joins of the motions.
    let (Some(a), Some(b)) = (joined.spans.get(stops), joined.spans.get(stops + moved - 1)) else {
        return Err(internal("joining", &"the moved motions are missing"));
    };
    let (k0, k1) = (a.ticks.0 as usize, b.ticks.1 as usize);
    let rows = &joined.schedule.rows;
    let configs: Vec<Config> = rows[k0..=k1].iter().map(|r| config_of(scene, &r.angles, r.stage)).collect();
    let times: Vec<f64> = rows[k0..=k1].iter().map(|r| r.t - rows[k0].t).collect();
    let whole = Trajectory::new(times, configs).map_err(|e| internal("the moved rows", &e))?;
    let before = k0.checked_sub(1).map(|k| config_of(scene, &rows[k].angles, rows[k].stage));
    let report = timing.evaluate(&whole, holding, before.as_ref()).map_err(|e| internal("the moved rows", &e))?;
    if report.worst_ratio() > 1.0 + 1e-9 {
        let peaks = [
            &report.peak_cable_speed,
            &report.peak_cable_accel,
            &report.peak_stage_speed,
            &report.peak_stage_accel,
            &report.peak_tip_speed_in_zones,
            &report.peak_body_speed,
        ];
        let worst = peaks.into_iter().flatten().max_by(|x, y| x.ratio().total_cmp(&y.ratio()));
        let (name, ratio, t) = worst.map_or((String::new(), f64::NAN, 0.0), |p| (p.name.clone(), p.ratio(), p.time));
        return Err(Refusal::Limits { name, ratio, t: rows[k0].t + t });
    }
    Ok(joined)
}

/// Solves configurations moved with the head, each warm-started from the previous one's
/// correction.
struct Mover<'a> {
    ctx: &'a Context<'a>,
    scene: &'a Scene,
    motion: &'a HeadMotion,
    handle: Handle,
    correction: Vec<f64>,
    /// The last configuration moved and its image: a piece's first sample is the previous
    /// one's last, and must be the same image.
    last: Option<(Config, Config)>,
}

impl<'a> Mover<'a> {
    fn new(ctx: &'a Context<'a>, scene: &'a Scene, motion: &'a HeadMotion) -> Self {
        Self { ctx, scene, motion, handle: ctx.swab_tip(), correction: Vec::new(), last: None }
    }

    fn moved(&mut self, q: &Config) -> Result<Config, Refusal> {
        if let Some((from, to)) = &self.last {
            if from == q {
                return Ok(to.clone());
            }
        }
        let (scene, guide) = (self.scene, &self.ctx.guide);
        let dof = scene.robot.dof();
        let stage_of = |c: &[f64]| if c.len() > dof { c[dof] } else { scene.start_stage };
        let (point, axis) = guide.pose_of(&self.handle, &q[..dof], stage_of(q));
        let wp = Waypoint { point: self.motion.moved * point, axis: self.motion.moved.rotation * axis };
        let seed: Vec<f64> = if self.correction.is_empty() {
            q.clone()
        } else {
            q.iter().zip(&self.correction).map(|(a, d)| a + d).collect()
        };
        let fit = guide
            .refine(&self.handle, &wp, &seed[..dof], stage_of(&seed))
            .map_err(|e| Refusal::Planning(format!("re-anchoring: the local solve: {e}")))?;
        let options = &guide.options;
        if !(fit.position_error <= options.position_tolerance && fit.axis_error <= options.axis_tolerance) {
            return Err(Refusal::Unreachable { position_error_mm: fit.position_error });
        }
        let solved = config_of(scene, &fit.angles, Some(fit.stage));
        self.correction = solved.iter().zip(q).map(|(a, b)| a - b).collect();
        self.last = Some((q.clone(), solved.clone()));
        Ok(solved)
    }
}

/// `trajectory` (from rest to rest, samples a control period apart) run slower by the factor
/// its worst use of a limit asks for: speeds scale with `1/c`, accelerations with `1/c²`, so
/// `c = max(speed ratio, √accel ratio)`, rounded up to whole control periods; resampled at
/// the periods, linear between the samples (the straight motions the rows already are), so
/// its path and its ends are the same. `None` when it has no motion or no overused limit.
fn dilated(
    trajectory: &Trajectory,
    report: &planner::timing::TrajectoryReport,
    period: ControlPeriod,
) -> Option<Trajectory> {
    let ratio = |p: &Option<planner::timing::Peak>| p.as_ref().map_or(0.0, |p| p.ratio());
    let speed =
        [&report.peak_cable_speed, &report.peak_stage_speed, &report.peak_tip_speed_in_zones, &report.peak_body_speed]
            .into_iter()
            .map(ratio)
            .fold(0.0, f64::max);
    let accel = ratio(&report.peak_cable_accel).max(ratio(&report.peak_stage_accel));
    let c = speed.max(accel.sqrt()) * 1.01;
    let duration = trajectory.duration();
    if !(c > 1.0 && c.is_finite() && duration > 0.0) {
        return None;
    }
    let ticks = period.ceil(duration * c)?;
    let scale = duration / period.seconds(ticks);
    let (times, configs) = (&trajectory.times, &trajectory.configs);
    let mut out_t = Vec::with_capacity(ticks as usize + 1);
    let mut out_q = Vec::with_capacity(ticks as usize + 1);
    let mut j = 0;
    for k in 0..=ticks {
        let t = period.seconds(k);
        let u = if k == ticks { duration } else { t * scale };
        while j + 1 < times.len() - 1 && times[j + 1] <= u {
            j += 1;
        }
        let (t0, t1) = (times[j], times[(j + 1).min(times.len() - 1)]);
        let s = if t1 > t0 { ((u - t0) / (t1 - t0)).clamp(0.0, 1.0) } else { 0.0 };
        let (a, b) = (&configs[j], &configs[(j + 1).min(configs.len() - 1)]);
        out_t.push(t);
        out_q.push(a.iter().zip(b).map(|(x, y)| x + (y - x) * s).collect());
    }
    Trajectory::new(out_t, out_q).ok()
}

/// `trajectory` with one control period at rest before it.
fn rest_first(trajectory: &Trajectory, period: ControlPeriod) -> Result<Trajectory, TimingError> {
    let h = period.as_seconds();
    let mut times = vec![0.0];
    times.extend(trajectory.times.iter().map(|t| t + h));
    let mut configs = vec![trajectory.configs[0].clone()];
    configs.extend(trajectory.configs.iter().cloned());
    Trajectory::new(times, configs)
}

/// `trajectory` with one control period at rest after it.
fn rest_last(trajectory: &Trajectory, period: ControlPeriod) -> Result<Trajectory, TimingError> {
    let (mut times, mut configs) = (trajectory.times.clone(), trajectory.configs.clone());
    times.push(trajectory.duration() + period.as_seconds());
    configs.extend(configs.last().cloned());
    Trajectory::new(times, configs)
}

/// `configs` without consecutive repeats: the time scaling needs distinct neighbours.
fn distinct(configs: Vec<Config>) -> Vec<Config> {
    let mut path: Vec<Config> = Vec::with_capacity(configs.len());
    for q in configs {
        if path.last().is_none_or(|p| euclid(p, &q) > 1e-9) {
            path.push(q);
        }
    }
    path
}

/// The planning configuration: the angles, then the stage when the scene has one.
fn config_of(scene: &Scene, angles: &[f64], stage: Option<f64>) -> Config {
    let mut q = angles.to_vec();
    if scene.stage.is_some() {
        q.push(stage.unwrap_or(scene.start_stage));
    }
    q
}

#[cfg(test)]
mod tests {
    use super::*;
    use planner::timing::{Peak, TrajectoryReport};

    fn peak(value: f64, limit: f64) -> Option<Peak> {
        Some(Peak { value, limit, name: "c1".into(), time: 0.0 })
    }

    /// Worked by hand: 10 mm in 0.1 s (ten periods of 10 ms, 100 mm/s) against a 50 mm/s limit
    /// asks for c = 2 (× 1.01): ceil(0.1 · 2.02 / 0.01) = 21 periods, 10 mm / 0.21 s = 47.6 mm/s;
    /// the same ends, every sample on the straight path. An acceleration 4 times its limit asks
    /// for √4 = 2 as well.
    #[test]
    fn dilation_slows_by_the_worst_ratio_in_whole_periods() {
        let period = ControlPeriod::from_seconds(0.01).expect("period");
        let times: Vec<f64> = (0..=10).map(|k| period.seconds(k)).collect();
        let configs: Vec<Config> = (0..=10).map(|k| vec![f64::from(k), 0.0]).collect();
        let tr = Trajectory::new(times, configs).expect("trajectory");
        for (speed, accel) in [(peak(100.0, 50.0), None), (None, peak(400.0, 100.0))] {
            let report = TrajectoryReport {
                duration: 0.1,
                samples: 11,
                peak_cable_speed: speed,
                peak_cable_accel: accel,
                peak_stage_speed: None,
                peak_stage_accel: None,
                peak_tip_speed_in_zones: None,
                peak_body_speed: None,
            };
            let slow = dilated(&tr, &report, period).expect("slower");
            assert_eq!(slow.times.len(), 22);
            assert!((slow.duration() - 0.21).abs() < 1e-12, "{}", slow.duration());
            assert_eq!(slow.configs.first(), tr.configs.first());
            assert_eq!(slow.configs.last(), tr.configs.last());
            let fastest = slow.configs.windows(2).map(|w| (w[1][0] - w[0][0]) / 0.01).fold(0.0, f64::max);
            assert!((fastest - 10.0 / 0.21).abs() < 1e-9, "{fastest}");
            assert!(slow.configs.iter().all(|q| q[1] == 0.0));
        }
        let within = TrajectoryReport {
            duration: 0.1,
            samples: 11,
            peak_cable_speed: peak(40.0, 50.0),
            peak_cable_accel: None,
            peak_stage_speed: None,
            peak_stage_accel: None,
            peak_tip_speed_in_zones: None,
            peak_body_speed: None,
        };
        assert!(dilated(&tr, &within, period).is_none());
    }
}
