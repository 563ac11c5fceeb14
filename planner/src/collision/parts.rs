//! The named parts of the robot and the attached swab, and which pairs are adjacent.
//!
//! Chain index (the "link" of a part): `section i` and `connector i` are link `i` (1-based);
//! `tool`, `swab_shaft` and `swab_tip` are link `N + 1` (they are rigid with connector `N`).
//! Two parts are **adjacent** when their links differ by at most 1; only non-adjacent pairs
//! (links differing by ≥ 2) are checked for self-collision. Why links and not parts: the
//! capsule caps of a sheet reach `body_radius` past the sheet's ends, so consecutive sheets'
//! capsules overlap across the 10/14 mm connector between them even on the straight robot; two
//! links apart, the straight robot has ≥ 60 mm of chain between the parts, more than the 2 × 21
//! mm of caps. Adjacent pairs not checked, and why that is safe to skip:
//! - a section and its own connector, a connector and the next section: joined rigidly;
//! - sections i and i+1: separated by connector i, and each bends at most a half turn;
//! - the tool and swab against section N and connector N: rigid with connector N (the grasp
//!   fixes them), sheet N lies behind the tip face.

use std::fmt;

use super::CollisionError;

/// One robot or swab part. Section and connector numbers are 1-based, as in the robot file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum PartId {
    Section(usize),
    Connector(usize),
    Tool,
    SwabShaft,
    SwabTip,
}

impl PartId {
    /// Parses a part name (`section1`, `connector4`, `tool`, `swab_shaft`, `swab_tip`) for a
    /// robot of `dof` sections.
    pub fn parse(name: &str, dof: usize) -> Result<Self, CollisionError> {
        let bad = || CollisionError::UnknownPart { name: name.to_string(), dof };
        let numbered = |prefix: &str| -> Option<usize> {
            let n: usize = name.strip_prefix(prefix)?.parse().ok()?;
            (1..=dof).contains(&n).then_some(n)
        };
        match name {
            "tool" => Ok(Self::Tool),
            "swab_shaft" => Ok(Self::SwabShaft),
            "swab_tip" => Ok(Self::SwabTip),
            _ if name.starts_with("section") => numbered("section").map(Self::Section).ok_or_else(bad),
            _ if name.starts_with("connector") => numbered("connector").map(Self::Connector).ok_or_else(bad),
            _ => Err(bad()),
        }
    }

    /// Row of the part in per-part tables: sections, then connectors, then tool, shaft, tip.
    pub fn index(self, dof: usize) -> usize {
        match self {
            Self::Section(i) => i - 1,
            Self::Connector(i) => dof + i - 1,
            Self::Tool => 2 * dof,
            Self::SwabShaft => 2 * dof + 1,
            Self::SwabTip => 2 * dof + 2,
        }
    }

    /// Inverse of [`PartId::index`].
    pub fn from_index(index: usize, dof: usize) -> Option<Self> {
        match index {
            i if i < dof => Some(Self::Section(i + 1)),
            i if i < 2 * dof => Some(Self::Connector(i - dof + 1)),
            i if i == 2 * dof => Some(Self::Tool),
            i if i == 2 * dof + 1 => Some(Self::SwabShaft),
            i if i == 2 * dof + 2 => Some(Self::SwabTip),
            _ => None,
        }
    }

    /// Number of part rows for a robot of `dof` sections.
    pub fn count(dof: usize) -> usize {
        2 * dof + 3
    }

    /// The chain index (link) of the part: see the module documentation.
    pub fn link(self, dof: usize) -> usize {
        match self {
            Self::Section(i) | Self::Connector(i) => i,
            Self::Tool | Self::SwabShaft | Self::SwabTip => dof + 1,
        }
    }

    /// Whether the part belongs to the attached swab.
    pub fn is_swab(self) -> bool {
        matches!(self, Self::SwabShaft | Self::SwabTip)
    }

    /// Whether two parts are adjacent (never checked against each other).
    pub fn adjacent(self, other: Self, dof: usize) -> bool {
        self.link(dof).abs_diff(other.link(dof)) <= 1
    }
}

impl fmt::Display for PartId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Section(i) => write!(f, "section{i}"),
            Self::Connector(i) => write!(f, "connector{i}"),
            Self::Tool => f.write_str("tool"),
            Self::SwabShaft => f.write_str("swab_shaft"),
            Self::SwabTip => f.write_str("swab_tip"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for i in 0..PartId::count(4) {
            let p = PartId::from_index(i, 4).unwrap();
            assert_eq!(p.index(4), i);
            assert_eq!(PartId::parse(&p.to_string(), 4).unwrap(), p);
        }
        assert!(PartId::parse("section5", 4).is_err());
        assert!(PartId::parse("section0", 4).is_err());
        assert!(PartId::parse("swab", 4).is_err());
    }

    #[test]
    fn adjacency_is_by_link() {
        assert!(PartId::Section(1).adjacent(PartId::Section(2), 4));
        assert!(!PartId::Section(1).adjacent(PartId::Section(3), 4));
        assert!(PartId::SwabTip.adjacent(PartId::Connector(4), 4));
        assert!(!PartId::SwabTip.adjacent(PartId::Section(3), 4));
    }
}
