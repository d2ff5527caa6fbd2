# Extreme materials: alpha 0 and 1 with beta 0 and 1, quadratic bodies
# dropped into water.
domain: {size: [1.0, 0.5, 0.25], cell_size: 0.0625}   # 16 x 8 x 4 cells
materials:
  water: {density: 1000}
  a0b0: {density: 800, mode: quadratic, alpha: 0, beta: 0}
  a0b1: {density: 800, mode: quadratic, alpha: 0, beta: 1}
  a1b0: {density: 800, mode: quadratic, alpha: 1, beta: 0}
  a1b1: {density: 800, mode: quadratic, alpha: 1, beta: 1}
fluids:
  - {shape: box, material: water, min: [0, 0, 0], max: [1.0, 0.125, 0.25]}
bodies:
  - {shape: box, material: a0b0, min: [0.05, 0.25, 0.06], max: [0.2, 0.4, 0.19]}
  - {shape: box, material: a0b1, min: [0.3, 0.25, 0.06], max: [0.45, 0.4, 0.19]}
  - {shape: box, material: a1b0, min: [0.55, 0.25, 0.06], max: [0.7, 0.4, 0.19]}
  - {shape: box, material: a1b1, min: [0.8, 0.25, 0.06], max: [0.95, 0.4, 0.19]}
time: {frames: 8, fps: 24, cfl: 1.0}
flip: {ratio: 0.95, particles_per_cell: 8, seed: 1}
output: {directory: out/stability/extreme_materials}
