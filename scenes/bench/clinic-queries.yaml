# Benchmark queries for the clinic scene (`swabplan bench scenes/clinic.yaml --queries
# scenes/bench/clinic-queries.yaml`): one query per kind of goal, besides the built-in four. Format:
# README.md, `swabplan bench`. World frame, mm; angles in degrees.
queries:
  # Bend the robot a little, with the stage forward: a goal given as angles (and stage).
  - name: park-to-bent
    start: park
    goal: { angles_deg: [20, 0, 10, 0], stage: 40 }
    attached: false
    expect: solved
  # Back again from there, holding the swab.
  - name: bent-to-park-holding
    start: { angles_deg: [20, 0, 10, 0], stage: 40 }
    goal: { angles_deg: [0, 0, 0, 0], stage: 0 }
    attached: true
    expect: solved
  # The tool where it holds the swab on the corridor axis 30 mm before the mouth (the built-in
  # `park-to-mouth` goal, here without the swab): the swab tip's point below minus 153 mm (the
  # swab's length) along the axis: (670.8 - 153 x 0.9725, 0, 1207.0 + 153 x 0.2329).
  - name: park-to-mouth-tool
    goal:
      tool: { position: [522.0, 0, 1242.6], axis: [0.9725, 0, -0.2329], position_tolerance: 1, axis_tolerance_deg: 5 }
    attached: false
    expect: solved
  # The held swab's tip 30 mm in front of the mouth centre (700, 0, 1200), on the corridor
  # axis, 13.47 deg below horizontal into the mouth: (700 - 30 cos 13.47, 0, 1200 + 30 sin
  # 13.47) = (670.8, 0, 1207.0).
  - name: park-to-mouth-swab-tip
    goal:
      swab_tip: { position: [670.8, 0, 1207.0], axis: [0.9725, 0, -0.2329] }
    attached: true
    expect: solved
  # The swab tip inside the patient's torso (a box centred at (840, 0, 880)): no motion ends there.
  - name: swab-tip-in-torso
    goal:
      swab_tip: { position: [840, 0, 900] }
    attached: true
    expect: no_solution
