# Regression: the face turned 20 deg to the patient's right (yaw_deg -20), and the clinic placed
# for it: every object of ../clinic.yaml (base, holder, tube, table, bin, column, torso) turned
# by the same -20 deg about the vertical through the mouth centre (700, 0, 1200), positions c +
# Rz(-20) (p - c), each pose's yaw + -20 (the base: rpy [0, 103.47, -20]). As world_from_head =
# pose Rz(yaw) Ry(-pitch) and the pose's own turn is about the same vertical, this is the clinic
# rigidly turned: every relative pose is the clinic's (to the 0.1 um of the rounded positions),
# so the outcome and the bounds are the clinic's, and the plan should differ from it only by
# rounding (compare the golden files). yaw_right_20.yaml keeps the clinic's layout instead.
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
  position: [228.4622, 171.6257, 1320.2]
  rpy_deg: [0, 103.47, -20]

stage:
  travel: [0, 400]   # mm along base z
  max_speed: 40      # mm/s
  max_accel: 200     # mm/s^2

start_deg: [0, 0, 0, 0]
start_stage: 0
margin: 2

head:
  pose:
    position: [700, 0, 1200]
    rpy_deg: [0, 0, 180]   # head x (out of the mouth) toward -x, the robot
  pitch_deg: 10
  yaw_deg: -20

swab: {}

holder:
  pose: { position: [354.7569, 125.6582, 868.4], rpy_deg: [0, 0, -20] }
  size: [40, 40, 76.6]
  hole_radius: 4
  hole_depth: 35

tube:
  pose: { position: [504.3560, 71.2086, 868.4], rpy_deg: [0, 0, -20] }
  inner_radius: 7
  outer_radius: 8
  height: 100
  medium_height: 25
  rack: { size: [60, 60, 50] }

table:
  pose: { position: [446.2830, 92.3454, 868.4], rpy_deg: [0, 0, -20] }
  size: [420, 500, 30]

discard_bin:
  pose: { position: [422.1329, 101.1354, 868.4], rpy_deg: [0, 0, -20] }
  size: [70, 80, 60]

obstacles:
  - name: platform_column
    pose: { position: [98.5967, 218.8929, 640], rpy_deg: [0, 0, -20] }
    shape: { box: { size: [160, 300, 1280] } }
  - name: patient_torso
    pose: { position: [831.5570, -47.8828, 880], rpy_deg: [0, 0, -20] }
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
