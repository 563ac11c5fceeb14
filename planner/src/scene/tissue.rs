//! The patient's tissue under the swab: a contact stiffness per sampled region (`head.tissue`),
//! what a force-aware controller needs to turn the planned press into an expected force.
//!
//! Every region is optional; a missing one takes [`DEFAULT_STIFFNESS_N_PER_MM`] and is listed as
//! assumed ([`TissueFile::assumed`]). The default's derivation (a flat-punch estimate from a
//! published oropharyngeal modulus, then the conservative choice) is in scenes/README.md
//! (`head.tissue`); it is an assumption, not a measurement.

use schemars::JsonSchema;
use serde::Deserialize;

use files::values::Positive;

use super::task::Region;

/// The stiffness a region takes when the head does not give it (N/mm): domain.md's animal-model
/// mean swab-robot force, 0.68 N, per 1 mm of press. scenes/README.md (`head.tissue`) says why
/// this and not the lower half-space estimate.
pub const DEFAULT_STIFFNESS_N_PER_MM: f64 = 0.68;

/// One region's tissue.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RegionTissue {
    /// Contact stiffness under the swab tip: expected force per mm of press (N/mm).
    pub stiffness_n_per_mm: Positive,
}

/// The `head.tissue` block: one optional entry per sampling region.
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct TissueFile {
    pub posterior_wall: Option<RegionTissue>,
    pub tonsil_left: Option<RegionTissue>,
    pub tonsil_right: Option<RegionTissue>,
}

impl TissueFile {
    fn entry(&self, region: Region) -> Option<&RegionTissue> {
        match region {
            Region::PosteriorWall => self.posterior_wall.as_ref(),
            Region::TonsilLeft => self.tonsil_left.as_ref(),
            Region::TonsilRight => self.tonsil_right.as_ref(),
        }
    }

    /// The region's stiffness (N/mm): the file's, else the default.
    pub fn stiffness(&self, region: Region) -> f64 {
        self.entry(region).map_or(DEFAULT_STIFFNESS_N_PER_MM, |t| t.stiffness_n_per_mm.0)
    }

    /// Whether the region's stiffness is the default (not given).
    pub fn is_assumed(&self, region: Region) -> bool {
        self.entry(region).is_none()
    }

    /// The regions whose stiffness is the default, in [`Region::ALL`]'s order.
    pub fn assumed(&self) -> Vec<Region> {
        Region::ALL.into_iter().filter(|r| self.is_assumed(*r)).collect()
    }
}
