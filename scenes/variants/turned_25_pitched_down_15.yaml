# Variant of ../clinic.yaml with the clinic's layout and platform block unchanged: the head
# turned 25 deg (yaw, to the patient's left) and pitched 15 deg further chin-down (pitch -5
# instead of 10). `swabplan place` finds the platform's placement for it
# (../regression/turned_25_pitched_down_15_placed.yaml is the result).
robot: ../robots/cruciform.yaml

base:
  position: [198.2, 0, 1320.2]
  rpy_deg: [0, 103.47, 0]

stage:
  travel: [0, 400]   # mm along base z
  max_speed: 40      # mm/s: slow, near a face
  max_accel: 200     # mm/s^2

start_deg: [0, 0, 0, 0]
start_stage: 0
margin: 2

head:
  pose:
    position: [700, 0, 1200]
    rpy_deg: [0, 0, 180]   # head x (out of the mouth) toward -x, the robot
  pitch_deg: -5
  yaw_deg: 25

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

# The mobile platform's adjustments before the procedure starts (`swabplan place` searches
# them; `run` plans at `applied`, here none: the layout above). Ranges relative to this file's
# layout: floor x, y (mm, world axes), column height (mm, world z), yaw about the vertical
# through the base origin, mount tilt about the base's y axis through the base origin:
#   world_from_base' = T(x, y, height) . Rz_about(base origin, yaw) . world_from_base . Ry(tilt)
# A solid riding a subset of the adjustments moves by the same formula, the others at zero.
# What rides: the tray (holder, tube and rack, bin and the table under them) is bolted to the
# robot's mount and rides all five, so grasp, tube, break and release are the same motions in
# the base frame whatever the placement (a tube tilted up to 25 deg with 25 mm of medium, as
# variants/pitch_down_15.yaml already has it). The column stands on the floor: it rides x, y
# and yaw (its telescoping part and the mount are not modelled, like the stage's carriage).
platform:
  x: [-150, 150]
  y: [-150, 150]
  height: [-100, 100]
  yaw_deg: [-35, 35]
  tilt_deg: [-25, 25]
  rides:
    holder: [x, y, height, yaw, tilt]
    tube: [x, y, height, yaw, tilt]
    table: [x, y, height, yaw, tilt]
    discard_bin: [x, y, height, yaw, tilt]
    platform_column: [x, y, yaw]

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
  # The seed paper's section 5 procedure; step kinds and their parameters: scenes/README.md
  # (`task`), checked when the scene is loaded.
  - { kind: grasp }
  - { kind: insert }
  - { kind: sample, regions: [posterior_wall, tonsil_left, tonsil_right], strokes: 3 }
  - { kind: retract }
  - { kind: tube }
  - { kind: break, angle_deg: 30 }
  - { kind: release }
  - { kind: park }
