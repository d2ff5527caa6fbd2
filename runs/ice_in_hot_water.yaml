# An ice block floats in hot water and melts particle by particle; what is left
# keeps its shape. Temperatures in degrees Celsius. Ice and water share a
# density here: a particle's mass follows its material, and melting keeps mass.
domain: {size: [0.75, 0.5, 0.5], cell_size: 0.03125}   # 24 x 16 x 16 cells
materials:
  water: {density: 1000, diffusivity: 2.0e-4}
  ice: {density: 1000, mode: rigid, diffusivity: 2.0e-4, melting_point: 0, melts_into: water}
fluids:
  - {shape: box, material: water, min: [0, 0, 0], max: [0.75, 0.22, 0.5], temperature: 60}
bodies:
  - {shape: box, material: ice, min: [0.28, 0.12, 0.16], max: [0.47, 0.31, 0.34], temperature: -10}
heat:
  solver: {solver: jacobi, rtol: 1.0e-8}
time: {frames: 60, fps: 20, cfl: 1.0}
flip: {ratio: 0.95, particles_per_cell: 8, seed: 1}
output: {directory: out/ice_in_hot_water}
