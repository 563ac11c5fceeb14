# Regression: the head tilted forward 15 deg (chin down), with the layout redone for this head
# as ../variants/pitch_down_15.yaml does it (its header gives the numbers): the base re-aimed
# along the corridor, the table, holder and bin moved, the tube tilted 25 deg. A clinic places
# the robot for the patient; pitch_down_15_fixed_layout.yaml is the clinic's layout. The
# corridor is along the base axis again, so the clinic's bounds hold.
# Bounds (see README.md, "Bounds"): duration >= 10.5 s: the swab tip moves at most 20 mm/s in
# the mouth zone, and the insertion alone carries it 30 + 94 mm along the corridor, the sampling
# 3 regions x 3 strokes x 10 mm; <= 90 s, 2.5 x the ~35 s of a robotic throat swab (domain.md),
# a fence rather than physics. Path length >= 385 mm: the metric counts the stage 1:1, and the
# stage must go out to at least 194 mm (the straight swab tip is 416 mm ahead of the base, the
# insertion depth 94 mm past the mouth, 516 mm ahead) and back to 0 at park; <= 12000 mm, about
# twice the clinic's plan when the suite was written, a fence against detours. Smallest
# clearance >= 2 mm, the margin; <= 3.01 mm: lifting the swab out of its holder passes the 1 mm
# shaft through the 4 mm half-width hole, 3 mm from its walls when centred (+0.01 for the f32
# collision queries).
robot: ../robots/cruciform.yaml

base:
  position: [194.4, 0, 1096.8]
  rpy_deg: [0, 78.47, 0]

stage:
  travel: [0, 400]   # mm along base z (see ../clinic.yaml: room for the 30° break)
  max_speed: 40      # mm/s: slow, near a face
  max_accel: 200     # mm/s^2

start_deg: [0, 0, 0, 0]
start_stage: 0
margin: 2

head:
  pose:
    position: [700, 0, 1200]
    rpy_deg: [0, 0, 180]   # head x (out of the mouth) toward -x, the robot
  pitch_deg: -15

swab: {}   # the commercial throat swab of domain.md: 153 mm, tip 3 x 20.5 mm, break at 80 mm

holder:
  pose: { position: [474.8, 0, 788.7] }
  size: [40, 40, 40.5]
  hole_radius: 4
  hole_depth: 35

tube:
  pose: { position: [602.4, 0, 801.4], rpy_deg: [0, -25, 0] }
  inner_radius: 7
  outer_radius: 8
  height: 100
  medium_height: 25
  rack: { size: [60, 60, 50] }

table:
  pose: { position: [500, 0, 788.7] }
  size: [420, 500, 30]

discard_bin:
  pose: { position: [407.3, 0, 788.7] }
  size: [70, 80, 60]

obstacles:
  # The platform's column behind and below the base (the carriage that moves with the stage is
  # part of the robot's base and not modelled).
  - name: platform_column
    pose: { position: [60, 0, 640] }
    shape: { box: { size: [160, 300, 1280] } }
  # The patient's shoulders and chest, under the head.
  - name: patient_torso
    pose: { position: [840, 0, 880] }
    shape: { box: { size: [240, 420, 360] } }

task:
  - { kind: grasp }
  - { kind: insert }
  - { kind: sample, regions: [posterior_wall, tonsil_left, tonsil_right], strokes: 3 }
  - { kind: retract }
  - { kind: tube }
  - { kind: break, angle_deg: 30 }
  - { kind: release }
  - { kind: park }

expect:
  outcome: success
  duration_s: [10.5, 90]
  displacement_bound_mm: [385, 12000]
  min_clearance: [2, 3.01]
