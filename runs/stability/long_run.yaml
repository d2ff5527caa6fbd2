# A long run of a small scene: 10,000 steps of 1 ms of a sloshing tank.
domain: {size: [0.25, 0.25, 0.125], cell_size: 0.03125}   # 8 x 8 x 4 cells
materials:
  water: {density: 1000}
fluids:
  - {shape: box, material: water, min: [0, 0, 0], max: [0.125, 0.15625, 0.125]}
time: {frames: 100, fps: 10, dt: 0.001}
flip: {ratio: 0.95, particles_per_cell: 8, seed: 1}
output: {directory: out/stability/long_run}
