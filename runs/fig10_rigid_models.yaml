# Fig. 10 / Table 2: a dam break hits a floating rigid cube; the cube's
# constraint is switched to compare the three rigid models:
#   --set materials.wood.constraint=shape_matching | macklin | rigid_fluid
# This is the paper's size: 64^3 cells, about 460k particles (Table 2).
# For a quick look: --set domain.cell_size=0.03125 (32^3, about 58k particles).
domain: {size: [1.0, 1.0, 1.0], cell_size: 0.015625}
materials:
  water: {density: 1000}
  wood: {density: 600, mode: rigid, constraint: shape_matching, bounce: 0.3, damping: 0.1}
fluids:
  - {shape: box, material: water, min: [0, 0, 0], max: [0.4, 0.55, 1.0]}
  - {shape: box, material: water, min: [0.4, 0, 0], max: [1.0, 0.05, 1.0]}
bodies:
  - {shape: box, material: wood, min: [0.6, 0.05, 0.4], max: [0.8, 0.25, 0.6]}
time: {frames: 40, fps: 20, cfl: 1.0}
flip: {ratio: 0.95, particles_per_cell: 8, seed: 1}
pressure: {rtol: 1.0e-5}
output: {directory: out/fig10_rigid_models}
