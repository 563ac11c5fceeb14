# Regression: the head tilted forward 15 deg (chin down) with the clinic's layout unchanged. The
# corridor then rises 11.5 deg into the mouth, 25 deg off the robot's axis, and the
# pre-insertion pose (the swab tip 30 mm before the mouth on that corridor, its axis along it)
# is out of the robot's reach at every stage position: the honest answer is this failure, at
# `insert`, reported as unreachable. A clinic places the robot for the patient: see
# pitch_down_15.yaml for the re-laid scene.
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
  pitch_deg: -15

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

# The clinic's platform (see ../clinic.yaml): `run` plans this file's layout (no `applied`);
# `swabplan place` searches these adjustments (pitch_down_15_placed.yaml is its result).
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
  outcome: { failure: unreachable, step: insert }
  reason_contains: "the pre-insertion pose (30 mm before the mouth on the corridor) is out of reach"
