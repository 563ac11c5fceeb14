//! Task-space guided paths: a point fixed to the tool (the swab's tip end, the break point, the
//! tool's origin) follows a line in the world at small steps, its axis (the tool's z axis, the
//! swab's axis) held on a rule, solved by inverse kinematics warm-started from the previous
//! waypoint, then every consecutive pair certified by [`CollisionModel::check_motion`].
//!
//! Why not plain [`kinematics::inverse::solve_from`] at each waypoint: a point and an axis are
//! five constraints and the robot has four angles. The insertion stage is the fifth unknown.
//! So each waypoint is solved by [`kinematics::inverse::refine`] over (angles, stage), the
//! axis weighted [`AXIS_WEIGHT`], from the previous waypoint's solution; the stage then takes
//! the motion along its own direction and
//! the robot stays nearly still (in the clinic, exactly still along the corridor). Without a
//! stage the same iteration runs on the angles only; where bending cannot keep the point on
//! the line within the tolerances the path fails and says where and by how much. The start of
//! a path is found globally ([`Guide::find_pose`]): `solve_from` (tool position + axis cone) at
//! stage positions over the travel, each polished by the same iteration.
//!
//! Units: mm, rad.

use nalgebra::{Isometry3, Point3, Translation3, Unit, UnitQuaternion, Vector3};
use thiserror::Error;

use kinematics::forward;
use kinematics::inverse::{
    refine, solve_from, IkFrame, IkOptions, IkTarget, PointTarget, PrismaticBase, RefineOptions,
};
use planner::collision::{
    pair_names, AllowedContacts, CollisionError, CollisionModel, FailureReason, MotionChain, MotionOptions, State, Swab,
};

/// The controlled point: a frame fixed to the tool whose z axis is the controlled axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Handle {
    pub tool_from_point: Isometry3<f64>,
    /// What it is, for messages ("swab tip", "tool").
    pub name: &'static str,
}

impl Handle {
    /// A point `offset` mm along the tool's z axis (0: the tool's origin, the gripping face).
    pub fn along_tool(offset: f64, name: &'static str) -> Self {
        Self {
            tool_from_point: Isometry3::from_parts(Translation3::new(0.0, 0.0, offset), UnitQuaternion::identity()),
            name,
        }
    }

    /// Distance of the point from the tool's origin along the tool's z axis (mm).
    pub fn offset(&self) -> f64 {
        self.tool_from_point.translation.vector.z
    }
}

/// One target of a guided path: where the controlled point is and where its axis points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Waypoint {
    pub point: Point3<f64>,
    pub axis: Unit<Vector3<f64>>,
}

/// How the axis is held along a line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AxisRule {
    /// The same axis everywhere (the corridor's, the tube's).
    Fixed(Unit<Vector3<f64>>),
    /// From a fixed pivot through the point: a remote centre of motion, so that a swab wiping
    /// deep in the throat turns about the mouth instead of sweeping across it.
    Pivot(Point3<f64>),
}

impl AxisRule {
    fn at(&self, p: &Point3<f64>) -> Unit<Vector3<f64>> {
        match self {
            AxisRule::Fixed(a) => *a,
            AxisRule::Pivot(c) => Unit::new_normalize(p - c),
        }
    }
}

/// Waypoints every `step` mm (or closer) from `from` to `to`, both included.
pub fn line(from: Point3<f64>, to: Point3<f64>, axis: AxisRule, step: f64) -> Vec<Waypoint> {
    let n = ((to - from).norm() / step.max(1e-6)).ceil().max(1.0) as usize;
    (0..=n)
        .map(|i| {
            let p = from + (to - from) * (i as f64 / n as f64);
            Waypoint { point: p, axis: axis.at(&p) }
        })
        .collect()
}

