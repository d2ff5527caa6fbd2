# Melting a whole body, which sits across the middle of the tank, where the
# rank boundary lies on 2 ranks: a hot bath melts the block to the last particle.
domain: {size: [0.5, 0.25, 0.125], cell_size: 0.03125}   # 16 x 8 x 4 cells
materials:
  water: {density: 1000, diffusivity: 5.0e-3}
  ice: {density: 1000, mode: rigid, diffusivity: 5.0e-3, melting_point: 0, melts_into: water}
fluids:
  - {shape: box, material: water, min: [0, 0, 0], max: [0.5, 0.125, 0.125], temperature: 80}
bodies:
  - {shape: box, material: ice, min: [0.19, 0.03, 0.03], max: [0.31, 0.1, 0.1], temperature: -1}
heat:
  sources:
    - {shape: box, min: [0, 0, 0], max: [0.5, 0.03125, 0.125], temperature: 80}
time: {frames: 12, fps: 24, cfl: 1.0}
flip: {ratio: 0.95, particles_per_cell: 8, seed: 1}
output: {directory: out/stability/melt_whole_body}
