//! The speed rule near the patient's face: outside the mouth zone's own cap, every point of the
//! tool and of the held swab moves at most `cap(d) = max(floor, d / time_to_contact)` mm/s,
//! `d` the distance from the tool and swab to the head's solids, while `d < reach`.
//!
//! Why this rule: a patient sees the swab coming and judges it by its time to contact `d / v`
//! (the optical variable humans use to time approaching objects); holding it at or above
//! `time_to_contact` makes every approach read the same, slow near the face and quicker
//! farther away, the "expectable" motion robots near people are asked for, and it is the
//! shape of ISO/TS 15066's speed and separation monitoring with the person still (the allowed
//! speed grows with the separation, so the robot can always stop before it closes the gap:
//! 0.5 s at the cap covers a robot stop, the dry-run report's worst `stop.time_s`, and a
//! patient's reaction, about 0.25 s). The floor is the mouth zone's cap (20 mm/s), met at
//! `d = floor · time_to_contact` = 10 mm: near tissue the whole tool moves as slowly as the swab
//! in the mouth. Beyond `reach` (150 mm, where the cap would be 300 mm/s, above what the swab
//! reaches on the clinic's motions) the drives' own limits govern.
//!
//! Measured on rows (what a controller commands): over each interval, the displacement bound of
//! `crate::timing::capsule_displacement` over the interval's time, against the cap at the
//! smaller distance of its two rows.

use nalgebra::{Isometry3, Point3};

use crate::collision::{tip_rigid_capsules, CollisionModel, State, Swab};
use crate::geometry::Rig;
use crate::timing::{BodySpeedLimit, CapBands, CapNear, TipCapsule, DEFAULT_MOUTH_TIP_SPEED};
use crate::validity::CollisionValidity;

/// Default least time to contact (s).
pub const DEFAULT_TIME_TO_CONTACT: f64 = 0.5;
/// Default distance from the head beyond which the rule does not cap (mm).
pub const DEFAULT_REACH: f64 = 150.0;

/// The rule's parameters (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NearFace {
    /// Least time to contact (s).
    pub time_to_contact: f64,
    /// Least cap (mm/s).
    pub floor: f64,
    /// Distance (mm) from which on nothing is capped.
    pub reach: f64,
}

impl Default for NearFace {
    fn default() -> Self {
        Self { time_to_contact: DEFAULT_TIME_TO_CONTACT, floor: DEFAULT_MOUTH_TIP_SPEED, reach: DEFAULT_REACH }
    }
}

impl NearFace {
    /// The cap (mm/s) at distance `d` (mm) from the head; `None` at or beyond `reach`.
    pub fn cap(&self, d: f64) -> Option<f64> {
        if d >= self.reach {
            return None;
        }
        Some((d / self.time_to_contact).max(self.floor))
    }

    /// The distance below which the cap is the floor (mm).
    pub fn floor_distance(&self) -> f64 {
        self.floor * self.time_to_contact
    }

    /// Distance (mm) from the tool and the held swab to the head's solids at `state`: exact
    /// between [`Self::floor_distance`] and `reach`, `reach` when at least that far, some value
    /// at most the floor distance when nearer (all of which give the floor).
    pub fn distance(&self, model: &CollisionModel, state: &State, swab: Option<&Swab>) -> f64 {
        model.tool_distance_to(state, swab, Rig::Head, self.floor_distance(), self.reach)
    }

    /// [`Self::distance`] and a lower bound on the exact distance (see
    /// [`CollisionModel::tool_distance_bounds`]).
    pub fn distance_bounds(&self, model: &CollisionModel, state: &State, swab: Option<&Swab>) -> (f64, f64) {
        model.tool_distance_bounds(state, swab, Rig::Head, self.floor_distance(), self.reach)
    }

    /// The cap at `state` (a NaN distance, which no geometry gives, caps at the floor).
    pub fn cap_at(&self, model: &CollisionModel, state: &State, swab: Option<&Swab>) -> Option<f64> {
        let d = self.distance(model, state, swab);
        if d.is_nan() {
            return Some(self.floor);
        }
        self.cap(d)
    }
}

