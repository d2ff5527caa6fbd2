# A thin shell of two particle layers (one cell thick), clamped at both ends,
# under a pouring stream of water.
domain: {size: [0.5, 0.5, 0.25], cell_size: 0.03125}   # 16 x 16 x 8 cells
materials:
  water: {density: 1000}
  sheet: {density: 1000, mode: quadratic, alpha: 0.5, beta: 0.5, bounce: 0.2}
fluids:
  - {shape: cylinder, material: water, center: [0.25, 0.4, 0.125], radius: 0.05, height: 0.15, axis: y, velocity: [0, -2, 0]}
bodies:
  - shape: box
    material: sheet
    min: [0.0625, 0.1875, 0.03125]
    max: [0.4375, 0.21875, 0.21875]
    clamp: {min: [0, 0, 0], max: [0.09375, 0.5, 0.25]}
time: {frames: 10, fps: 24, cfl: 1.0}
flip: {ratio: 0.95, particles_per_cell: 8, seed: 1}
output: {directory: out/stability/thin_shell}
