//! Per-step allowed contacts and the margin every other pair must keep.
//!
//! Semantics, for a robot or swab part `p` and a solid of obstacle group `g`, with signed
//! distance `d` (negative = penetration depth):
//! - `(p, g)` **not in the table**: a collision when `d ≤ 0`; keeps the margin when
//!   `d ≥ margin`. These pairs (and the self-collision pairs, which cannot be allowed) make up
//!   [`Clearance::distance`](super::Clearance::distance).
//! - `(p, g, allowance)` **in the table**: a collision only when the penetration exceeds the
//!   allowance, `d < −allowance`; touching and pressing up to the allowance is fine, and the
//!   pair does **not** count toward the clearance or the margin. Its slack `d + allowance`
//!   is reported separately ([`Clearance::allowed_slack`](super::Clearance::allowed_slack)).
//!
//! An allowance holds for the named group only: the same penetration into another group is a
//! collision.
//!
//! **Grown solids** ([`AllowedContacts::grown`]): the solids of one rig (the head, whose
//! reported pose has an error) may count as grown by a distance `w` (swept by a ball of radius
//! `w`) for every pair **not** in the table: its signed distance is `d − w`, so keeping the
//! margin means `d ≥ margin + w` and touching the grown solid is a collision. Allowed pairs keep
//! their allowance against the solid as it is (a planned contact is bounded by its force limit,
//! not by where the wall is thought to be). Without growth (the default) nothing changes.

use super::parts::PartId;
use super::world::World;
use super::CollisionError;
use crate::geometry::Rig;

/// One row of the table: `part` may touch solids of `group` and press up to
/// `max_penetration` mm into them.
#[derive(Debug, Clone, PartialEq)]
pub struct AllowedContact {
    pub part: PartId,
    pub group: String,
    pub max_penetration: f64,
}

impl AllowedContact {
    pub fn new(part: PartId, group: impl Into<String>, max_penetration: f64) -> Self {
        Self { part, group: group.into(), max_penetration }
    }
}

/// The allowed contacts of one task step, resolved against a [`World`], and the margin.
#[derive(Debug, Clone)]
pub struct AllowedContacts {
    margin: f64,
    entries: Vec<AllowedContact>,
    /// Allowance (mm) per (part row, group), row-major by part; NaN = not allowed.
    table: Vec<f32>,
    groups: usize,
    /// For each part row, its allowed (group, allowance) pairs.
    by_part: Vec<Vec<(usize, f32)>>,
    world_id: u64,
    /// Growth (mm) per solid of the world, empty when none is grown.
    growth: Vec<f32>,
    /// The rig grown and by how much (mm), as asked.
    grown: Option<(Rig, f64)>,
}

impl AllowedContacts {
    /// Resolves `entries` against `world` for a robot of `dof` sections. Every group must
    /// exist in the world (a misspelt group would silently allow nothing); each part may be
    /// listed once per group; margin and allowances are finite and ≥ 0 (mm).
    pub fn new(world: &World, dof: usize, margin: f64, entries: Vec<AllowedContact>) -> Result<Self, CollisionError> {
        if !(margin.is_finite() && margin >= 0.0) {
            return Err(CollisionError::BadParameter(format!("the margin must be ≥ 0 mm, got {margin}")));
        }
        let groups = world.group_count();
        let rows = PartId::count(dof);
        let mut table = vec![f32::NAN; rows * groups];
        let mut by_part = vec![Vec::new(); rows];
        for (i, e) in entries.iter().enumerate() {
            let index = i + 1;
            let part = e.part.to_string();
            let row = e.part.index(dof);
            if row >= rows || PartId::from_index(row, dof) != Some(e.part) {
                return Err(CollisionError::UnknownPart { name: part, dof });
            }
            let g = world.group_index(&e.group).ok_or_else(|| CollisionError::UnknownGroup {
                index,
                part: part.clone(),
                group: e.group.clone(),
            })?;
            let bad = |what: &str| CollisionError::BadAllowance {
                index,
                part: part.clone(),
                group: e.group.clone(),
                what: what.into(),
            };
            if !(e.max_penetration.is_finite() && e.max_penetration >= 0.0) {
                return Err(bad("max_penetration must be ≥ 0 mm"));
            }
            if !table[row * groups + g].is_nan() {
                return Err(bad("listed twice"));
            }
            let p = e.max_penetration as f32;
            table[row * groups + g] = p;
            by_part[row].push((g, p));
        }
        Ok(Self { margin, entries, table, groups, by_part, world_id: world.id(), growth: Vec::new(), grown: None })
    }

