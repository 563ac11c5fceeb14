# Regression: the ball of the seed paper's Fig. 10b (planner/tests/pipeline_ball.rs): the robot
# straight up at the origin, a 10 mm ball 275 mm above the base, over the straight tool (at 263
# mm; ball and margin block it). Start bent [0.6, 0, 0.6, 0] rad = 34.377 deg, a `move` to the
# mirror image [-0.6, 0, -0.6, 0] and back (`park`): each crossing must pass the tool over,
# round or under the ball.
# Bounds, worked by hand: each crossing changes cables c5/c6 by 25.08 mm (chord model), at least
# 25.08 / 30 + 30 / 150 = 1.036 s: duration >= 2.07 s; <= 20 s, a fence. Path length >= twice
# the tool's straight travel between the mirror images, 2 x 355.7 = 711.5 mm; <= 5000, a fence.
# Smallest clearance >= the 2 mm margin, <= 187 mm: the start's tip is 187.1 mm from the ball's
# surface.
robot: robots/cruciform.yaml

# The robot standing straight up at the origin, no stage; the head, holder and tube 3 m away.
base: { position: [0, 0, 0] }
start_deg: [34.3774677, 0, 34.3774677, 0]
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
  - { name: ball, pose: { position: [0, 0, 275] }, shape: { sphere: { radius: 10 } } }
task:
  - { kind: move, to: { angles_deg: [-34.3774677, 0, -34.3774677, 0] } }
  - { kind: park }

expect:
  outcome: success
  duration_s: [2.0, 20]
  displacement_bound_mm: [710, 5000]
  min_clearance: [2, 187]
