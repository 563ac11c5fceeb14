# Regression: tonsils 8 mm apart (domain.md's 22.4 mm less 2.6 SD of 5.6 mm, above the loader's
# 7 mm: twice the 1.5 mm tip radius and the 2 mm margin), everything else the clinic's. The
# posterior wall is wiped with a full stroke turned between the tonsils; the tonsils cannot be:
# the approach to either tonsil's surface brings the tip's capsule within 2 mm (the margin) of the
# other, for every stroke the sample step may try (down to the 6 mm minimum, turned, at less
# press, windows slid), so adapting the stroke cannot help. Expected: `sample` fails, infeasible,
# naming tonsil_left and the limiting gap (swab_tip vs tonsil_right, short of the margin).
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
  tonsils: { gap: 8 }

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
  outcome: { failure: infeasible, step: sample }
  reason_contains: "tonsil_left: no stroke window fits down to the minimum stroke of 6 mm"
