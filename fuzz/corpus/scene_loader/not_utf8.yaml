robot: robots/cruciform.yaml

base:
  position: [198.2, 0, 1320.2]
  rpy_deg: [0, 103.47, 0]

stage:
  travel: [0, 400]
  max_speed: 40
  max_accel: 200

start_deg: [0, 0, 0, 0]
start_stage: 0
margin:ÿþ€ 2

head:
  pose:
    position: [700, 0, 1200]
    rpy_deg: [0, 0, 180]
  pitch_deg: 10

swab: {}

holder:
  pose: { position: [332.6, 0, 868.4] }
  size: [40, 40, 76.6]
  hole_radius: 4
  hole_depth: