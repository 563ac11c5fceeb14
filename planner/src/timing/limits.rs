//! What the time scaling must respect: each cable drive's speed and acceleration, the insertion
//! stage's, a speed cap for a point fixed to the tip inside named zones, and a speed cap on a
//! body fixed to the tip (`super::body`).

use kinematics::forward::base_from_tip;
use kinematics::Robot;
use nalgebra::{Isometry3, Point3, Vector3};

use super::body::{capsule_displacement, BodySpeedLimit};
use super::TimingError;

/// Default speed cap of the swab tip inside the mouth (mm/s).
pub const DEFAULT_MOUTH_TIP_SPEED: f64 = 20.0;

/// Speed and acceleration limit of one drive (a cable's motor or the stage).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveLimit {
    /// mm/s.
    pub max_speed: f64,
    /// mm/s².
    pub max_accel: f64,
}

impl DriveLimit {
    fn check(&self, what: &str) -> Result<(), TimingError> {
        let ok = |v: f64| v.is_finite() && v > 0.0;
        if ok(self.max_speed) && ok(self.max_accel) {
            Ok(())
        } else {
            Err(TimingError::BadLimit(format!("{what}: speed and acceleration limits must be positive and finite")))
        }
    }
}

/// The insertion stage: which coordinate of a configuration it is, its drive limits, and the
/// direction (world frame, unit) in which a positive stage motion moves the robot's base.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StageLimits {
    pub index: usize,
    pub limit: DriveLimit,
    pub axis: Vector3<f64>,
}

/// Speed cap in zones: the callback gets the point's world position (mm) and the configuration and
/// returns the cap (mm/s) when the point is in a capped zone, `None` elsewhere.
pub type ZoneCap<'a> = &'a (dyn Fn(&Point3<f64>, &[f64]) -> Option<f64> + Sync);

/// A point fixed to the tip (e.g. the swab's end) whose speed is capped inside zones.
#[derive(Clone, Copy)]
pub struct TipSpeedLimit<'a> {
    /// The point's frame in the tip frame (only its origin matters).
    pub tip_from_point: Isometry3<f64>,
    /// The robot's base frame in the world at stage position 0.
    pub world_from_base: Isometry3<f64>,
    pub zone_cap: ZoneCap<'a>,
}

impl std::fmt::Debug for TipSpeedLimit<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("TipSpeedLimit")
            .field("tip_from_point", &self.tip_from_point)
            .field("world_from_base", &self.world_from_base)
            .finish_non_exhaustive()
    }
}

/// Everything the time scaling respects.
#[derive(Debug, Clone)]
pub struct TimingLimits<'a> {
    pub robot: &'a Robot,
    /// One per cable, in the robot's cable order.
    pub cables: Vec<DriveLimit>,
    pub stage: Option<StageLimits>,
    pub tip: Option<TipSpeedLimit<'a>>,
    pub body: Option<BodySpeedLimit<'a>>,
}

impl<'a> TimingLimits<'a> {
    /// Cable limits from the robot's drives; no stage, no tip cap. Fails when a cable has no
    /// drive or a non-positive limit.
    pub fn from_robot(robot: &'a Robot) -> Result<Self, TimingError> {
        let cables = robot
            .cables()
            .iter()
            .map(|c| {
                let drive = c.drive.ok_or_else(|| TimingError::NoDrive { cable: c.name.clone() })?;
                let limit = DriveLimit { max_speed: drive.max_speed, max_accel: drive.max_accel };
                limit.check(&format!("cable {}", c.name))?;
                Ok(limit)
            })
            .collect::<Result<Vec<_>, TimingError>>()?;
        Ok(Self { robot, cables, stage: None, tip: None, body: None })
    }

    /// With an insertion stage.
    pub fn with_stage(mut self, stage: StageLimits) -> Self {
        self.stage = Some(stage);
        self
    }

    /// With a tip speed cap in zones.
    pub fn with_tip(mut self, tip: TipSpeedLimit<'a>) -> Self {
        self.tip = Some(tip);
        self
    }

    /// With a speed cap on a body fixed to the tip.
    pub fn with_body(mut self, body: BodySpeedLimit<'a>) -> Self {
        self.body = Some(body);
        self
    }