/// Waypoints of a sphere's centre every `step` mm (or closer) from `from` to `to`, both
/// included, the axis through `pivot` and the point `radius` beyond the centre along it: the
/// swab tip's end while its end sphere slides along a line, the shaft pivoting about the mouth.
pub fn pivot_line(from: Point3<f64>, to: Point3<f64>, pivot: Point3<f64>, radius: f64, step: f64) -> Vec<Waypoint> {
    let n = ((to - from).norm() / step).ceil().max(1.0) as usize;
    (0..=n)
        .map(|i| {
            let c = from + (to - from) * (i as f64 / n as f64);
            let axis = Unit::new_normalize(c - pivot);
            Waypoint { point: c + axis.into_inner() * radius, axis }
        })
        .collect()
}

/// As [`pivot_line`] with the pivot moving evenly from `pivot_from` to `pivot_to` along the
/// line: a swab whose shaft crosses the mouth off its centre (the head moved) brought back to
/// turning about it without a jump of its axis.
pub fn pivot_line_moving(
    from: Point3<f64>,
    to: Point3<f64>,
    pivot_from: Point3<f64>,
    pivot_to: Point3<f64>,
    radius: f64,
    step: f64,
) -> Vec<Waypoint> {
    let n = ((to - from).norm() / step).ceil().max(1.0) as usize;
    (0..=n)
        .map(|i| {
            let f = i as f64 / n as f64;
            let c = from + (to - from) * f;
            let axis = Unit::new_normalize(c - (pivot_from + (pivot_to - pivot_from) * f));
            Waypoint { point: c + axis.into_inner() * radius, axis }
        })
        .collect()
}

/// Waypoints turning the axis about the fixed `point` from `from` to `to` (great circle),
/// every `step` rad or closer, both ends included.
pub fn turn(point: Point3<f64>, from: Unit<Vector3<f64>>, to: Unit<Vector3<f64>>, step: f64) -> Vec<Waypoint> {
    let angle = from.angle(&to);
    let n = (angle / step.max(1e-9)).ceil().max(1.0) as usize;
    let rot = UnitQuaternion::rotation_between(&from, &to).unwrap_or_else(UnitQuaternion::identity);
    (0..=n)
        .map(|i| {
            let r = UnitQuaternion::identity().slerp(&rot, i as f64 / n as f64);
            Waypoint { point, axis: Unit::new_normalize(r * from.into_inner()) }
        })
        .collect()
}

/// Settings of the guided paths.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GuideOptions {
    /// Largest distance between waypoints along a line (mm).
    pub step: f64,
    /// Largest axis turn between waypoints (rad).
    pub angle_step: f64,
    /// Largest accepted distance of the controlled point from its waypoint (mm).
    pub position_tolerance: f64,
    /// Largest accepted angle of the controlled axis from its waypoint's (rad).
    pub axis_tolerance: f64,
    /// Largest change of one angle between waypoints (rad): more means the solution jumped
    /// to another branch, and the straight-line motion between them would not be guided.
    pub max_angle_step: f64,
    /// Largest stage change between waypoints (mm).
    pub max_stage_step: f64,
    /// Stage positions tried by [`Guide::find_pose`] are this far apart (mm).
    pub stage_grid: f64,
    pub motion: MotionOptions,
    /// The local solve of every waypoint ([`Guide::refine`]): the kinematics crate's defaults
    /// (iterated to rounding from the warm start) with the axis weighted [`AXIS_WEIGHT`].
    pub refine: RefineOptions,
}

impl Default for GuideOptions {
    fn default() -> Self {
        Self {
            step: 1.0,
            angle_step: 1f64.to_radians(),
            // Well inside the model's 1 mm error and the 2 mm margin.
            position_tolerance: 0.05,
            axis_tolerance: 0.2f64.to_radians(),
            max_angle_step: 3f64.to_radians(),
            max_stage_step: 5.0,
            stage_grid: 5.0,
            motion: MotionOptions::default(),
            refine: RefineOptions::default().with_axis_weight(AXIS_WEIGHT),
        }
    }
}

