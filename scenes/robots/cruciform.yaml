# The seed paper's whole cruciform continuum robot: two series units (I: sections 1-2,
# II: sections 3-4), four sections, eight cables, each cable on its own stepper motor.
#
# From the paper: S = 50 mm per sheet; connector thicknesses d1 = 10 mm and d2 = 14 mm for the
# first and second section of a unit; cable radius 15 mm; |alpha| < 85 deg; tip sheet 0.2 mm
# thick, the other three 0.3 mm; robot radius 21 mm. The straight robot is then
# 4 x 50 + 2 x (10 + 14) = 248 mm of sections; the paper's 255 mm overall length is read as
# including the 7 mm base flange, which is not part of the kinematic chain (the base frame sits
# on its distal face).
#
# Assumptions the paper leaves open, stated here:
# - Unit II is not rotated against unit I: sections 3 and 4 bend in the planes of sections 1
#   and 2 (0 and 90 deg), as Fig. 10a shows (left-right from section 3, up-down from section 4,
#   perpendicular planes).
# - The disks have eight cable holes evenly spaced every 45 deg on the 15 mm circle. Cables 1-4
#   take 0/180/90/270 deg as in the series unit; cables 5-8 take the holes between them:
#   cables 5/6 at 45/225 deg drive section 3 (offset toward its bending direction
#   15 cos 45 deg = 10.61 mm), cables 7/8 at 135/315 deg drive section 4 (same offset).
#   Cables 5-8 pass sections 1 and 2 off their neutral planes, so their lengths also depend on
#   alpha1 and alpha2: the pass-through coupling the cable map models.
# - One straight chord per sheet (spans: 1), the paper's model. Sheet width 16 mm (not printed).
# - Drive: a 1/16-microstepped 200-step motor on a 6 mm spool; cable speed and acceleration
#   limits are conservative values for a swab robot near a face, not measured ones.
# - Tool: the suction cup's gripping face 15 mm beyond the tip face, on the tip axis.
name: cruciform
sections:
  - { arc_length: 50, connector: 10, plane_deg: 0, limit_deg: 85, spans: 1,
      sheet_thickness: 0.3, sheet_width: 16, body_radius: 21 }
  - { arc_length: 50, connector: 14, plane_deg: 90, limit_deg: 85, spans: 1,
      sheet_thickness: 0.3, sheet_width: 16, body_radius: 21 }
  - { arc_length: 50, connector: 10, plane_deg: 0, limit_deg: 85, spans: 1,
      sheet_thickness: 0.3, sheet_width: 16, body_radius: 21 }
  - { arc_length: 50, connector: 14, plane_deg: 90, limit_deg: 85, spans: 1,
      sheet_thickness: 0.2, sheet_width: 16, body_radius: 21 }
cables:
  - { name: c1, section: 1, angle_deg: 0, radius: 15 }
  - { name: c2, section: 1, angle_deg: 180, radius: 15 }
  - { name: c3, section: 2, angle_deg: 90, radius: 15 }
  - { name: c4, section: 2, angle_deg: 270, radius: 15 }
  - { name: c5, section: 3, angle_deg: 45, radius: 15 }
  - { name: c6, section: 3, angle_deg: 225, radius: 15 }
  - { name: c7, section: 4, angle_deg: 135, radius: 15 }
  - { name: c8, section: 4, angle_deg: 315, radius: 15 }
drive:
  max_speed: 30        # mm/s of cable
  max_accel: 150       # mm/s^2 of cable
  spool_radius: 6      # mm
  steps_per_rev: 3200  # 200 full steps x 16 microsteps
tip_from_tool:
  position: [0, 0, 15]
  rpy_deg: [0, 0, 0]
