# Fig. 13a: rigid-fluid coupling in the scene Fig. 13 shares: a solid of
# stiffness 1.0 drops into a pool. The paper's size: 64^3, about 460k particles.
# For a quick look: --set domain.cell_size=0.03125 (32^3).
domain: {size: [1.0, 1.0, 1.0], cell_size: 0.015625}
materials:
  water: {density: 1000}
  solid: {density: 700, mode: rigid, alpha: 1.0, bounce: 0.3, damping: 0.1}
fluids:
  - {shape: box, material: water, min: [0, 0, 0], max: [1.0, 0.2, 1.0]}
bodies:
  - {shape: box, material: solid, min: [0.35, 0.55, 0.35], max: [0.65, 0.85, 0.65]}
time: {frames: 60, fps: 30, cfl: 1.0}
flip: {ratio: 0.95, particles_per_cell: 8, seed: 1}
pressure: {rtol: 1.0e-5}
output: {directory: out/fig13a_rigid}