/// Why a guided path failed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GuidedError {
    #[error("no configuration puts the {handle} at {} with its axis along {}: {why}", fmt_p(.point), fmt_v(.axis))]
    Unreachable { handle: &'static str, point: [f64; 3], axis: [f64; 3], why: String },
    #[error(
        "the path cannot be followed within {position_tolerance} mm and {axis_tolerance_deg:.2}°: at waypoint \
         {index} of {count} ({travelled:.1} mm along) the {handle} is {position_error:.2} mm off and its axis \
         {axis_error_deg:.2}° off{why}"
    )]
    OffPath {
        handle: &'static str,
        index: usize,
        count: usize,
        travelled: f64,
        position_error: f64,
        axis_error_deg: f64,
        position_tolerance: f64,
        axis_tolerance_deg: f64,
        why: String,
    },
    #[error(
        "the path jumps at waypoint {index} of {count}: {what} changes by {change:.2} between waypoints \
         (another IK branch); the motion between them would not be guided"
    )]
    Jump { index: usize, count: usize, what: String, change: f64 },
    #[error("motion {index} of {count} is not certified free: {what}")]
    NotFree { index: usize, count: usize, what: String },
    #[error(transparent)]
    Collision(#[from] CollisionError),
}

fn fmt_p(p: &[f64; 3]) -> String {
    format!("({:.1}, {:.1}, {:.1}) mm", p[0], p[1], p[2])
}

fn fmt_v(v: &[f64; 3]) -> String {
    format!("({:.3}, {:.3}, {:.3})", v[0], v[1], v[2])
}

/// What the certification of a path found.
#[derive(Debug, Clone, PartialEq)]
pub struct Certificate {
    /// Motions (consecutive pairs) certified.
    pub motions: usize,
    /// State checks made.
    pub checks: usize,
    /// Smallest clearance of the pairs that must keep the margin (mm).
    pub min_clearance: f64,
}

/// The result of one waypoint's iteration.
#[derive(Debug, Clone, PartialEq)]
pub struct PoseFit {
    pub angles: Vec<f64>,
    pub stage: f64,
    pub position_error: f64,
    pub axis_error: f64,
}

/// How many times [`Guide::follow`] may halve a stretch between two waypoints.
pub const MAX_HALVINGS: usize = 5;

/// Where on a path a waypoint is, for messages.
struct Where {
    index: usize,
    count: usize,
    travelled: f64,
}

/// Axis residual weight (mm/rad): a radian of axis weighs about as much as the reach it moves.
pub const AXIS_WEIGHT: f64 = 150.0;

/// [`Guide::find_pose`] skips stage positions closer to a miss than this fraction of the
/// miss distance.
const SKIP_FRACTION: f64 = 0.5;

/// [`Guide::find_poses`] counts two fits as one within this in every angle (rad).
pub const SAME_POSE: f64 = 0.05;

/// Guided paths in one scene's collision model.
#[derive(Debug, Clone)]
pub struct Guide<'a> {
    model: &'a CollisionModel,
    tip_from_tool: Isometry3<f64>,
    /// The scene's insertion stage, for the solver.
    stage: PrismaticBase,
    pub options: GuideOptions,
}

impl<'a> Guide<'a> {
    pub fn new(model: &'a CollisionModel, options: GuideOptions) -> Result<Self, GuidedError> {
        let tip_from_tool =
            *model.robot().tip_from_tool().ok_or(CollisionError::Kinematics(kinematics::KinematicsError::NoTool))?;
        let stage = model.config().stage;
        Ok(Self { model, tip_from_tool, stage, options })
    }

    pub fn model(&self) -> &CollisionModel {
        self.model
    }

    /// Whether the scene has a stage that moves.
    pub fn has_stage(&self) -> bool {
        let (lo, hi) = self.model.config().stage.range();
        hi > lo
    }

