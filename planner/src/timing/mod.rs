//! Time scaling: timestamps that respect cable, stage and swab-tip speed and acceleration limits.
//!
//! Where to look:
//! - `limits`: the cable drives (from the robot), the stage, the tip speed cap in zones;
//! - `body`: the speed cap on every point of a body fixed to the tip (the tool and the swab near
//!   the face), and the displacement bound it is measured with;
//! - `scaling`: the grid pass (TOPP-RA style) along the piecewise-linear path, from rest or from
//!   a given motion ([`Start`]), sampling at the control period, repair of what the samples still
//!   exceed;
//! - `trajectory`: the sampled trajectory and resampling at another period;
//! - `report`: peaks of every limit measured on the samples;
//! - `causes`: where a trajectory's time goes, interval by interval (which limit binds);
//! - `ticks`: the time base, whole ticks of the control period ([`ControlPeriod`], [`Tick`]).
//!
//! Units: mm, rad, s. The geometric path is never changed: samples lie on its straight pieces.

mod body;
mod causes;
mod error;
mod grid;
mod limits;
mod report;
mod scaling;
mod ticks;
mod trajectory;

pub use body::{
    capsule_displacement, BodyCap, BodyCapNear, BodySpeedLimit, CapAtDistance, CapBands, CapNear, TipCapsule,
};
pub use causes::{time_by_cause, TimeByCause, AT_LIMIT};
pub use error::TimingError;
pub use limits::{DriveLimit, StageLimits, TimingLimits, TipSpeedLimit, ZoneCap, DEFAULT_MOUTH_TIP_SPEED};
pub use report::{evaluate, evaluate_continuing, Peak, TrajectoryReport};
pub use scaling::{stop_along, time_scale, time_scale_from, Start, TimedTrajectory, TimingSettings};
pub use ticks::{ControlPeriod, Tick};
pub use trajectory::Trajectory;
