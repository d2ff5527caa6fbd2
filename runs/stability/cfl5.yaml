# Large steps: a dam break at CFL 5 (each step lets particles cross five cells).
domain: {size: [0.5, 0.25, 0.125], cell_size: 0.03125}   # 16 x 8 x 4 cells
materials:
  water: {density: 1000}
fluids:
  - {shape: box, material: water, min: [0, 0, 0], max: [0.2, 0.2, 0.125]}
time: {frames: 12, fps: 12, cfl: 5.0}
flip: {ratio: 0.95, particles_per_cell: 8, seed: 1}
output: {directory: out/stability/cfl5}
