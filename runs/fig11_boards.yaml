# Fig. 11: a dam break runs through two static boards and meets several
# deformable objects of different stiffness. CI size (48 x 24 x 24); the paper's
# run is 96^2 x 192 with 2.11M particles: --set domain.cell_size=0.0052083 and a
# domain of [2, 0.5, 0.5] scaled accordingly.
domain: {size: [1.5, 0.75, 0.75], cell_size: 0.03125}
materials:
  water: {density: 1000}
  rubber: {density: 700, mode: quadratic, alpha: 0.4, beta: 0.7}
  gel: {density: 700, mode: linear, alpha: 0.1, beta: 0.9}
  plank: {density: 600, mode: rigid}
fluids:
  - {shape: box, material: water, min: [0, 0, 0], max: [0.4, 0.6, 0.75]}
obstacles:
  - {shape: box, min: [0.55, 0, 0.15], max: [0.6, 0.3, 0.3]}
  - {shape: box, min: [0.55, 0, 0.45], max: [0.6, 0.3, 0.6]}
bodies:
  - {shape: sphere, material: rubber, center: [0.9, 0.12, 0.2], radius: 0.09}
  - {shape: box, material: gel, min: [0.85, 0.02, 0.45], max: [1.0, 0.17, 0.6]}
  - {shape: box, material: plank, min: [1.2, 0.02, 0.25], max: [1.4, 0.08, 0.5]}
time: {frames: 60, fps: 30, cfl: 1.0}
flip: {ratio: 0.95, particles_per_cell: 8, seed: 1}
output: {directory: out/fig11_boards}
