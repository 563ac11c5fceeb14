# Regression: a `move` to a configuration whose tool is inside a cabinet. The robot stands
# straight up at the origin; at angles [40, 0, 40, 0] deg its tool is at (194.4, 0, 142.7) mm
# (forward kinematics, checked by hand with the constant-curvature arcs of the README), the
# centre of the 60 mm box. The straight start is 143 mm away from it. Expected: the move fails,
# goal_in_collision, the target not keeping the margin.
robot: robots/cruciform.yaml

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
obstacles:
  - name: cabinet
    pose: { position: [194.4, 0, 142.7] }
    shape: { box: { size: [60, 60, 60] } }
task:
  - { kind: move, to: { angles_deg: [40, 0, 40, 0] } }

expect:
  outcome: { failure: goal_in_collision, step: move }
  reason_contains: "does not keep the margin"