    /// The controlled point and axis at `angles`, `stage` (world frame).
    pub fn pose_of(&self, h: &Handle, angles: &[f64], stage: f64) -> (Point3<f64>, Unit<Vector3<f64>>) {
        let f = self.model.world_from_base_at(stage)
            * forward::base_from_tip(self.model.robot(), angles).expect("one angle per section")
            * self.tip_from_tool
            * h.tool_from_point;
        (Point3::from(f.translation.vector), Unit::new_normalize(f.rotation * Vector3::z()))
    }

    /// The controlled point's pose at `state`.
    pub fn pose_at(&self, h: &Handle, state: &State) -> (Point3<f64>, Unit<Vector3<f64>>) {
        self.pose_of(h, state.angles(), state.stage())
    }

    /// [`kinematics::inverse::refine`] over (angles, stage) from the seed toward `wp`, with
    /// the settings of [`GuideOptions::refine`]; the stage is a variable only when the scene
    /// has one that moves (else it stays at the seed's, clamped into its travel). Angles stay
    /// within their limits, the stage within its travel. The target is taken into the base
    /// frame at stage 0, where the solver works; the errors are the solver's (a rigid change
    /// of frame keeps distances and angles).
    pub fn refine(
        &self,
        h: &Handle,
        wp: &Waypoint,
        seed_angles: &[f64],
        seed_stage: f64,
    ) -> Result<PoseFit, GuidedError> {
        let base_from_world = self.model.config().world_from_base.inverse();
        let target = PointTarget {
            tip_from_point: self.tip_from_tool * h.tool_from_point,
            position: (base_from_world * wp.point).coords,
            axis: Some(Unit::new_normalize(base_from_world.rotation * wp.axis.into_inner())),
        };
        let fit = refine(self.model.robot(), &self.stage, &target, &self.options.refine, seed_angles, seed_stage)
            .map_err(|e| GuidedError::Collision(CollisionError::Kinematics(e)))?;
        Ok(PoseFit {
            position_error: fit.position_error,
            axis_error: fit.axis_error.unwrap_or(0.0),
            angles: fit.angles,
            stage: fit.stage,
        })
    }

    fn fits(&self, f: &PoseFit) -> bool {
        f.position_error <= self.options.position_tolerance && f.axis_error <= self.options.axis_tolerance
    }

    /// The warm start of [`Guide::find_pose`] alone: [`Guide::refine`] from `seed`, if it fits
    /// and `accept`s; no search (microseconds, where a search takes milliseconds).
    pub fn pose_near(
        &self,
        h: &Handle,
        wp: &Waypoint,
        seed: &State,
        accept: &dyn Fn(&State) -> bool,
    ) -> Result<Option<State>, GuidedError> {
        let direct = self.refine(h, wp, seed.angles(), seed.stage())?;
        if !self.fits(&direct) {
            return Ok(None);
        }
        let st = self.model.state(&direct.angles, direct.stage)?;
        Ok(accept(&st).then_some(st))
    }

    /// A configuration that puts the controlled point on `wp`: the warm start from `seed` when
    /// it fits and is accepted, else the first of [`Guide::find_poses`].
    pub fn find_pose(
        &self,
        h: &Handle,
        wp: &Waypoint,
        seed: &State,
        accept: &dyn Fn(&State) -> bool,
    ) -> Result<State, GuidedError> {
        // The warm start first: a guided continuation needs no search.
        if let Some(st) = self.pose_near(h, wp, seed, accept)? {
            return Ok(st);
        }
        let mut all = self.find_poses(h, wp, seed, accept)?;
        Ok(all.swap_remove(0))
    }

