# Regression: free space: the robot alone (the head, holder and tube 3 m away), three free
# motions: to [40, 0, 40, 0] deg, to [-30, 30, -30, -30] deg, and back to the straight park.
# Bounds, from the robot file's drives (30 mm/s, 150 mm/s^2 of cable) and the chord cable model
# of the README, worked by hand: the largest cable change of each move needs at least d/v + v/a
# (d >= v^2/a) or 2 sqrt(d/a): 0.751 + 1.058 + 0.642 = 2.45 s; <= 20 s, a fence. Path length >=
# the tool's straight-line travel, 228.6 + 354.4 + 181.9 = 764.9 mm (the metric bounds every
# robot point's travel); <= 5000 mm, a fence. Smallest clearance: >= the 2 mm margin, <= 3000 mm
# (nothing but the robot itself is nearer than ~2.7 m).
robot: ../robots/cruciform.yaml

# The robot standing straight up at the origin, no stage; the head, holder and tube 3 m away.
base: { position: [0, 0, 0] }
start_deg: [0, 0, 0, 0]
margin: 2
head: { pose: { position: [3000, 0, 0] } }
holder: { pose: { position: [-3000, 0, 0] }, size: [40, 40, 70], hole_radius: 4, hole_depth: 35 }
tube:
  pose: { position: [0, 3000, 0] }
  inner_radius: 7
  outer_radius: 8
  height: 100
  medium_height: 20
  rack: { size: [60, 60, 50] }

task:
  - { kind: move, to: { angles_deg: [40, 0, 40, 0] } }
  - { kind: move, to: { angles_deg: [-30, 30, -30, -30] } }
  - { kind: park }

expect:
  outcome: success
  duration_s: [2.4, 20]
  displacement_bound_mm: [760, 5000]
  min_clearance: [2, 3000]
