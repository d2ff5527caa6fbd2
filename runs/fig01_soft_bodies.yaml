# Fig. 1 of the paper at CI size: soft bodies over a range of stiffness alpha and
# elasticity beta drop into a shallow pool. Paper size: 390k particles on 64^3
# (--set domain.cell_size=0.015625 gives 64 x 32 x 32 cells).
domain: {size: [1.0, 0.5, 0.5], cell_size: 0.03125}   # 32 x 16 x 16 cells
materials:
  water: {density: 1000}
  stiff:   {density: 600, mode: rigid, alpha: 1.0}
  linear:  {density: 600, mode: linear, alpha: 0.5, beta: 0.5}
  jelly:   {density: 600, mode: quadratic, alpha: 0.2, beta: 0.8}
  putty:   {density: 600, mode: quadratic, alpha: 0.05, beta: 0.3}
fluids:
  - {shape: box, material: water, min: [0, 0, 0], max: [1.0, 0.125, 0.5]}
bodies:
  - {shape: box, material: stiff, min: [0.08, 0.25, 0.15], max: [0.22, 0.39, 0.35]}
  - {shape: sphere, material: linear, center: [0.38, 0.32, 0.25], radius: 0.08}
  - {shape: box, material: jelly, min: [0.55, 0.25, 0.15], max: [0.69, 0.39, 0.35]}
  - {shape: cylinder, material: putty, center: [0.84, 0.32, 0.25], radius: 0.07, height: 0.14, axis: y}
time: {frames: 40, fps: 20, cfl: 1.0}
flip: {ratio: 0.95, particles_per_cell: 8, seed: 1}
pressure: {rtol: 1.0e-6}
output: {directory: out/fig01_soft_bodies}