    /// Every distinct configuration found that puts the controlled point on `wp`, globally: IK
    /// (`solve_from`, tool position + axis cone, seeded with `seed`) at stage positions over
    /// the travel, nearest to `seed`'s stage first, each polished by [`Guide::refine`]. The
    /// fits that `accept` (say, collision-free), closest to `seed` in the angles first; two
    /// fits within [`SAME_POSE`] rad in every angle and 1 mm of stage count once. Never empty:
    /// no fit is an error.
    pub fn find_poses(
        &self,
        h: &Handle,
        wp: &Waypoint,
        seed: &State,
        accept: &dyn Fn(&State) -> bool,
    ) -> Result<Vec<State>, GuidedError> {
        let unreachable = |why: String| GuidedError::Unreachable {
            handle: h.name,
            point: [wp.point.x, wp.point.y, wp.point.z],
            axis: [wp.axis.x, wp.axis.y, wp.axis.z],
            why,
        };
        let (lo, hi) = self.model.config().stage.range();
        let mut stages = vec![seed.stage()];
        if hi > lo {
            let k = ((hi - lo) / self.options.stage_grid).ceil().max(1.0) as usize;
            stages.extend((0..=k).map(|i| lo + (hi - lo) * i as f64 / k as f64));
            stages.sort_by(|a, b| (a - seed.stage()).abs().total_cmp(&(b - seed.stage()).abs()));
        }
        let options = IkOptions { position_tolerance: 1e-3, starts: 16, ..IkOptions::default() };
        let robot = self.model.robot();
        let mut found: Vec<(f64, State)> = Vec::new();
        let (mut closest, mut rejected) = (f64::INFINITY, 0usize);
        let tool_point = wp.point - wp.axis.into_inner() * h.offset();
        // Stage positions whose IK missed the target by `distance`: the stage translates the
        // base along a unit direction, so the reachable set at stage s' is the one at s moved
        // by |s' − s|, and its distance to the target is at least distance − |s' − s|. A
        // position within half that of a miss is skipped (half: the multi-start distance is
        // an estimate, not a proven minimum). Only a search shortcut: what is returned is
        // still checked by `accept` and certified by the caller.
        let mut misses: Vec<(f64, f64)> = Vec::new();
        for &s in &stages {
            if misses.iter().any(|&(s0, d0)| (s - s0).abs() < SKIP_FRACTION * d0) {
                continue;
            }
            let base_from_world = self.model.world_from_base_at(s).inverse();
            let target = IkTarget::position((base_from_world * tool_point).coords, IkFrame::Tool)
                .with_axis(base_from_world.rotation * wp.axis.into_inner(), 2.0 * self.options.axis_tolerance);
            let angles = match solve_from(robot, &target, &options, seed.angles()) {
                Ok(sol) => sol.angles,
                Err(kinematics::KinematicsError::Unreachable { distance, best_angles, .. }) => {
                    closest = closest.min(distance);
                    misses.push((s, distance));
                    best_angles
                }
                Err(e) => return Err(GuidedError::Collision(CollisionError::Kinematics(e))),
            };
            let fit = self.refine(h, wp, &angles, s)?;
            if !self.fits(&fit) {
                closest = closest.min(fit.position_error);
                continue;
            }
            let st = self.model.state(&fit.angles, fit.stage)?;
            if !accept(&st) {
                rejected += 1;
                continue;
            }
            let score: f64 = st.angles().iter().zip(seed.angles()).map(|(a, b)| (a - b).powi(2)).sum();
            let same = |o: &State| {
                (o.stage() - st.stage()).abs() < 1.0
                    && o.angles().iter().zip(st.angles()).all(|(a, b)| (a - b).abs() < SAME_POSE)
            };
            match found.iter_mut().find(|(_, o)| same(o)) {
                Some(entry) if score < entry.0 => *entry = (score, st),
                Some(_) => {}
                None => found.push((score, st)),
            }
        }
        // Stable: equal scores keep the order of the stages tried.
        found.sort_by(|a, b| a.0.total_cmp(&b.0));
        match found.is_empty() {
            false => Ok(found.into_iter().map(|(_, st)| st).collect()),
            true if rejected > 0 => {
                Err(unreachable(format!("{rejected} configuration(s) reach it, but none is free of collision")))
            }
            true => Err(unreachable(format!(
                "out of reach{}; the closest found is {closest:.1} mm away",
                if hi > lo {
                    format!(" at every stage position in [{lo}, {hi}] mm")
                } else {
                    " without a stage".into()
                }
            ))),
        }
    }

