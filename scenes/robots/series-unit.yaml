# One series unit of the seed paper (section 3): two bending sections in a cruciform
# arrangement, four cables. Numbers from section 3.3: S = 50 mm, d1 = 10 mm, d2 = 14 mm,
# r1 = r2 = 15 mm, |alpha| < 85 deg.
#
# Conventions (see kinematics/src/section.rs): section 1 bends about y0, a positive angle moving
# its end toward +x (plane 0 deg); section 2 bends about y3, toward +y (plane 90 deg). Cable 1
# (theta = 0) shortens for positive alpha1, as in eq. (35); cable 2 (180 deg) is its antagonist,
# eq. (36); cables 3 and 4 (90 and 270 deg) pass section 1 on its neutral plane and drive
# section 2, eqs. (41) and (42).
#
# Assumptions the paper leaves open, stated here:
# - the cable runs as one straight chord over each sheet (spans: 1), the paper's model;
# - sheet widths (not printed) are taken as 16 mm; both sheets of a unit are 0.3 mm thick;
# - the body (disks, cable guides) has the whole robot's printed radius, 21 mm.
name: series-unit
sections:
  - { arc_length: 50, connector: 10, plane_deg: 0, limit_deg: 85, spans: 1,
      sheet_thickness: 0.3, sheet_width: 16, body_radius: 21 }
  - { arc_length: 50, connector: 14, plane_deg: 90, limit_deg: 85, spans: 1,
      sheet_thickness: 0.3, sheet_width: 16, body_radius: 21 }
cables:
  - { name: l1, section: 1, angle_deg: 0, radius: 15 }
  - { name: l2, section: 1, angle_deg: 180, radius: 15 }
  - { name: l3, section: 2, angle_deg: 90, radius: 15 }
  - { name: l4, section: 2, angle_deg: 270, radius: 15 }
