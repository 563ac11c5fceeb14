//! The robot model: bending sections in order from the base, the cables that drive them and the
//! tool at the tip. Built once (from a robot file or in code), then shared read-only.

use nalgebra::Isometry3;

use crate::error::ModelError;

/// One constant-curvature bending section: a spring-steel sheet of fixed arc length, then a
/// rigid connector (disk) of some thickness along the bent end's axis.
#[derive(Debug, Clone, PartialEq)]
pub struct Section {
    /// Arc length S of the sheet (mm).
    pub arc_length: f64,
    /// Thickness d of the connector after the sheet (mm).
    pub connector: f64,
    /// Bending-plane angle φ in the section's base frame, from +x toward +y (rad).
    pub plane: f64,
    /// Largest |α| (rad).
    pub limit: f64,
    /// Number of straight cable spans over the sheet (1 = chord between the two disks).
    pub spans: u32,
    /// Sheet thickness (mm); informs the collision envelope only.
    pub sheet_thickness: f64,
    /// Sheet width (mm); informs the collision envelope only.
    pub sheet_width: f64,
    /// Radius of the body (disks, cable guides) around the backbone (mm).
    pub body_radius: f64,
}

impl Section {
    /// The straight length of the section, sheet plus connector (mm).
    pub fn straight_length(&self) -> f64 {
        self.arc_length + self.connector
    }
}

/// Limits of the motor that drives one cable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CableDrive {
    /// Largest cable speed (mm/s).
    pub max_speed: f64,
    /// Largest cable acceleration (mm/s²).
    pub max_accel: f64,
    /// Spool radius (mm), when motor steps are wanted.
    pub spool_radius: Option<f64>,
    /// Motor steps per spool revolution, when motor steps are wanted.
    pub steps_per_rev: Option<u32>,
}

/// A driving cable: tied at the distal disk of the section it ends on, it runs through every
/// section before that one.
#[derive(Debug, Clone, PartialEq)]
pub struct Cable {
    pub name: String,
    /// Index (0-based) of the section the cable ends on.
    pub section: usize,
    /// Angular position θ of the cable's holes, in every disk's frame, from +x toward +y (rad).
    pub angle: f64,
    /// Distance of the cable from the backbone (mm).
    pub radius: f64,
    pub drive: Option<CableDrive>,
}

/// A validated robot model.
#[derive(Debug, Clone)]
pub struct Robot {
    pub name: String,
    sections: Vec<Section>,
    cables: Vec<Cable>,
    tip_from_tool: Option<Isometry3<f64>>,
    /// δ = r cos(θ − φ) of every (cable, section) pair, row-major by cable: the cable's offset
    /// toward the section's bending direction.
    offsets: Vec<f64>,
    /// (sin φ, cos φ) of every section, so forward kinematics needs no trigonometry of φ.
    plane_trig: Vec<(f64, f64)>,
}

