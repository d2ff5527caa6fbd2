# A rigid block of density 500 kg/m^3 in a tank of water: it settles with half
# its height under the surface (Archimedes). It starts at that draft, so the
# test sees whether the equilibrium holds. Used by the physics tests.
domain: {size: [0.75, 0.75, 0.375], cell_size: 0.03125}   # 24 x 24 x 12 cells
materials:
  water: {density: 1000}
  pine: {density: 500, mode: rigid, alpha: 1.0, bounce: 0.2, damping: 0.2}
fluids:
  - {shape: box, material: water, min: [0, 0, 0], max: [0.75, 0.3125, 0.375]}
bodies:
  - {shape: box, material: pine, min: [0.25, 0.1875, 0.0625], max: [0.5, 0.4375, 0.3125]}
time: {frames: 60, fps: 20, cfl: 1.0}
flip: {ratio: 0.9, particles_per_cell: 8, seed: 2}
pressure: {rtol: 1.0e-6}
output: {directory: out/floating_block}
