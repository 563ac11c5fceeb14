# Variant of ../clinic.yaml without an insertion stage: the platform is parked with the base
# where the clinic's stage would put it at 150 mm (base moved 150 mm along the corridor), so the
# straight robot holds the swab tip 50 mm inside the mouth. Without the stage, reaching deeper,
# retracting and lowering the swab into the tube can only come from bending (which shortens the
# reach and moves the tool along curves), so some steps may be infeasible here: the variant is
# for testing how the planner copes, not a layout every step is known to work in. The holder,
# tube and bin are where the clinic has them.
robot: robots/cruciform.yaml

base:
  position: [344.1, 0, 1285.2]   # the clinic base moved 150 mm along its z axis
  rpy_deg: [0, 103.47, 0]


start_deg: [0, 0, 0, 0]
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
