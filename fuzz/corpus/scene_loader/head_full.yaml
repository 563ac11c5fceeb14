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
margin: 2

head:
  pose:
    position: [700, 0, 1200]
    rpy_deg: [0, 0, 180]
  pitch_deg: 10
  yaw_deg: 0
  size: { length: 188, breadth: 150, height: 225, chin_height: 45 }
  mouth: { width: 50, height: 45 }
  oral_depth: 88
  lips: { thickness: 10, height: 15 }
  teeth: { crown_height: 10, alveolar_height: 8, incisor_thickness: 8, arch_width: 54, arch_depth: 45, molar_width: 10 }
  tongue: { width: 40, dorsum_height: 6, thickness: 35, base_drop: 18, base_from_wall: 6 }
  hard_palate: { length: 45, height: 20, thickness: 10 }
  soft_palate: { length: 34, thickness: 9, angle_deg: 45 }
  uvula: { length: 12.5, width: 8 }
  cheeks: { thickness: 20 }
  palatoglossal_arches: { gap: 27, thickness: 6, depth: 15, from_wall: 24 }
  tonsils: { gap: 22.4, radius: 7, height: 24, from_wall: 13 }
  posterior_wall: { thickness: 20, width: 90, palatopharyngeal_gap: 15.5, fold_thickness: 6 }
  nose: { protrusion: 20, width: 34, length: 50 }

swab: {}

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
