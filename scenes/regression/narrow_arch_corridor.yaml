# Regression: a narrow corridor between the palatoglossal arches: 8 mm apart (domain.md's 27.0
# +- 4.3 mm for snorers; 8 mm is far below, near the loader's minimum of 2 x (1.5 mm tip radius
# + 2 mm margin) = 7 mm). The insertion must pass the arches with the tip centred: its clearance
# there is 8 / 2 - 1.5 = 2.5 mm. The task leaves out `sample`: a 10 mm lateral stroke cannot
# pass the shaft between 8 mm arches with the margin (it would need about 2 x (5 + 1 + 2) = 16
# mm); insertion, retraction and the rest are pinned.
# Bounds: duration >= 12 s: the insertion and the retraction each carry the tip 30 + 94 mm in
# the 20 mm/s zone (6.2 s each); <= 90 s as the clinic. Path length as the clinic. Smallest
# clearance in [2, 2.51]: the margin, and the 2.5 mm at the arches (+0.01 for f32).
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
  palatoglossal_arches: { gap: 8 }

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
  - { kind: retract }
  - { kind: tube }
  - { kind: break, angle_deg: 30 }
  - { kind: release }
  - { kind: park }

expect:
  outcome: success
  duration_s: [12, 90]
  displacement_bound_mm: [385, 12000]
  min_clearance: [2, 2.51]
