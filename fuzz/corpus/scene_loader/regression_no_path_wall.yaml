# Regression: a free motion that does not exist. A 2 mm wall (x in [-1, 1]) stands over the
# robot from z = 50 mm up to 1050 mm and 1 m to either side. Start [85, 0, 40, 0] deg and goal
# [-85, 0, -40, 0] deg are clear of it (section 1's centre line, bent 85 deg, passes at least 26
# mm from the wall's lower edge, more than the 21 mm body radius plus the 2 mm margin; the rest
# of the robot is farther out). But alpha1 must pass 0 to change sign, and with alpha1 = 0
# section 1's connector reaches z = 60, inside the wall, whatever the other angles: no
# collision-free motion joins them. Expected: the move fails, no_path, after the iteration limit
# given here (1000, to keep the suite fast).
robot: robots/cruciform.yaml

# The robot standing straight up at the origin, no stage; the head, holder and tube 3 m away.
base: { position: [0, 0, 0] }
start_deg: [85, 0, 40, 0]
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
  - name: wall
    pose: { position: [0, 0, 550] }
    shape: { box: { size: [2, 2000, 1000] } }
task:
  - { kind: move, to: { angles_deg: [-85, 0, -40, 0] } }

expect:
  outcome: { failure: no_path, step: move }
  reason_contains: "no path found in 1000 iterations"
  iterations: 1000
