# The default scene of the whole throat-swab procedure: the cruciform robot on its mobile
# platform with an insertion stage, a seated patient, and a table with the swab holder, the tube
# in its rack and a discard bin. World frame: floor at z = 0, z up; the patient sits at +x
# facing -x (toward the robot). Units: mm, degrees where a field ends in _deg.
#
# How the layout was chosen (planner/tests/scene_clinic.rs checks each point with the robot's
# forward kinematics):
# - Head: the mouth opening's centre at 1200 mm (a seated adult), the head tilted back 10 deg
#   ("head tilted slightly back", domain.md). With the default anatomy the corridor from the
#   opening to the posterior wall dips 3.47 deg below the head's x axis, so in the world it runs
#   into the mouth at 13.47 deg below horizontal.
# - Robot base: aimed along that corridor (base z = the corridor direction: pitch 90 + 13.47
#   deg), on the corridor's line 516 mm before the mouth centre. With the stage along base z,
#   inserting along the corridor is a pure stage motion with the robot straight: the straight
#   robot (248 mm) + tool (15 mm) + swab (153 mm) = 416 mm, so the swab tip is 100 mm before the
#   mouth at stage 0, at the opening at stage 100 and at the posterior wall at stage ~198.
#   Travel 0-400 mm: the insertion needs ~200, but the default 30 deg break does not fit in
#   250: after `tube` the stage sits at ~210 and levering the handle away from the base drives
#   it further out (it ran out at ~9 deg with 250; toward the base alpha1 hits 85 deg at ~22,
#   sideways travel ran out at ~21). The base's x axis then points (nearly) down, so sections 1 and
#   3 (bending plane 0) bend the robot downward, toward the table.
# - Pointing the tool straight down takes alpha1 + alpha3 = 90 - 13.47 = 76.53 deg. Shifting the
#   split between alpha1 and alpha3 at that sum keeps the tool vertical while moving it down
#   and back; with the stage making up the horizontal drift, the tool can move straight down by
#   about 100 mm. That is how the swab is lifted out of the holder and lowered into the tube.
# - Holder: under the tool at alpha = [58.27, 0, 18.27, 0] deg and stage 70: tool at
#   (332.6, 0, 1063.0), so the standing swab's handle end is there and its tip end 153 mm lower,
#   at 910.0, resting on the hole's floor (35 mm deep, block 76.6 mm tall on the table).
# - Tube: under the tool at alpha = [2.27, 0, 74.27, 0] deg and stage 150 (tool at
#   (491.8, 0, 1126.4)): the held swab's tip is 5 mm above the rim. Lowering it until the break
#   point (80 mm from the tip) is at the rim takes 85 mm, within the ~100 mm available.
#   The tube stands upright: tilting it was not needed.
# - The table top (868.4 mm) follows from the tube: rim 5 mm under the tip, 100 mm tube.
# - Discard bin: between the holder and the rack, under the tool at alpha = [2.27, 0, 74.27, 0]
#   deg and stage 60 (tool at (404.3, 0, 1147.4)); the 73 mm handle left after the break hangs
#   well above its rim.
# - The holder, bin and rack lie in the robot's vertical plane (y = 0), at increasing stage
#   positions in the order they are used after sampling (tube after the mouth, bin nearest),
#   all far below the straight robot's path to the mouth.
robot: robots/cruciform.yaml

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
