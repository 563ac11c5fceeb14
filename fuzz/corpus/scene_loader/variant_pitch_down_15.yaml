# Variant of ../clinic.yaml (same robot file, same stage): the head tilted forward 15 deg (chin
# down) instead of back 10. With the clinic's base the corridor would be 25 deg off the robot's
# axis (it rises into the mouth), so the layout is redone for this head the way ../clinic.yaml
# does it (the numbers below come from the robot's forward kinematics on this scene):
# - Head: as in the clinic but pitch -15 deg. The corridor dips 3.47 deg below the head's x
#   axis, so in the world it runs into the mouth rising 15 - 3.47 = 11.53 deg above horizontal,
#   direction (0.980, 0, 0.200).
# - Robot base: aimed along that corridor (base z = the corridor direction: pitch 90 - 11.53 =
#   78.47 deg), on the corridor's line 516 mm before the mouth centre (700, 0, 1200). As in the
#   clinic, inserting is a pure stage motion with the robot straight: the swab tip is 100 mm
#   before the mouth at stage 0, at the opening at stage 100, at the posterior wall at ~198. The
#   base's x axis points (nearly) down, so sections 1 and 3 bend the robot toward the table.
#   This base is the clinic's turned by -25 deg about y (and moved).
# - Pointing the tool straight down now takes alpha1 + alpha3 = 90 + 11.53 = 101.53 deg, so
#   alpha1 >= 16.53 (alpha3 <= 85), and lowering a vertical swab by shifting the split (the stage
#   cancelling the drift, but rising 0.2 mm per mm) leaves too little of section 1's range for the
#   30 deg break: with an upright tube the break failed with section 1 at its limit.
# - Tube: therefore tilted 25 deg, its rim toward the robot, so that relative to the base it is
#   where the clinic's tube is (turned with the base, and 50 mm nearer along the stage): under
#   the tool at alpha = [2.27, 0, 74.27, 0] deg and stage 100 (tool at (493.4, 0, 1035.3)) the
#   held swab is on the tube's axis with its tip 5 mm above the rim; lowering and the break are
#   the clinic's motions relative to the base. The rack (tilted with it) stands on a wedge, not
#   modelled; its lowest edge (788.7 mm) sets the table top.
# - Holder: under the tool at alpha = [44, 0, 57.53, 0] deg and stage 150: tool at
#   (474.8, 0, 947.2), so the standing swab's tip end is at 794.2, on the hole's floor (35 mm
#   deep, block 40.5 mm tall on the table). The lift (tip end to the margin + 5 mm above the
#   top: 42 mm) fits: alpha1 down to 16.53, stage back to ~129, raises the tool ~49 mm.
# - Discard bin: nearest the base, under the tool at alpha = [17, 0, 84.53, 0] deg and stage 60
#   (tool at (407.3, 0, 981.6)); the 73 mm handle left after the break hangs well above its rim
#   (848.7).
# - The holder, bin and rack lie in the robot's vertical plane (y = 0), all far below the
#   straight robot's path to the mouth. Obstacles and task as in the clinic.
robot: robots/cruciform.yaml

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
