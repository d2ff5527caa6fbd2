# Fig. 8: water poured onto a plastic (quadratic, soft) bunny. The pour is a
# falling column of water above the bunny. CI size; the paper's run has 80k
# fluid particles on 64^3: --set domain.cell_size=0.015625.
domain: {size: [1.0, 1.0, 1.0], cell_size: 0.03125}   # 32^3
materials:
  water: {density: 1000}
  plastic: {density: 900, mode: quadratic, alpha: 0.3, beta: 0.6, bounce: 0.2, damping: 0.3}
fluids:
  - {shape: cylinder, material: water, center: [0.5, 0.8, 0.5], radius: 0.08, height: 0.3, axis: y, velocity: [0, -1.5, 0]}
bodies:
  - {shape: mesh, file: bunny.obj, center: [0.5, 0.2, 0.5], size: 0.4, material: plastic}
time: {frames: 60, fps: 30, cfl: 1.0}
flip: {ratio: 0.95, particles_per_cell: 8, seed: 1}
output: {directory: out/fig08_bunny_pour}
