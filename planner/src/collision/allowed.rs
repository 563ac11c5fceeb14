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

use super::parts::PartId;
use super::world::World;
use super::CollisionError;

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
        Ok(Self { margin, entries, table, groups, by_part, world_id: world.id() })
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
