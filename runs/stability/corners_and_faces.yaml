# Decomposition edge case: blocks in the corners thrown into them, so particles
# sit on the domain's corners and faces.
domain: {size: [0.5, 0.25, 0.125], cell_size: 0.03125}   # 16 x 8 x 4 cells
materials:
  water: {density: 1000}
fluids:
  - {shape: box, material: water, min: [0, 0, 0], max: [0.0625, 0.0625, 0.0625], velocity: [-3, -3, -3]}
  - {shape: box, material: water, min: [0.4375, 0.1875, 0.0625], max: [0.5, 0.25, 0.125], velocity: [3, 3, 3]}
  - {shape: box, material: water, min: [0, 0.1875, 0.0625], max: [0.0625, 0.25, 0.125], velocity: [-3, 3, 3]}
  - {shape: box, material: water, min: [0.4375, 0, 0], max: [0.5, 0.0625, 0.0625], velocity: [3, -3, -3]}
  - {shape: box, material: water, min: [0.2, 0.1, 0], max: [0.3, 0.15, 0.03125], velocity: [0, 0, -3]}
time: {frames: 6, fps: 24, cfl: 1.0}
flip: {ratio: 0.95, particles_per_cell: 8, seed: 1}
output: {directory: out/stability/corners_and_faces}