    /// These contacts with every solid riding `rig` grown by `by` mm for the pairs not in the
    /// table (see the module documentation); `by` finite and ≥ 0. `world` must be the world the
    /// table was resolved against. Replaces an earlier growth.
    pub fn grown(mut self, world: &World, rig: Rig, by: f64) -> Result<Self, CollisionError> {
        if !(by.is_finite() && by >= 0.0) {
            return Err(CollisionError::BadParameter(format!(
                "the growth of the {rig}'s solids must be ≥ 0 mm, got {by}"
            )));
        }
        if !self.belongs_to(world) {
            return Err(CollisionError::BadParameter("growing solids of another world than the table's".into()));
        }
        // f32 like every distance of the model, rounded up so the growth is never less than asked.
        let mut w = by as f32;
        if f64::from(w) < by {
            // The next f32 up (w ≥ 0 here, so its bits count up).
            w = f32::from_bits(w.to_bits() + 1);
        }
        self.growth = (0..world.len()).map(|o| if world.solid_rig(o) == Some(rig) { w } else { 0.0 }).collect();
        self.grown = Some((rig, by));
        Ok(self)
    }

    /// These contacts with the margin `margin` and every allowance `deeper` mm deeper (mm, ≥ 0),
    /// their growth kept: an escape's rules (`tasks::replan`). `world` and `dof` as for
    /// [`AllowedContacts::new`].
    pub fn loosened(&self, world: &World, dof: usize, margin: f64, deeper: f64) -> Result<Self, CollisionError> {
        let entries = self
            .entries
            .iter()
            .map(|e| AllowedContact::new(e.part, e.group.clone(), e.max_penetration + deeper))
            .collect();
        let plain = Self::new(world, dof, margin, entries)?;
        match self.grown {
            Some((rig, by)) => plain.grown(world, rig, by),
            None => Ok(plain),
        }
    }

    /// The rig whose solids are grown, and by how much (mm).
    pub fn growth_of_rig(&self) -> Option<(Rig, f64)> {
        self.grown
    }

    /// Growth (mm) of solid `o` for the pairs not in the table.
    #[inline]
    pub(crate) fn growth(&self, o: usize) -> f32 {
        self.growth.get(o).copied().unwrap_or(0.0)
    }

    /// No allowed contacts: every pair keeps `margin`.
    pub fn none(world: &World, dof: usize, margin: f64) -> Result<Self, CollisionError> {
        Self::new(world, dof, margin, Vec::new())
    }

    /// The margin (mm) every pair not in the table must keep.
    pub fn margin(&self) -> f64 {
        self.margin
    }

    /// The table as given.
    pub fn entries(&self) -> &[AllowedContact] {
        &self.entries
    }

    /// Whether this table was resolved against `world`.
    pub fn belongs_to(&self, world: &World) -> bool {
        self.world_id == world.id()
    }

    /// Allowance (mm) of part row `row` against group `group`, if allowed.
    #[inline]
    pub(crate) fn allowance(&self, row: usize, group: usize) -> Option<f32> {
        let p = self.table[row * self.groups + group];
        (!p.is_nan()).then_some(p)
    }

    #[inline]
    pub(crate) fn of_part(&self, row: usize) -> &[(usize, f32)] {
        &self.by_part[row]
    }

    #[inline]
    pub(crate) fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }
}
