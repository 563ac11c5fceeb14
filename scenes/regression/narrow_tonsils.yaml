# Regression: tonsils 11.2 mm apart (domain.md's 22.4 - 2 x 5.6 mm), everything else the
# clinic's. Across the posterior wall (the wall's own stroke direction, between the tonsils) no
# 10 mm stroke keeps the tip's capsule 2 mm (the margin) from the tonsils, whatever the window
# (the centred one comes to 1.48 mm of tonsil_left). Until issue 11 that was the end: `sample`
# failed, infeasible. Now the stroke adapts (tasks::steps::stroke): at full length it is turned
# in the wall's plane first, and turned 75 deg (nearly up and down the wall, between the
# tonsils) the full 10 mm stroke at the full press fits; the tonsils are wiped as in the
# clinic. Expected: success; bounds as mouth_36's (the clinic's procedure with other strokes).
robot: ../robots/cruciform.yaml

base:
  position: [198.2, 0, 1320.2]
  rpy_deg: [0, 103.47, 0]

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
  tonsils: { gap: 11.2 }

swab: {}   # the commercial throat swab of domain.md: 153 mm, tip 3 x 20.5 mm, break at 80 mm

holder:
  pose: { position: [332.6, 0, 868.4] }
  size: [40, 40, 76.6]
  hole_radius: 4
  hole_depth: 35

tube:
  pose: { position: [491.8, 0, 868.4] }
  inner_radius: 7
  outer_radius: 8
  height: 100
  medium_height: 25
  rack: { size: [60, 60, 50] }

table:
  pose: { position: [430, 0, 868.4] }
  size: [420, 500, 30]

discard_bin:
  pose: { position: [404.3, 0, 868.4] }
  size: [70, 80, 60]

obstacles:
  - name: platform_column
    pose: { position: [60, 0, 640] }
    shape: { box: { size: [160, 300, 1280] } }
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
