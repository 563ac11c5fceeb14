# The hard benchmark set (issue 15) for scenes/bench/cluttered-clinic.yaml:
#   swabplan bench scenes/bench/cluttered-clinic.yaml --queries scenes/bench/hard-queries.yaml \
#     --planner rrt-connect --seeds 100
# Every query holds the swab (153 mm, hanging from the tool) and none is a straight motion: the
# straight motion from its start to each of its goal configurations fails the certified check,
# and RRT-Connect needs a median of at least 50 expansions over seeds 0..19
# (tests/bench_hard_set.rs checks both; `cargo test --test bench_hard_set -- --ignored
# --nocapture` prints them). Format: README.md, `swabplan bench`. World frame, mm;
# angles in degrees, stage in mm. +y is the patient's right (the patient faces -x).
#
# The places the queries start and end at (the swab tip's point; "vertical": the tool and the
# swab pointing straight down, alpha1 + alpha3 = 76.53 deg as in scenes/clinic.yaml):
# - holder top:  [34.2, 0, 42.33, 0] @ 25.2: vertical, the tip 2 mm above the holder's top
#   (332.6, 0, 947), over its hole, 3.8 mm from the block: the swab just lifted out.
# - tube rim:    [2.29, 0, 74.24, 0] @ 150: vertical, the tip 5 mm above the tube's rim
#   (491.8, 0, 973.4), the clinic's `tube` pose; the reagent box stands 41 mm toward the bin.
# - tube mouth:  [4.61, 0, 71.92, 0] @ 151.9: vertical, the tip in the rim's plane (968.4) on
#   the tube's axis: 5.5 mm from the 7 mm bore's wall, a narrow passage out (up the axis).
# - bin rim, bin 13, bin deep: [35.22, 0, 41.31, 0] @ 100.6, [42.84, 0, 33.69, 0] @ 113.8,
#   [52.82, 0, 23.71, 0] @ 132.8: vertical over the bin's centre, the tip at its rim (928.4),
#   13 mm and 28 mm below it (the bin is a 70 x 80 mm open box; the lower, the narrower the
#   cone of ways out over its walls).
# - right ear, left ear: [-2.35, 12.96, -1.16, 4.2] @ 200 and [-2.35, -12.96, -1.16, -4.2] @
#   200: the tip at (790, +-89, 1200), 45 mm deep in the pocket between the side of the head
#   and the headrest's wing (y = +-100), 2.5 mm from the head: out only forward.
# - under the chin: [9.06, -13.86, 6.01, 22.04] @ 182.1: the tip at (745, 0, 1100), 2.7 mm
#   under the jaw and above the chest.
# - right shoulder: [50.92, 2.2, -55.79, 39.65] @ 300: the tip at (790, 140, 1100), over the
#   patient's right shoulder behind the face's plane.
# - before the mouth: [0, 0, 0, 0] @ 70: the straight robot, the tip 30 mm before the mouth on
#   the corridor axis (the clinic's approach).
queries:
  # --- Transfers over the cluttered table (goals as angles). ---
  # Holder to tube: the reagent box (top 1080.4) and its bottles wall off the tube's side of the
  # table, so the swab must be lifted high over them or threaded through a 21 mm gap at a box
  # end, and then lowered onto the tube's axis; the straight motion sweeps the shaft through the box.
  - name: holder-top-to-tube-mouth
    start: { angles_deg: [34.2, 0, 42.33, 0], stage: 25.2 }
    goal: { angles_deg: [4.61, 0, 71.92, 0], stage: 151.9 }
    attached: true
    expect: solved
  # The same transfer back: up out of the tube's bore first, then over or round the reagent box.
  # Seeds 37 and 53 once stalled the time scaling (a motion of ~10^6 s whose samples did not
  # fit in memory; tests/bench_hard_set.rs keeps them), e.g. `swabplan plan scenes/bench/cluttered-clinic.yaml --from
  # 4.61,0,71.92,0,151.9 --to 34.2,0,42.33,0,25.2 --deg --attached --seed 37`.
  - name: tube-mouth-to-holder-top
    start: { angles_deg: [4.61, 0, 71.92, 0], stage: 151.9 }
    goal: { angles_deg: [34.2, 0, 42.33, 0], stage: 25.2 }
    attached: true
    expect: solved
  # Bin to tube: the reagent box stands in the 22 mm gap between the two, the straight motion
  # drags the swab through it.
  - name: bin-rim-to-tube-rim
    start: { angles_deg: [35.22, 0, 41.31, 0], stage: 100.6 }
    goal: { angles_deg: [2.29, 0, 74.24, 0], stage: 150 }
    attached: true
    expect: solved
  # From 13 mm down in the bin to the tube's mouth: out over the bin's wall, over the box, down
  # the bore's axis; two pockets, one at each end.
  - name: bin-13-to-tube-mouth
    start: { angles_deg: [42.84, 0, 33.69, 0], stage: 113.8 }
    goal: { angles_deg: [4.61, 0, 71.92, 0], stage: 151.9 }
    attached: true
    expect: solved
  # Tube to 13 mm down in the bin: back over the box, then down between the bin's walls.
  - name: tube-rim-to-bin-13
    start: { angles_deg: [2.29, 0, 74.24, 0], stage: 150 }
    goal: { angles_deg: [42.84, 0, 33.69, 0], stage: 113.8 }
    attached: true
    expect: solved
  # From deep in the bin to the holder: up and out of the bin (the straight motion drags the
  # tip through the bin's wall toward the holder) and down onto the holder's hole.
  - name: bin-deep-to-holder-top
    start: { angles_deg: [52.82, 0, 23.71, 0], stage: 132.8 }
    goal: { angles_deg: [34.2, 0, 42.33, 0], stage: 25.2 }
    attached: true
    expect: solved
  # The holder to deep in the bin: over the bin's near wall and down inside it.
  - name: holder-top-to-bin-deep
    start: { angles_deg: [34.2, 0, 42.33, 0], stage: 25.2 }
    goal: { angles_deg: [52.82, 0, 23.71, 0], stage: 132.8 }
    attached: true
    expect: solved
  # Deep in the bin to the tube's mouth: out of the bin, over the reagent box, down the bore.
  - name: bin-deep-to-tube-mouth
    start: { angles_deg: [52.82, 0, 23.71, 0], stage: 132.8 }
    goal: { angles_deg: [4.61, 0, 71.92, 0], stage: 151.9 }
    attached: true
    expect: solved
  # The tube's mouth to deep in the bin: the way back.
  - name: tube-mouth-to-bin-deep
    start: { angles_deg: [4.61, 0, 71.92, 0], stage: 151.9 }
    goal: { angles_deg: [52.82, 0, 23.71, 0], stage: 132.8 }
    attached: true
    expect: solved
  # The holder to 13 mm down in the bin: the straight motion swings the tip through the bin's
  # near wall.
  - name: holder-top-to-bin-13
    start: { angles_deg: [34.2, 0, 42.33, 0], stage: 25.2 }
    goal: { angles_deg: [42.84, 0, 33.69, 0], stage: 113.8 }
    attached: true
    expect: solved
  # --- Transfers to tool and swab-tip poses (the goal's inverse kinematics gives several
  # configurations; the straight motion to every one of them fails). ---
  # The holder to the swab tip 2.4 mm inside the tube's bore (any orientation that fits).
  - name: holder-top-to-tube-tip
    start: { angles_deg: [34.2, 0, 42.33, 0], stage: 25.2 }
    goal: { swab_tip: { position: [491.8, 0, 966] } }
    attached: true
    expect: solved
  # 13 mm down in the bin to the swab tip inside the tube's bore: two pockets and the box between.
  - name: bin-13-to-tube-tip
    start: { angles_deg: [42.84, 0, 33.69, 0], stage: 113.8 }
    goal: { swab_tip: { position: [491.8, 0, 966] } }
    attached: true
    expect: solved
  # The tube to the swab tip 23 mm below the bin's rim.
  - name: tube-rim-to-bin-tip
    start: { angles_deg: [2.29, 0, 74.24, 0], stage: 150 }
    goal: { swab_tip: { position: [404.3, 0, 905] } }
    attached: true
    expect: solved
  # Out of the tube's mouth to the swab tip 7 mm above the holder's top.
  - name: tube-mouth-to-holder-tip
    start: { angles_deg: [4.61, 0, 71.92, 0], stage: 151.9 }
    goal: { swab_tip: { position: [332.6, 0, 952] } }
    attached: true
    expect: solved
  # The tube to the tool over the bin's centre (its height such that the hanging swab's tip is
  # 6 mm below the rim when vertical).
  # Seed 54 once stalled the time scaling (a motion of ~10^6 s whose samples did not
  # fit in memory; tests/bench_hard_set.rs keeps them), e.g. `swabplan plan scenes/bench/cluttered-clinic.yaml --from
  # 2.29,0,74.24,0,150 --to-tool 404.3,0,1075 --deg --attached --seed 54`.
  - name: tube-rim-to-bin-tool
    start: { angles_deg: [2.29, 0, 74.24, 0], stage: 150 }
    goal: { tool: { position: [404.3, 0, 1075] } }
    attached: true
    expect: solved
  # From deep in the bin up to the approach before the mouth: the swab tip 30 mm before the
  # mouth on the corridor axis (the clinic's approach pose), out of the bin and past the lamp's arm.
  - name: bin-deep-to-mouth-tip
    start: { angles_deg: [52.82, 0, 23.71, 0], stage: 132.8 }
    goal: { swab_tip: { position: [670.8, 0, 1207.0], axis: [0.9725, 0, -0.2329] } }
    attached: true
    expect: solved
  # --- Around the head and shoulders. ---
  # From beside the left ear to the swab tip beside the right ear: out of one pocket, round the
  # face (the straight motion goes through it) and into the other.
  - name: left-ear-to-right-ear-tip
    start: { angles_deg: [-2.35, -12.96, -1.16, -4.2], stage: 200 }
    goal: { swab_tip: { position: [790, 89, 1200] } }
    attached: true
    expect: solved
  # 13 mm down in the bin to the swab tip beside the right ear: from a pocket on the table to
  # one beside the head, over the clutter and past the lamp's arm.
  - name: bin-13-to-right-ear-tip
    start: { angles_deg: [42.84, 0, 33.69, 0], stage: 113.8 }
    goal: { swab_tip: { position: [790, 89, 1200] } }
    attached: true
    expect: solved
  # Right ear to left ear, as angles: round the front of the face.
  - name: right-ear-to-left-ear
    start: { angles_deg: [-2.35, 12.96, -1.16, 4.2], stage: 200 }
    goal: { angles_deg: [-2.35, -12.96, -1.16, -4.2], stage: 200 }
    attached: true
    expect: solved
  # From under the chin to the holder: out from between jaw and chest, back over the table's
  # clutter to the holder.
  # Seeds 53 and 92 once stalled the time scaling (a motion of ~10^6 s whose samples did not
  # fit in memory; tests/bench_hard_set.rs keeps them), e.g. `swabplan plan scenes/bench/cluttered-clinic.yaml --from
  # 9.06,-13.86,6.01,22.04,182.1 --to 34.2,0,42.33,0,25.2 --deg --attached --seed 53`.
  - name: under-chin-to-holder-top
    start: { angles_deg: [9.06, -13.86, 6.01, 22.04], stage: 182.1 }
    goal: { angles_deg: [34.2, 0, 42.33, 0], stage: 25.2 }
    attached: true
    expect: solved
  # Beside the right ear to 13 mm down in the bin.
  - name: right-ear-to-bin-13
    start: { angles_deg: [-2.35, 12.96, -1.16, 4.2], stage: 200 }
    goal: { angles_deg: [42.84, 0, 33.69, 0], stage: 113.8 }
    attached: true
    expect: solved
  # Beside the left ear to the holder.
  - name: left-ear-to-holder-top
    start: { angles_deg: [-2.35, -12.96, -1.16, -4.2], stage: 200 }
    goal: { angles_deg: [34.2, 0, 42.33, 0], stage: 25.2 }
    attached: true
    expect: solved
  # From before the mouth down into the bin: past the lamp's arm and over the reagent box.
  - name: mouth-to-bin-13
    start: { angles_deg: [0, 0, 0, 0], stage: 70 }
    goal: { angles_deg: [42.84, 0, 33.69, 0], stage: 113.8 }
    attached: true
    expect: solved
  # The tube's mouth up to beside the left ear.
  - name: tube-mouth-to-left-ear
    start: { angles_deg: [4.61, 0, 71.92, 0], stage: 151.9 }
    goal: { angles_deg: [-2.35, -12.96, -1.16, -4.2], stage: 200 }
    attached: true
    expect: solved
  # Over the right shoulder, behind the face's plane, forward round the headrest's wing and
  # down into the bin.
  - name: right-shoulder-to-bin-13
    start: { angles_deg: [50.92, 2.2, -55.79, 39.65], stage: 300 }
    goal: { angles_deg: [42.84, 0, 33.69, 0], stage: 113.8 }
    attached: true
    expect: solved