/// The capsules of the tool and of the held swab (or part of it) in the tip frame: what the
/// rule caps. Without a tool, the tip face's centre.
pub fn capped_body(model: &CollisionModel, swab: Option<&Swab>) -> Vec<TipCapsule> {
    let mut out = tip_rigid_capsules(model, swab);
    if model.envelope().tool_reach() <= 0.0 {
        out.insert(0, (Point3::origin(), Point3::origin(), 0.0));
    }
    out
}

/// The cap of a configuration, owned.
type CapFn<'w> = Box<dyn Fn(&[f64]) -> Option<f64> + Sync + 'w>;
/// The cap of a configuration and bounds on its distance, owned.
type CapNearFn<'w> = Box<dyn Fn(&[f64]) -> CapNear + Sync + 'w>;
/// The cap at a distance, owned.
type CapAtFn = Box<dyn Fn(f64) -> Option<f64> + Sync>;

/// The rule over one planning world (its model, held swab and stage): the time scaling's
/// [`BodySpeedLimit`] for the tool and what it holds.
pub struct NearFaceLimit<'w> {
    capsules: Vec<TipCapsule>,
    floor: f64,
    world_from_base: Isometry3<f64>,
    cap: CapFn<'w>,
    cap_near: CapNearFn<'w>,
    cap_at: CapAtFn,
    floor_distance: f64,
    reach: f64,
}

impl<'w> NearFaceLimit<'w> {
    /// The rule in `world`, whose robot base is `world_from_base` at stage 0.
    pub fn new(rule: NearFace, world: &'w CollisionValidity<'w>, world_from_base: Isometry3<f64>) -> Self {
        let capsules = capped_body(world.model(), world.swab());
        // A configuration outside the limits (never on a planned path) gets the floor: the
        // cap is not guessed.
        let cap = Box::new(move |q: &[f64]| match world.state(q) {
            Some(state) => rule.cap_at(world.model(), &state, world.swab()),
            None => Some(rule.floor),
        });
        // The distance is a pair's (an upper bound on the nearest) at or below the floor
        // distance, exact up to `reach`, `reach` beyond (with its lower bound apart): always an
        // upper bound, and the cap is the one `cap` gives.
        let unknown = CapNear { cap: Some(rule.floor), lower: f64::NEG_INFINITY, upper: f64::INFINITY };
        let cap_near = Box::new(move |q: &[f64]| match world.state(q) {
            Some(state) => {
                let (d, lower) = rule.distance_bounds(world.model(), &state, world.swab());
                if d.is_nan() {
                    unknown
                } else {
                    CapNear { cap: rule.cap(d), lower, upper: d }
                }
            }
            None => unknown,
        });
        Self {
            capsules,
            floor: rule.floor,
            world_from_base,
            cap,
            cap_near,
            cap_at: Box::new(move |d: f64| rule.cap(d)),
            floor_distance: rule.floor_distance(),
            reach: rule.reach,
        }
    }

    /// The time scaling's limit.
    pub fn limit(&self) -> BodySpeedLimit<'_> {
        BodySpeedLimit {
            capsules: self.capsules.clone(),
            world_from_base: self.world_from_base,
            cap: &*self.cap,
            floor: self.floor,
            bands: Some(CapBands {
                cap_near: &*self.cap_near,
                cap_at: &*self.cap_at,
                floor_within: self.floor_distance,
                none_beyond: self.reach,
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The cap worked by hand: 20 mm/s up to 10 mm, d / 0.5 s up to 150 mm, none beyond.
    #[test]
    fn cap_falls_with_distance() {
        let rule = NearFace::default();
        assert_eq!(rule.cap(-1.0), Some(20.0));
        assert_eq!(rule.cap(5.0), Some(20.0));
        assert_eq!(rule.cap(25.0), Some(50.0));
        assert_eq!(rule.cap(149.0), Some(298.0));
        assert_eq!(rule.cap(150.0), None);
    }
}
