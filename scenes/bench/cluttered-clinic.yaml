# Benchmark scene (not a procedure scene): the clinic (scenes/clinic.yaml, layout, head, swab,
# holder, tube, bin and platform block unchanged) with a cluttered table around the holder, the
# tube and the bin, so that free motions carrying the held swab between them, and round the
# patient's head and shoulders, need detours. The queries are scenes/bench/hard-queries.yaml:
#   swabplan bench scenes/bench/cluttered-clinic.yaml --queries scenes/bench/hard-queries.yaml \
#     --planner rrt-connect --seeds 100
# The shipped procedure is not meant to run here: the clutter stands where the guided steps
# (grasp, tube, break, release) move. Every clutter object is a room obstacle (fixed; it does
# not ride the platform's adjustments). Object positions are the centres of the shapes
# (scenes/README.md, "Obstacles"); the table top is at z = 868.4, the robot's working plane is
# y = 0, where holder (x 332.6), bin (x 404.3) and tube (x 491.8) stand; +y is the patient's
# right (the patient faces -x), and "left" and "right" in the names below are the patient's.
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
  # --- The clutter (benchmark only). ---
  # A reagent box standing on edge in the 22 mm gap between the bin (x 369.3 to 439.3) and the
  # tube's rack (x 461.8 to 521.8): 12 mm thick, 110 mm wide, top at 1080.4, 112 mm above the
  # tube's rim. A swab carried from the bin or the holder to the tube must go over it (the tip
  # above 1082.4, the tool 153 mm higher still while the swab hangs straight down) or round one
  # of its ends.
  - name: reagent_box
    pose: { position: [450.5, 0, 974.4] }
    shape: { box: { size: [12, 110, 212] } }
  # Two bottles as tall as the box beside its ends, leaving gaps of 21 mm to pass the swab
  # round it: narrow passages (the swab tip is 3 mm thick, and keeps the 2 mm margin).
  - name: bottle_right
    pose: { position: [450.5, 100, 974.4] }
    shape: { cylinder: { radius: 24, height: 212 } }
  - name: bottle_left
    pose: { position: [450.5, -100, 974.4] }
    shape: { cylinder: { radius: 24, height: 212 } }
  # A box of spare swabs behind the holder (toward the column) and a sanitiser beside it.
  - name: swab_box
    pose: { position: [270, 0, 918.4] }
    shape: { box: { size: [50, 160, 100] } }
  - name: sanitiser
    pose: { position: [332.6, 80, 948.4] }
    shape: { capsule: { radius: 22, length: 116 } }
  # A lamp's arm across y, 1050 mm high and 600 mm out, between the tube and the patient: in
  # the way of motions from the head down to the table (as in scenes/regression/cluttered_table.yaml).
  - name: lamp_arm
    pose: { position: [600, 0, 1050], rpy_deg: [90, 0, 0] }
    shape: { capsule: { radius: 12, length: 300 } }
  # The sampling chair's headrest wings beside the patient's head, x 745 to 835, their inner
  # faces at y = +-100 (the head's sides are at about y = +-79 at x = 760, wider further back):
  # a pocket about 20 mm wide on each side between the head and a wing, open toward the robot
  # (-x), so that a swab beside an ear can leave only forward.
  - name: headrest_right
    pose: { position: [790, 110, 1210] }
    shape: { box: { size: [90, 20, 160] } }
  - name: headrest_left
    pose: { position: [790, -110, 1210] }
    shape: { box: { size: [90, 20, 160] } }
  # A roll of tape and a second rack on the far side of the tube, toward the patient.
  - name: tape_roll
    pose: { position: [580, -50, 893.4] }
    shape: { sphere: { radius: 25 } }
  - name: spare_rack
    pose: { position: [560, 70, 893.4] }
    shape: { box: { size: [50, 50, 50] } }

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
