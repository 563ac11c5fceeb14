# A measured head (`--head FILE`, `swabplan schema head`): patient 63 of `swabplan sweep scenes/clinic.yaml
# --spread wide` (seed 0), written by `cargo run -p swabplan-tasks --example sweep_patients -- head
# scenes/clinic.yaml 0 63 wide`. The face turned 28° to the patient's right and 16° further chin-down
# than the clinic's head: no straight aim of the stage reaches it (the platform would have to
# move 240 mm sideways; the mount tilt swings the tray into the chest), a bent robot does.
# Sweep patient 63 (Woman): pitch -16.259 deg, yaw -28.072 deg, moved [-14.866, 39.840, 36.296] mm
pose:
  position: [685.1341693018578, 39.840193823718494, 1236.295604325353]
  rpy_deg: [0.0, 0.0, 180.0]
pitch_deg: -6.2593678819788465
yaw_deg: -28.071729659925513
size: { length: 178.6596196464905, breadth: 143.2966458114349, height: 214.38242487712625, chin_height: 42.87648497542526 }
mouth: { height: 41.37299703983614 }
oral_depth: 80.6133396638249
hard_palate: { length: 41.22273050991046 }
soft_palate: { length: 31.146063051932348 }
