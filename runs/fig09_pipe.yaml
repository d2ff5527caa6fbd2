# Fig. 9: water poured into a pipe of plastic film two particle layers thick,
# clamped at its top end; the water runs through it and falls to the floor.
# CI size (about 8k particles, like the paper's 8k); the paper's grid is
# 64^2 x 96: --set domain.cell_size=0.015625 with the pipe's wall made
# 0.015625 thick (--set bodies.0.inner_radius=0.084375).
domain: {size: [1.0, 1.5, 1.0], cell_size: 0.03125}   # 32 x 48 x 32 cells
materials:
  water: {density: 1000}
  film: {density: 900, mode: quadratic, alpha: 0.5, beta: 0.3, bounce: 0.2, damping: 0.3}
fluids:
  - {shape: cylinder, material: water, center: [0.5, 1.2, 0.5], radius: 0.09, height: 0.3, axis: y,
     velocity: [0, -1, 0]}
bodies:
  - {shape: cylinder, material: film, center: [0.5, 0.6, 0.5], radius: 0.1, inner_radius: 0.06875,
     height: 0.5, axis: y, clamp: {min: [0, 0.8, 0], max: [1, 0.85, 1]}}
time: {frames: 45, fps: 30, cfl: 1.0}
flip: {ratio: 0.95, particles_per_cell: 8, seed: 1}
output: {directory: out/fig09_pipe}