    /// Follows `waypoints` from `start` (which must sit on the first one), one [`Guide::refine`]
    /// per waypoint warm-started from the previous solution. Where the angles or the stage
    /// would change by more than the options allow between two waypoints, the stretch is
    /// halved (up to [`MAX_HALVINGS`] times) with interpolated waypoints. Returns the states,
    /// `start` first, one per waypoint and per inserted waypoint.
    pub fn follow(&self, h: &Handle, start: &State, waypoints: &[Waypoint]) -> Result<Vec<State>, GuidedError> {
        let count = waypoints.len();
        let mut out = Vec::with_capacity(count);
        out.push(start.clone());
        let mut travelled = 0.0;
        for i in 1..count {
            travelled += (waypoints[i].point - waypoints[i - 1].point).norm();
            let at = Where { index: i + 1, count, travelled };
            self.advance(h, &waypoints[i - 1], &waypoints[i], &mut out, 0, &at)?;
        }
        Ok(out)
    }

    /// Solves from the last state of `out` to `to` (coming from `from`), halving on jumps.
    fn advance(
        &self,
        h: &Handle,
        from: &Waypoint,
        to: &Waypoint,
        out: &mut Vec<State>,
        depth: usize,
        at: &Where,
    ) -> Result<(), GuidedError> {
        let prev = out[out.len() - 1].clone();
        let fit = self.refine(h, to, prev.angles(), prev.stage())?;
        let jump = fit
            .angles
            .iter()
            .zip(prev.angles())
            .enumerate()
            .map(|(k, (a, b))| {
                (
                    format!("section {} (deg)", k + 1),
                    (a - b).abs().to_degrees(),
                    (a - b).abs() > self.options.max_angle_step,
                )
            })
            .chain(std::iter::once((
                "the stage (mm)".to_string(),
                (fit.stage - prev.stage()).abs(),
                (fit.stage - prev.stage()).abs() > self.options.max_stage_step,
            )))
            .find(|j| j.2);
        if self.fits(&fit) && jump.is_none() {
            out.push(self.model.state(&fit.angles, fit.stage)?);
            return Ok(());
        }
        if depth < MAX_HALVINGS {
            let rot = UnitQuaternion::rotation_between(&from.axis, &to.axis).unwrap_or_else(UnitQuaternion::identity);
            let mid = Waypoint {
                point: from.point + (to.point - from.point) * 0.5,
                axis: Unit::new_normalize(UnitQuaternion::identity().slerp(&rot, 0.5) * from.axis.into_inner()),
            };
            self.advance(h, from, &mid, out, depth + 1, at)?;
            return self.advance(h, &mid, to, out, depth + 1, at);
        }
        if let (true, Some((what, change, _))) = (self.fits(&fit), jump) {
            return Err(GuidedError::Jump { index: at.index, count: at.count, what, change });
        }
        // Say what held the robot back: a section at its limit, the stage at an end.
        let robot = self.model.robot();
        let (lo, hi) = self.model.config().stage.range();
        let mut why = Vec::new();
        for (k, (a, sec)) in fit.angles.iter().zip(robot.sections()).enumerate() {
            if a.abs() >= sec.limit - 1e-9 {
                why.push(format!("section {} at its limit", k + 1));
            }
        }
        if hi > lo && (fit.stage <= lo + 1e-9 || fit.stage >= hi - 1e-9) {
            why.push(format!("the stage at the end of its travel [{lo}, {hi}] mm"));
        }
        if hi <= lo {
            why.push("no insertion stage: bending alone cannot keep the point on the line".into());
        }
        let angles: Vec<String> = fit.angles.iter().map(|a| format!("{:.1}", a.to_degrees())).collect();
        why.push(format!("closest: angles [{}]°, stage {:.1} mm", angles.join(", "), fit.stage));
        Err(GuidedError::OffPath {
            handle: h.name,
            index: at.index,
            count: at.count,
            travelled: at.travelled,
            position_error: fit.position_error,
            axis_error_deg: fit.axis_error.to_degrees(),
            position_tolerance: self.options.position_tolerance,
            axis_tolerance_deg: self.options.axis_tolerance.to_degrees(),
            why: if why.is_empty() { String::new() } else { format!(" ({})", why.join("; ")) },
        })
    }

