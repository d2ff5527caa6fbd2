# Decomposition edge case: all the water in the low-x half, so on 2 ranks
# (cut along x) one rank starts with no particles at all.
domain: {size: [1.0, 0.25, 0.125], cell_size: 0.03125}   # 32 x 8 x 4 cells
materials:
  water: {density: 1000}
fluids:
  - {shape: box, material: water, min: [0, 0, 0], max: [0.25, 0.125, 0.125]}
time: {frames: 6, fps: 24, cfl: 1.0}
flip: {ratio: 0.95, particles_per_cell: 8, seed: 1}
output: {directory: out/stability/one_rank_empty}
