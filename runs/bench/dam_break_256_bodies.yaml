# The large benchmark scene: a 256^3 dam break (column 0.4 x 0.6 x 0.65 of the
# domain, about 20.9M particles) that meets a rigid box and a soft sphere.
domain: {size: [1.0, 1.0, 1.0], cell_size: 0.00390625}
materials:
  water: {density: 1000}
  wood: {density: 600, mode: rigid}
  rubber: {density: 800, mode: quadratic, alpha: 0.4, beta: 0.7}
fluids:
  - {shape: box, material: water, min: [0, 0, 0], max: [0.4, 0.6, 0.65]}
bodies:
  - {shape: box, material: wood, min: [0.6, 0.02, 0.2], max: [0.75, 0.17, 0.35]}
  - {shape: sphere, material: rubber, center: [0.7, 0.12, 0.6], radius: 0.1}
time: {frames: 50, fps: 25, cfl: 1.0}
flip: {ratio: 0.95, particles_per_cell: 8, seed: 1}
pressure: {rtol: 1.0e-6}
output: {directory: out/dam_break_256_bodies}
