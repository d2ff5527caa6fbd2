# Large steps: a fixed dt of 0.1 s, far over the stable one; floe splits it into
# substeps that keep the CFL limit.
domain: {size: [0.5, 0.25, 0.125], cell_size: 0.03125}   # 16 x 8 x 4 cells
materials:
  water: {density: 1000}
fluids:
  - {shape: box, material: water, min: [0, 0, 0], max: [0.2, 0.2, 0.125]}
time: {frames: 5, fps: 10, dt: 0.1}
flip: {ratio: 0.95, particles_per_cell: 8, seed: 1}
output: {directory: out/stability/fixed_dt_too_large}
