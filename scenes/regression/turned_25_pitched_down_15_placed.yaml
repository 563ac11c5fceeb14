# Placed by `swabplan place` from scenes/variants/turned_25_pitched_down_15.yaml: the platform's adjustments are in platform.applied
# (mm, deg), applied when the scene is loaded; relative paths are relative to this file.
robot: ../robots/cruciform.yaml
base:
  position:
  - 198.2
  - 0
  - 1320.2
  rpy_deg:
  - 0
  - 103.47
  - 0
stage:
  travel:
  - 0
  - 400
  max_speed: 40
  max_accel: 200
start_deg:
- 0
- 0
- 0
- 0
start_stage: 0
margin: 2
head:
  pose:
    position:
    - 700
    - 0
    - 1200
    rpy_deg:
    - 0
    - 0
    - 180
  pitch_deg: -5
  yaw_deg: 25
swab: {}
holder:
  pose:
    position:
    - 332.6
    - 0
    - 868.4
  size:
  - 40
  - 40
  - 76.6
  hole_radius: 4
  hole_depth: 35
tube:
  pose:
    position:
    - 491.8
    - 0
    - 868.4
  inner_radius: 7
  outer_radius: 8
  height: 100
  medium_height: 25
  rack:
    size:
    - 60
    - 60
    - 50
table:
  pose:
    position:
    - 430
    - 0
    - 868.4
  size:
  - 420
  - 500
  - 30
discard_bin:
  pose:
    position:
    - 404.3
    - 0
    - 868.4
  size:
  - 70
  - 80
  - 60
platform:
  x:
  - -150
  - 150
  y:
  - -150
  - 150
  height:
  - -100
  - 100
  yaw_deg:
  - -35
  - 35
  tilt_deg:
  - -25
  - 25
  rides:
    holder:
    - x
    - y
    - height
    - yaw
    - tilt
    tube:
    - x
    - y
    - height
    - yaw
    - tilt
    table:
    - x
    - y
    - height
    - yaw
    - tilt
    discard_bin:
    - x
    - y
    - height
    - yaw
    - tilt
    platform_column:
    - x
    - y
    - yaw
  applied:
    x: 13.211
    y: -109.4622
    height: -74.862
    yaw_deg: -4.7608
    tilt_deg: 5.9015
obstacles:
- name: platform_column
  pose:
    position:
    - 60
    - 0
    - 640
  shape:
    box:
      size:
      - 160
      - 300
      - 1280
- name: patient_torso
  pose:
    position:
    - 840
    - 0
    - 880
  shape:
    box:
      size:
      - 240
      - 420
      - 360
task:
- kind: grasp
- kind: insert
- kind: sample
  regions:
  - posterior_wall
  - tonsil_left
  - tonsil_right
  strokes: 3
- kind: retract
- kind: tube
- kind: break
  angle_deg: 30
- kind: release
- kind: park

# Added by hand after `place --out` (the placed file carries no expectation of its own): the
# clinic's bounds (clinic.yaml); the golden file pins the exact values.
expect:
  outcome: success
  duration_s: [10.5, 90]
  displacement_bound_mm: [385, 12000]
  min_clearance: [2, 3.01]
