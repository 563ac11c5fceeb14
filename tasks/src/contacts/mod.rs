//! Planned contact: at each schedule row (tick) where the swab is in contact with a sampled
//! region, how deep it presses, the force that press is expected to give and the force at which
//! a force-aware controller must abort. `run` writes it as contacts.csv (and the MCAP's
//! `/swab/contact`); `validate --contacts` recomputes it from the schedule and the scene.
//!
//! Where to look: `geometry`: the press of a row, from its angles and stage alone (forward
//! kinematics of the held swab's tip against the region's target plane); `csv`: the file's
//! writer and strict reader; [`ContactRow`], [`contacts_of`] here.
//!
//! Contact is computed, not copied from the plan: the press of a row is the penetration of the
//! swab tip's end sphere (radius r, centre c) through the tangent plane of the region's target
//! (point T, outward normal n): `press = r − n·(c − T)`, counted where it is positive and c is
//! within the stroke's reach of T along the plane (so the plane of one region is not mistaken for
//! another's). That is exactly the planned `press_depth` on a flat wall and on the tonsil's
//! tangent plane, and ramps through the press and the lift-off. The expected force is the region's
//! stiffness (`head.tissue`) × the press, a linear spring: an estimate, see scenes/README.md.

mod csv;
mod geometry;

use planner::scene::task::Region;
use planner::scene::Scene;
use thiserror::Error;

pub use csv::{to_csv, ContactsFile, CONTACTS_HEADER};
pub use geometry::{ContactModel, RegionContact};

use crate::schedule::Schedule;

/// One contact tick.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactRow {
    /// The schedule row's time (s).
    pub t: f64,
    /// The contact block, 0-based: one per stroke at a region, in schedule order.
    pub stroke: usize,
    pub region: Region,
    /// The press into the region's surface at this tick (mm, > 0).
    pub press_mm: f64,
    /// The expected force: the region's stiffness × press (N).
    pub force_n: f64,
    /// The force a controller aborts at (N): the task's `abort_force_n`.
    pub abort_force_n: f64,
}

/// Why contacts could not be computed, written or read.
#[derive(Debug, Error)]
pub enum ContactsError {
    /// A row's angles do not fit the robot (the schedule was checked first: a broken invariant).
    #[error(transparent)]
    Kinematics(#[from] kinematics::KinematicsError),
    /// A planned tick's expected force is not below the abort force: the planner refuses such a
    /// stroke, so this is a broken invariant.
    #[error("t = {t} s: {region}: expected force {force_n} N is not below the abort force of {abort_force_n} N")]
    AboveAbort { t: f64, region: Region, force_n: f64, abort_force_n: f64 },
    #[error("{}: {source}", path.display())]
    Io {
        path: std::path::PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A problem in a contacts file, located as `FILE:LINE:COLUMN: column: what was expected`.
    #[error("{}:{line}:{column}: {what}", path.display())]
    Parse { path: std::path::PathBuf, line: usize, column: usize, what: String },
}

/// The contact ticks of `schedule` played in `scene` (the sampled regions, stiffness and abort
/// forces of the scene's `sample` steps). Refuses a tick whose force is not below its abort force.
pub fn contacts_of(scene: &Scene, schedule: &Schedule) -> Result<Vec<ContactRow>, ContactsError> {
    let rows = ContactModel::of_scene(scene).contacts(scene, schedule)?;
    if let Some(r) = rows.iter().find(|r| r.force_n >= r.abort_force_n) {
        return Err(ContactsError::AboveAbort {
            t: r.t,
            region: r.region,
            force_n: r.force_n,
            abort_force_n: r.abort_force_n,
        });
    }
    Ok(rows)
}
