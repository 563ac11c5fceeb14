//! contacts.csv against the schedule: every row's contact recomputed from its angles and stage
//! and the scene ([`crate::contacts::ContactModel`]: the swab tip's penetration of the sampled
//! region's target plane, the region's stiffness, the task's abort force), then compared tick by
//! tick with the file. Ticks are matched on the control period's grid (a time within half a tick
//! is that tick). The file's numbers are finite (its reader refuses anything else).

use std::collections::BTreeMap;

use planner::scene::Scene;

use super::report::{keep_peak, Peak};
use super::{Violation, ViolationKind};
use crate::contacts::{ContactModel, ContactRow, ContactsFile};
use crate::schedule::{Schedule, DEFAULT_PERIOD};

/// What the contact check found besides its violations.
pub(super) struct ContactStats {
    /// Contact ticks recomputed from the schedule.
    pub ticks: usize,
    /// The file's largest force relative to its abort force.
    pub peak: Option<Peak>,
}

fn tick(t: f64) -> i64 {
    (t / DEFAULT_PERIOD).round() as i64
}

fn violation(t: f64, kind: ViolationKind, what: String, value: Option<f64>, limit: Option<f64>) -> Violation {
    Violation { rows: None, t, t_end: None, kind, what, value, limit, pair: None }
}

pub(super) fn check_contacts(
    scene: &Scene,
    schedule: &Schedule,
    file: &ContactsFile,
    tolerances: &super::Tolerances,
    out: &mut Vec<Violation>,
) -> Result<ContactStats, kinematics::KinematicsError> {
    let model = ContactModel::of_scene(scene);
    let expected: BTreeMap<i64, ContactRow> =
        model.contacts(scene, schedule)?.into_iter().map(|r| (tick(r.t), r)).collect();
    let given: BTreeMap<i64, &ContactRow> = file.rows.iter().map(|r| (tick(r.t), r)).collect();
    let mut peak = None;
    for (k, e) in &expected {
        if !given.contains_key(k) {
            out.push(violation(e.t, ViolationKind::ContactMissing, e.region.name().into(), Some(e.press_mm), None));
        }
    }
    for (k, g) in &given {
        let name = g.region.name();
        keep_peak(&mut peak, name, g.force_n, g.abort_force_n, g.t);
        // Whatever the tick, a force must be below the abort force, and the abort force at most
        // the scene's for that region.
        if g.force_n >= g.abort_force_n {
            out.push(violation(
                g.t,
                ViolationKind::AboveAbortForce,
                name.into(),
                Some(g.force_n),
                Some(g.abort_force_n),
            ));
        }
        let region = model.regions.iter().find(|c| c.region == g.region);
        if let Some(c) = region {
            if g.abort_force_n > c.abort_force_n {
                out.push(violation(
                    g.t,
                    ViolationKind::AbortForceLimit,
                    name.into(),
                    Some(g.abort_force_n),
                    Some(c.abort_force_n),
                ));
            }
            let force = c.stiffness_n_per_mm * g.press_mm;
            if (g.force_n - force).abs() > tolerances.contact_force {
                out.push(violation(
                    g.t,
                    ViolationKind::ContactForce,
                    name.into(),
                    Some((g.force_n - force).abs()),
                    Some(tolerances.contact_force),
                ));
            }
        }
        let Some(e) = expected.get(k) else {
            out.push(violation(g.t, ViolationKind::ContactExtra, name.into(), Some(g.press_mm), None));
            continue;
        };
        if e.region != g.region || e.stroke != g.stroke {
            out.push(violation(
                g.t,
                ViolationKind::ContactBlock,
                format!("{name} stroke {} (the schedule: {} stroke {})", g.stroke, e.region, e.stroke),
                None,
                None,
            ));
            continue;
        }
        let d = (g.press_mm - e.press_mm).abs();
        if d > tolerances.contact_press {
            out.push(violation(g.t, ViolationKind::ContactPress, name.into(), Some(d), Some(tolerances.contact_press)));
        }
    }
    Ok(ContactStats { ticks: expected.len(), peak })
}
