# The CPU target scene of the performance benchmark: a 64^3 dam break, the
# column 0.4 x 0.6 x 1 of the domain, 8 particles per cell (503,296 particles).
domain: {size: [1.0, 1.0, 1.0], cell_size: 0.015625}
materials:
  water: {density: 1000}
fluids:
  - {shape: box, material: water, min: [0, 0, 0], max: [0.4, 0.6, 1.0]}
time: {frames: 50, fps: 25, cfl: 1.0}
flip: {ratio: 0.95, particles_per_cell: 8, seed: 1}
pressure: {rtol: 1.0e-6}
output: {directory: out/dam_break_64}
