# A stiff rigid body (alpha = 1) thrown at the floor at 20 m/s, and another
# thrown at a third body at 20 m/s, over a shallow pool.
domain: {size: [1.0, 0.5, 0.25], cell_size: 0.0625}   # 16 x 8 x 4 cells
materials:
  water: {density: 1000}
  steel: {density: 2000, mode: rigid, alpha: 1.0, bounce: 0.5}
fluids:
  - {shape: box, material: water, min: [0, 0, 0], max: [1.0, 0.125, 0.25]}
bodies:
  - {shape: box, material: steel, min: [0.1, 0.3, 0.06], max: [0.25, 0.45, 0.19], velocity: [0, -20, 0]}
  - {shape: box, material: steel, min: [0.4, 0.2, 0.06], max: [0.55, 0.35, 0.19], velocity: [20, 0, 0]}
  - {shape: box, material: steel, min: [0.75, 0.2, 0.06], max: [0.9, 0.35, 0.19]}
time: {frames: 6, fps: 30, cfl: 1.0}
flip: {ratio: 0.95, particles_per_cell: 8, seed: 1}
output: {directory: out/stability/fast_rigid_bodies}