    /// Certifies every consecutive pair of `states` with the certified motion check.
    pub fn certify(
        &self,
        states: &[State],
        attached: Option<&Swab>,
        allowed: &AllowedContacts,
    ) -> Result<Certificate, GuidedError> {
        let count = states.len().saturating_sub(1);
        let mut cert = Certificate { motions: count, checks: 0, min_clearance: f64::INFINITY };
        // Consecutive motions share their states: each state's clearance is computed once.
        let mut chain = MotionChain::new(self.model, attached, allowed, self.options.motion);
        for (i, w) in states.windows(2).enumerate() {
            let m = chain.check(&w[0], &w[1]);
            cert.checks += m.checks;
            cert.min_clearance = cert.min_clearance.min(m.min_clearance);
            if !m.free {
                let what = match &m.failure {
                    Some(f) => {
                        let pair = f.pair.as_ref().map(|p| {
                            let [a, b] = pair_names(p);
                            format!("{a} vs {b}")
                        });
                        let c = f.clearance.as_ref();
                        let kind = match f.reason {
                            FailureReason::Collision => "collision",
                            FailureReason::Allowance => "pressed deeper than allowed",
                            FailureReason::Margin => "closer than the margin",
                            FailureReason::Unproven => {
                                "not proven free within the check budget, its tightest state checked"
                            }
                        };
                        let detail = match (f.reason, c) {
                            (FailureReason::Allowance, Some(c)) => {
                                format!(", {:.2} mm beyond the allowance", -c.allowed_slack)
                            }
                            (_, Some(c)) => {
                                format!(", clearance {:.2} mm (margin {} mm)", c.distance, allowed.margin())
                            }
                            _ => String::new(),
                        };
                        format!(
                            "{kind}{} at t = {:.3}{detail}",
                            pair.map(|p| format!(" ({p})")).unwrap_or_default(),
                            f.t
                        )
                    }
                    None => "unknown failure".into(),
                };
                return Err(GuidedError::NotFree { index: i + 1, count, what });
            }
        }
        Ok(cert)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// With one pivot the moving line is the plain one, to the bit; with two, its first
    /// waypoint's axis passes through the first pivot and its last through the second (each
    /// end-sphere centre, the point less the radius along the axis, on the line from its pivot).
    #[test]
    fn a_moving_pivot_starts_and_ends_on_its_pivots() {
        let (from, to) = (Point3::new(90.0, 3.0, -2.0), Point3::new(80.0, -4.0, 5.0));
        let (a, b) = (Point3::new(0.0, 0.0, 0.0), Point3::new(1.5, -2.0, 0.7));
        let plain = pivot_line(from, to, a, 1.5, 0.5);
        let moving = pivot_line_moving(from, to, a, a, 1.5, 0.5);
        assert_eq!(plain.len(), moving.len());
        for (p, m) in plain.iter().zip(&moving) {
            assert_eq!((p.point, p.axis), (m.point, m.axis));
        }
        let moving = pivot_line_moving(from, to, a, b, 1.5, 0.5);
        let through = |w: &Waypoint, pivot: Point3<f64>| {
            let centre = w.point - w.axis.into_inner() * 1.5;
            (centre - pivot).normalize().cross(&w.axis).norm()
        };
        let (first, last) = (&moving[0], &moving[moving.len() - 1]);
        assert!(through(first, a) < 1e-12 && through(last, b) < 1e-12);
        assert!(through(first, b) > 1e-3, "the ends differ");
        assert!((first.point - first.axis.into_inner() * 1.5 - from).norm() < 1e-12);
    }
}
