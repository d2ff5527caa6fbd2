# Degenerate bodies on a lattice of particles (jitter 0): one particle, a line,
# a plane, and a tiny quadratic body of 2 x 2 x 2 particles, falling into water.
# Particle centres sit at (k + 1/2) h / 2: 1, 8, 12 x 6 and 2 x 2 x 2 particles.
domain: {size: [0.5, 0.5, 0.25], cell_size: 0.0625}   # 8 x 8 x 4 cells
materials:
  water: {density: 1000}
  rigid: {density: 800, mode: rigid}
  soft: {density: 800, mode: linear, alpha: 0.5, beta: 0.5}
  squishy: {density: 800, mode: quadratic, alpha: 0.5, beta: 0.5}
fluids:
  - {shape: box, material: water, min: [0, 0, 0], max: [0.5, 0.125, 0.25]}
bodies:
  - {shape: box, material: rigid, min: [0.1, 0.41, 0.1], max: [0.12, 0.43, 0.12]}
  - {shape: box, material: soft, min: [0.2, 0.41, 0.1], max: [0.45, 0.43, 0.12]}
  - {shape: box, material: rigid, min: [0.05, 0.32, 0.03], max: [0.45, 0.34, 0.22]}
  - {shape: box, material: squishy, min: [0.1, 0.2, 0.1], max: [0.17, 0.26, 0.17]}
time: {frames: 8, fps: 24, cfl: 1.0}
flip: {ratio: 0.95, particles_per_cell: 8, seed: 1, jitter: 0}
output: {directory: out/stability/degenerate_bodies}