    /// Length of a configuration: the robot's angles plus the stage if any.
    pub fn config_len(&self) -> usize {
        self.robot.dof() + usize::from(self.stage.is_some())
    }

    /// Checks the limits against the robot and themselves.
    pub fn validate(&self) -> Result<(), TimingError> {
        if self.cables.len() != self.robot.cables().len() {
            return Err(TimingError::BadLimit(format!(
                "{} cable limits for {} cables",
                self.cables.len(),
                self.robot.cables().len()
            )));
        }
        for (limit, cable) in self.cables.iter().zip(self.robot.cables()) {
            limit.check(&format!("cable {}", cable.name))?;
        }
        if let Some(stage) = &self.stage {
            stage.limit.check("stage")?;
            if stage.index >= self.config_len() {
                return Err(TimingError::BadLimit(format!("stage index {} beyond the configuration", stage.index)));
            }
            let norm = stage.axis.norm();
            if !(norm.is_finite() && (norm - 1.0).abs() < 1e-6) {
                return Err(TimingError::BadLimit("stage axis must be a unit vector".into()));
            }
        }
        Ok(())
    }

    /// The bending angles of a configuration (every coordinate but the stage).
    pub(crate) fn angles(&self, q: &[f64], out: &mut Vec<f64>) {
        out.clear();
        let skip = self.stage.map(|s| s.index);
        out.extend(q.iter().enumerate().filter(|(j, _)| Some(*j) != skip).map(|(_, v)| *v));
    }

    /// Number of drive channels: the cables, then the stage.
    pub(crate) fn channel_count(&self) -> usize {
        self.cables.len() + usize::from(self.stage.is_some())
    }

    /// Limit and name of channel `c`.
    pub(crate) fn channel(&self, c: usize) -> (DriveLimit, String) {
        match self.cables.get(c) {
            Some(limit) => (*limit, self.robot.cables()[c].name.clone()),
            None => {
                (self.stage.map(|s| s.limit).unwrap_or(DriveLimit { max_speed: 1.0, max_accel: 1.0 }), "stage".into())
            }
        }
    }

    /// Values of every channel at `q`: cable lengths (mm), then the stage position (mm).
    pub(crate) fn channel_values(
        &self,
        q: &[f64],
        angles: &mut Vec<f64>,
        out: &mut Vec<f64>,
    ) -> Result<(), TimingError> {
        self.angles(q, angles);
        kinematics::cable_map::cable_lengths_into(self.robot, angles, out)?;
        if let Some(stage) = &self.stage {
            out.push(q[stage.index]);
        }
        Ok(())
    }
}

