# Dam break: a column of water collapses in a closed tank (single phase, free
# surface). The scene `floe run` uses when you try floe for the first time.
domain:
  size: [1.0, 0.6, 0.4]      # metres: x, y (up), z
  cell_size: 0.025           # 40 x 24 x 16 cells

gravity: [0, -9.81, 0]

materials:
  water: {density: 1000}

fluids:
  - shape: box
    material: water
    min: [0.0, 0.0, 0.0]
    max: [0.4, 0.45, 0.4]

time:
  frames: 50
  fps: 25                    # 2 s of simulated time
  cfl: 1.0

flip:
  ratio: 0.95                # a of Eq. 3: 0.95 FLIP, 0.05 PIC
  particles_per_cell: 8
  seed: 1
  density_projection: 0.75   # particles moved out of over-full cells, into holes (the default)

pressure:
  solver: mgpcg
  rtol: 1.0e-6

output:
  directory: out/default
