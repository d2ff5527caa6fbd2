# A quasi-2-D dam break: one cell thick in z between free-slip walls, the way
# most validation cases are run. Any rank count splits x and y only.
domain: {size: [1.0, 0.5, 0.0625], cell_size: 0.0625}   # 16 x 8 x 1 cells
materials:
  water: {density: 1000}
  wood: {density: 600, mode: rigid, alpha: 1.0}
fluids:
  - {shape: box, material: water, min: [0, 0, 0], max: [0.375, 0.375, 0.0625]}
bodies:
  - {shape: box, material: wood, min: [0.625, 0.0625, 0], max: [0.8125, 0.25, 0.0625]}
time: {frames: 6, fps: 30, cfl: 1.0}
flip: {ratio: 0.95, particles_per_cell: 8, seed: 1}
output: {directory: out/stability/quasi_2d}
