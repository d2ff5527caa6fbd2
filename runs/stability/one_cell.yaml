# Decomposition edge case: every particle in one cell, at the middle of the
# tank (on the rank boundary on 2 ranks).
domain: {size: [0.5, 0.25, 0.125], cell_size: 0.03125}   # 16 x 8 x 4 cells
materials:
  water: {density: 1000}
fluids:
  - {shape: box, material: water, min: [0.25, 0.125, 0.0625], max: [0.28125, 0.15625, 0.09375]}
time: {frames: 6, fps: 24, cfl: 1.0}
flip: {ratio: 0.95, particles_per_cell: 8, seed: 1}
output: {directory: out/stability/one_cell}
