# Regression: the clinic with a cluttered table: two bottles, a spare rack, a box of swabs, a
# roll of tape and a sanitiser beside the robot's working plane, and a lamp's arm (a 24 mm bar
# across y, 1050 mm high, 600 mm out) in the way of the free motion that carries the held swab
# from the mouth down to the tube, which must detour round it. Where the clutter was tried
# nearer the guided motions it blocked them instead (behind the tube it stops the break's lever,
# over the bin the release): those guided steps have one geometry each. The clutter changes no
# step's geometry, so the clinic's bounds hold.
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
robot: robots/cruciform.yaml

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
  # The clutter on and over the table. Bottles, boxes and a second rack stand beside the
  # robot's working plane (y = 0, where holder, bin and tube are); the lamp's arm crosses the
  # path the held swab takes from the mouth down to the tube.
  - name: bottle_left
    pose: { position: [380, 110, 958.4] }
    shape: { cylinder: { radius: 30, height: 180 } }
  - name: bottle_right
    pose: { position: [470, -120, 943.4] }
    shape: { cylinder: { radius: 30, height: 150 } }
  - name: spare_rack
    pose: { position: [491.8, 95, 893.4] }
    shape: { box: { size: [60, 60, 50] } }
  - name: swab_box
    pose: { position: [300, -105, 888.4] }
    shape: { box: { size: [100, 80, 40] } }
  - name: tape_roll
    pose: { position: [600, -60, 893.4] }
    shape: { sphere: { radius: 25 } }
  - name: sanitiser
    pose: { position: [580, 130, 928.4] }
    shape: { capsule: { radius: 20, length: 80 } }
  - name: lamp_arm
    pose: { position: [600, 0, 1050], rpy_deg: [90, 0, 0] }
    shape: { capsule: { radius: 12, length: 300 } }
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