impl Robot {
    /// Checks the invariants every computation relies on and builds the model.
    pub fn new(
        name: impl Into<String>,
        sections: Vec<Section>,
        cables: Vec<Cable>,
        tip_from_tool: Option<Isometry3<f64>>,
    ) -> Result<Self, ModelError> {
        if sections.is_empty() {
            return Err(ModelError::NoSections);
        }
        for (i, s) in sections.iter().enumerate() {
            let bad = |what: &str| ModelError::Section { index: i + 1, what: what.to_string() };
            if !(s.arc_length.is_finite() && s.arc_length > 0.0) {
                return Err(bad("arc_length must be a positive number of mm"));
            }
            if !(s.connector.is_finite() && s.connector >= 0.0) {
                return Err(bad("connector must be a non-negative number of mm"));
            }
            if !s.plane.is_finite() {
                return Err(bad("plane must be a finite angle"));
            }
            if s.spans == 0 {
                return Err(bad("spans must be at least 1"));
            }
            // A chord span may not bend past a half turn, or the chord length folds back.
            let fold = std::f64::consts::PI * f64::from(s.spans);
            if !(s.limit.is_finite() && s.limit > 0.0 && s.limit < fold.min(std::f64::consts::PI)) {
                return Err(bad("limit must be between 0° and 180° (exclusive)"));
            }
            for (v, n) in
                [(s.sheet_thickness, "sheet_thickness"), (s.sheet_width, "sheet_width"), (s.body_radius, "body_radius")]
            {
                if !(v.is_finite() && v > 0.0) {
                    return Err(bad(&format!("{n} must be a positive number of mm")));
                }
            }
        }
        for (i, c) in cables.iter().enumerate() {
            let bad = |what: String| ModelError::Cable { index: i + 1, name: c.name.clone(), what };
            if c.section >= sections.len() {
                return Err(bad(format!(
                    "section {} does not exist (the robot has {} sections)",
                    c.section + 1,
                    sections.len()
                )));
            }
            if !(c.radius.is_finite() && c.radius >= 0.0 && c.angle.is_finite()) {
                return Err(bad("radius must be ≥ 0 mm and angle finite".into()));
            }
            if cables[..i].iter().any(|o| o.name == c.name) {
                return Err(bad("the name is used by another cable".into()));
            }
            if let Some(d) = &c.drive {
                if !(d.max_speed > 0.0 && d.max_accel > 0.0) || d.spool_radius.is_some_and(|r| r <= 0.0) {
                    return Err(bad("drive limits and spool radius must be positive".into()));
                }
            }
        }
        for (i, s) in sections.iter().enumerate() {
            // Each section needs a cable ending on it whose offset is not zero, else its angle
            // is neither controllable nor observable from the cable lengths.
            let drives =
                cables.iter().filter(|c| c.section == i).any(|c| (c.radius * (c.angle - s.plane).cos()).abs() > 1e-6);
            if !drives {
                return Err(ModelError::Section {
                    index: i + 1,
                    what: "no cable ends on this section off its neutral plane, so nothing bends it".into(),
                });
            }
        }
        let offsets =
            cables.iter().flat_map(|c| sections.iter().map(move |s| c.radius * (c.angle - s.plane).cos())).collect();
        let plane_trig = sections.iter().map(|s| s.plane.sin_cos()).collect();
        Ok(Self { name: name.into(), sections, cables, tip_from_tool, offsets, plane_trig })
    }

    pub fn sections(&self) -> &[Section] {
        &self.sections
    }

    pub fn cables(&self) -> &[Cable] {
        &self.cables
    }

    /// Number of bending sections, the dimension of the configuration space.
    pub fn dof(&self) -> usize {
        self.sections.len()
    }

    /// The tool (suction cup) frame in the tip frame, when the robot file gives one.
    pub fn tip_from_tool(&self) -> Option<&Isometry3<f64>> {
        self.tip_from_tool.as_ref()
    }

    /// Offset δ of `cable` toward the bending direction of `section` (mm).
    #[inline]
    pub fn offset(&self, cable: usize, section: usize) -> f64 {
        self.offsets[cable * self.sections.len() + section]
    }

    /// (sin φ, cos φ) of section `section`'s bending plane.
    #[inline]
    pub fn plane_sin_cos(&self, section: usize) -> (f64, f64) {
        self.plane_trig[section]
    }

    /// Length of the straight robot, base to tip (mm).
    pub fn straight_length(&self) -> f64 {
        self.sections.iter().map(Section::straight_length).sum()
    }

    /// The largest body radius of any section (mm).
    pub fn max_body_radius(&self) -> f64 {
        self.sections.iter().map(|s| s.body_radius).fold(0.0, f64::max)
    }

    /// Checks that `angles` has one entry per section (what every forward-kinematics and
    /// cable-map function asks first).
    #[inline]
    pub fn check_angle_count(&self, angles: &[f64]) -> Result<(), crate::KinematicsError> {
        if angles.len() == self.sections.len() {
            Ok(())
        } else {
            Err(crate::KinematicsError::AngleCount { expected: self.sections.len(), got: angles.len() })
        }
    }

    /// Checks that `angles` has one finite entry per section, each within its limit.
    pub fn check_angles(&self, angles: &[f64]) -> Result<(), crate::KinematicsError> {
        use crate::KinematicsError as E;
        self.check_angle_count(angles)?;
        for (i, (&a, s)) in angles.iter().zip(&self.sections).enumerate() {
            if !a.is_finite() {
                return Err(E::NotFinite { index: i + 1 });
            }
            // A hair of slack so that a limit printed in degrees and read back still passes.
            if a.abs() > s.limit + 1e-12 {
                return Err(E::BeyondLimit {
                    index: i + 1,
                    angle_deg: a.to_degrees(),
                    limit_deg: s.limit.to_degrees(),
                });
            }
        }
        Ok(())
    }
}
