# A river past a pier: water comes in at the left (a source kept full, moving
# at 0.5 m/s), flows past a round pier and out of the open right end, where it
# leaves the run. It levels off (runs/bench/NOTES.md, 2026-12-23). Inflow, an
# open face and a mesh obstacle.
domain:
  size: [2.0, 0.5, 0.6]      # metres: x along the river, y up, z across
  cell_size: 0.025           # 80 x 20 x 24 cells
  open: [x_max]

materials:
  water: {density: 1000}

fluids:
  - {shape: box, material: water, min: [0, 0, 0], max: [2.0, 0.11, 0.6], velocity: [0.5, 0, 0]}

sources:
  - {shape: box, material: water, min: [0, 0, 0], max: [0.1, 0.15, 0.6], velocity: [0.5, 0, 0]}

obstacles:
  # the pier (runs/pier.obj): 0.1 m across, from below the floor to above the top
  - {shape: mesh, file: pier.obj, center: [0.95, 0.25, 0.3], size: 0.6}

time:
  frames: 200
  fps: 20                    # 10 s

output:
  directory: out/river
