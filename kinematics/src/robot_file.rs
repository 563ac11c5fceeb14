//! The YAML robot description. Field by field (units in the names where they are not mm):
//!
//! ```yaml
//! name: cruciform            # optional
//! sections:                  # in order from the base
//!   - arc_length: 50         # sheet arc length S (mm, > 0)
//!     connector: 10          # connector thickness d after the sheet (mm, ≥ 0)
//!     plane_deg: 0           # bending-plane angle φ (deg)
//!     limit_deg: 85          # largest |α| (deg, 0 < limit < 180)
//!     spans: 1               # straight cable spans over the sheet (≥ 1; 1 = chord model)
//!     sheet_thickness: 0.3   # (mm, > 0)
//!     sheet_width: 12        # (mm, > 0)
//!     body_radius: 21        # radius of the disks/body around the backbone (mm, > 0)
//! cables:                    # in the order lengths are given and reported
//!   - name: c1
//!     section: 1             # 1-based index of the section the cable is tied to
//!     angle_deg: 0           # angular position θ in every disk (deg)
//!     radius: 15             # distance from the backbone (mm, ≥ 0)
//!     drive: { ... }         # optional, overrides the robot-wide `drive`
//! drive:                     # optional: the stepper motors, for every cable
//!   max_speed: 40            # mm/s of cable
//!   max_accel: 200           # mm/s² of cable
//!   spool_radius: 5          # optional (mm), with steps_per_rev for motor steps
//!   steps_per_rev: 3200      # optional
//! tip_from_tool:             # optional: the tool (suction cup) frame in the tip frame
//!   position: [0, 0, 12]
//!   rpy_deg: [0, 0, 0]
//! ```

use std::path::Path;

use serde::Deserialize;

use crate::robot::{Cable, CableDrive, Robot, Section};
use files::{
    parse_yaml, read_text, Accel, AngleDeg, AtLeastOne, FileError, LimitDeg, NonNegative, PoseFile, Positive, Speed,
};

#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RobotFile {
    #[serde(default)]
    pub name: Option<String>,
    pub sections: Vec<SectionFile>,
    pub cables: Vec<CableFile>,
    #[serde(default)]
    pub drive: Option<DriveFile>,
    #[serde(default)]
    pub tip_from_tool: Option<PoseFile>,
}

#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SectionFile {
    pub arc_length: Positive,
    pub connector: NonNegative,
    pub plane_deg: AngleDeg,
    pub limit_deg: LimitDeg,
    #[serde(default = "one_span")]
    pub spans: AtLeastOne,
    pub sheet_thickness: Positive,
    pub sheet_width: Positive,
    pub body_radius: Positive,
}

fn one_span() -> AtLeastOne {
    AtLeastOne(1)
}

#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CableFile {
    pub name: String,
    pub section: AtLeastOne,
    pub angle_deg: AngleDeg,
    pub radius: NonNegative,
    #[serde(default)]
    pub drive: Option<DriveFile>,
}

#[derive(Debug, Clone, Copy, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DriveFile {
    pub max_speed: Speed,
    pub max_accel: Accel,
    #[serde(default)]
    pub spool_radius: Option<Positive>,
    #[serde(default)]
    pub steps_per_rev: Option<AtLeastOne>,
}

impl From<DriveFile> for CableDrive {
    fn from(d: DriveFile) -> Self {
        Self {
            max_speed: d.max_speed.0,
            max_accel: d.max_accel.0,
            spool_radius: d.spool_radius.map(|r| r.0),
            steps_per_rev: d.steps_per_rev.map(|s| s.0),
        }
    }
}

impl RobotFile {
    /// Builds the model; `file` names the source in errors.
    pub fn into_robot(self, file: &Path) -> Result<Robot, FileError> {
        let sections = self
            .sections
            .iter()
            .map(|s| Section {
                arc_length: s.arc_length.0,
                connector: s.connector.0,
                plane: s.plane_deg.0.to_radians(),
                limit: s.limit_deg.0.to_radians(),
                spans: s.spans.0,
                sheet_thickness: s.sheet_thickness.0,
                sheet_width: s.sheet_width.0,
                body_radius: s.body_radius.0,
            })
            .collect();
        let cables = self
            .cables
            .iter()
            .map(|c| Cable {
                name: c.name.clone(),
                section: c.section.0 as usize - 1,
                angle: c.angle_deg.0.to_radians(),
                radius: c.radius.0,
                drive: c.drive.or(self.drive).map(CableDrive::from),
            })
            .collect();
        let tool = match &self.tip_from_tool {
            Some(p) => Some(p.to_isometry().map_err(|m| FileError::new(file, "tip_from_tool", m.to_string()))?),
            None => None,
        };
        let name = self.name.unwrap_or_else(|| {
            file.file_stem().map_or_else(|| "robot".to_string(), |s| s.to_string_lossy().into_owned())
        });
        Robot::new(name, sections, cables, tool).map_err(|e| {
            let path = match &e {
                crate::error::ModelError::NoSections => "sections".to_string(),
                crate::error::ModelError::Section { index, .. } => format!("sections[{}]", index - 1),
                crate::error::ModelError::Cable { index, .. } => format!("cables[{}]", index - 1),
            };
            FileError::new(file, path, e.to_string())
        })
    }
}

/// Parses a robot description from YAML text; `file` names it in errors.
pub fn parse_robot(text: &str, file: &Path) -> Result<Robot, FileError> {
    parse_yaml::<RobotFile>(text, file)?.into_robot(file).map_err(|e| e.located_in(text))
}

/// Reads a robot description file.
pub fn load_robot(file: &Path) -> Result<Robot, FileError> {
    parse_robot(&read_text(file)?, file)
}
