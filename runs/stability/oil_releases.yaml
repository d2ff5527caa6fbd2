# An immiscible oil drop with c = 1 (Alg. 2): every particle beyond the mean
# distance from the centre is released, so releases happen all the time.
domain: {size: [0.5, 0.5, 0.25], cell_size: 0.03125}   # 16 x 16 x 8 cells
materials:
  water: {density: 1000}
  oil: {density: 800, immiscible: true, buoyancy: 0.2, release_distance: 1.0, release: paper}
fluids:
  - {shape: box, material: water, min: [0, 0, 0], max: [0.5, 0.2, 0.25]}
  - {shape: sphere, material: oil, center: [0.25, 0.35, 0.125], radius: 0.09, velocity: [0, -2, 0]}
time: {frames: 12, fps: 24, cfl: 1.0}
flip: {ratio: 0.95, particles_per_cell: 8, seed: 1}
output: {directory: out/stability/oil_releases}
