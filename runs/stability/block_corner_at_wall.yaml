# A floating block (density 500) in a tank barely wider than it: it tilts and a
# corner's goal lands past the side wall. Before the virtual boundary stopped
# clamped particles moving into the wall, that particle's Eq. 16 velocity grew
# every step and the run ended in NaN after 1208 steps (found by floe study).
domain: {size: [0.75, 0.75, 0.375], cell_size: 0.0234375}   # 32 x 32 x 16 cells
materials:
  water: {density: 1000}
  pine: {density: 500, mode: rigid, alpha: 1.0, bounce: 0.2, damping: 0.2}
fluids:
  - {shape: box, material: water, min: [0, 0, 0], max: [0.75, 0.3125, 0.375]}
bodies:
  - {shape: box, material: pine, min: [0.25, 0.1875, 0.0625], max: [0.5, 0.4375, 0.3125]}
time: {frames: 30, fps: 20, cfl: 1.0}
flip: {ratio: 0.9, particles_per_cell: 8, seed: 2}
pressure: {rtol: 1.0e-6}
output: {directory: out/stability/block_corner_at_wall}