impl TimingLimits<'_> {
    /// The world pose of the tip frame at `q` (None when there is no body limit) and the capped
    /// point's world position and cap (None when there is no tip limit): one forward kinematics
    /// for both, which the time scaling needs at every grid node and sample.
    pub(crate) fn poses(
        &self,
        q: &[f64],
        angles: &mut Vec<f64>,
    ) -> Result<(Option<Isometry3<f64>>, Option<TipPoint>), TimingError> {
        if self.body.is_none() && self.tip.is_none() {
            return Ok((None, None));
        }
        self.angles(q, angles);
        let base_from_tip = base_from_tip(self.robot, angles)?;
        let stage = self.stage.map_or(Vector3::zeros(), |s| s.axis * q[s.index]);
        let body =
            self.body.as_ref().map(|body| nalgebra::Translation3::from(stage) * body.world_from_base * base_from_tip);
        let tip = self.tip.as_ref().map(|tip| {
            let base = (base_from_tip * tip.tip_from_point).translation.vector;
            let p = tip.world_from_base * Point3::from(base) + stage;
            (p, (tip.zone_cap)(&p, q))
        });
        Ok((body, tip))
    }

    /// The body's cap at `q` (None where it is not capped, or without a body limit); a cap that
    /// is not finite or below the limit's floor is an error.
    pub(crate) fn body_cap(&self, q: &[f64]) -> Result<Option<f64>, TimingError> {
        let Some(body) = self.body.as_ref() else { return Ok(None) };
        self.checked_body_cap((body.cap)(q))
    }

    /// The body's caps at `qs`, whose tip poses are `poses` (from [`Self::poses`]): as
    /// [`Self::body_cap`] at each, with the bands' distance bounds carried from the last
    /// configuration queried (see [`super::CapBands`]); the same caps, fewer queries.
    pub(crate) fn body_caps<Q: AsRef<[f64]>>(
        &self,
        qs: &[Q],
        poses: &[Option<Isometry3<f64>>],
    ) -> Result<Vec<Option<f64>>, TimingError> {
        // Nothing settled by a bound: every cap exact.
        let caps = self.body_caps_bounded(qs, poses, |_, _| false)?;
        Ok(caps
            .into_iter()
            .map(|c| match c {
                SampleCap::Exact(cap) => cap,
                SampleCap::AtLeast(_) => unreachable!("no bound settles a cap here"),
            })
            .collect())
    }

    /// As [`Self::body_caps`], except that a configuration whose cap the bands' distance bound
    /// already bounds from below by some `c` with `settled(i, c)` gets [`SampleCap::AtLeast`]`(c)`
    /// and no query (the anchor of later bounds stays the last configuration queried, up to
    /// [`REFRESH_MM`] of the body's displacement from it).
    pub(crate) fn body_caps_bounded<Q: AsRef<[f64]>>(
        &self,
        qs: &[Q],
        poses: &[Option<Isometry3<f64>>],
        mut settled: impl FnMut(usize, f64) -> bool,
    ) -> Result<Vec<SampleCap>, TimingError> {
        let Some(body) = self.body.as_ref() else { return Ok(vec![SampleCap::Exact(None); qs.len()]) };
        let Some(bands) = body.bands else {
            return qs.iter().map(|q| self.body_cap(q.as_ref()).map(SampleCap::Exact)).collect();
        };
        let mut anchor: Option<(Isometry3<f64>, f64, f64)> = None;
        let mut caps = Vec::with_capacity(qs.len());
        for (i, (q, pose)) in qs.iter().zip(poses).enumerate() {
            if let (Some((at, lower, upper)), Some(pose)) = (&anchor, pose) {
                let moved = capsule_displacement(&body.capsules, at, pose);
                if upper + moved <= bands.floor_within - ROOM {
                    caps.push(SampleCap::Exact(Some(body.floor)));
                    continue;
                }
                if lower - moved >= bands.none_beyond + ROOM {
                    caps.push(SampleCap::Exact(None));
                    continue;
                }
                // d ≥ lower − moved (less the rounding room), and the cap does not fall with d.
                if let Some(c) = (bands.cap_at)(lower - moved - ROOM).filter(|_| moved <= REFRESH_MM) {
                    if settled(i, c) {
                        caps.push(SampleCap::AtLeast(c));
                        continue;
                    }
                }
            }
            let near = (bands.cap_near)(q.as_ref());
            caps.push(SampleCap::Exact(self.checked_body_cap(near.cap)?));
            anchor = pose.map(|p| (p, near.lower, near.upper));
        }
        Ok(caps)
    }

    fn checked_body_cap(&self, cap: Option<f64>) -> Result<Option<f64>, TimingError> {
        let Some(body) = self.body.as_ref() else { return Ok(None) };
        if let Some(c) = cap {
            if !(c.is_finite() && c > 0.0 && c >= body.floor) {
                return Err(TimingError::BadLimit(format!(
                    "body speed cap {c} is not finite, positive and at least the floor {}",
                    body.floor
                )));
            }
        }
        Ok(cap)
    }
}

/// Room for the distances' f32 rounding (~1e-4 mm at a metre): a skipped node's distance is
/// inside its band, and a bound below it, by at least this.
const ROOM: f64 = 1e-2;

/// A sample whose body moved more than this (mm) from the last one queried is queried, not
/// bounded, though its bound might settle it: it becomes the anchor, so that the bands go on
/// settling the samples after it (a stale anchor settles none, and the check then queries them
/// anyway; on the clinic's release motion that cost a quarter more time scaling).
const REFRESH_MM: f64 = 10.0;

/// A configuration's body cap as [`TimingLimits::body_caps_bounded`] gives it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum SampleCap {
    /// The cap (None: not capped), as [`TimingLimits::body_cap`] gives it.
    Exact(Option<f64>),
    /// Not queried: the cap is at least this (mm/s).
    AtLeast(f64),
}

/// The capped point's world position and its speed cap there (None outside every zone).
pub(crate) type TipPoint = (Point3<f64>, Option<f64>);
