# A bubble of air rises through water (MultiFLIP air phase, density ratio
# 1000:1). The tank is closed; air fills whatever the water leaves.
domain: {size: [0.5, 1.0, 0.125], cell_size: 0.03125}   # 16 x 32 x 4 cells
materials:
  water: {density: 1000}
air:
  density: 1.2
  bubbles:
    - {shape: sphere, center: [0.25, 0.25, 0.0625], radius: 0.1}
fluids:
  - {shape: box, material: water, min: [0, 0, 0], max: [0.5, 0.75, 0.125]}
time: {frames: 15, fps: 30, cfl: 1.0}
flip: {ratio: 0.95, particles_per_cell: 8, seed: 1}
pressure: {rtol: 1.0e-6}
output: {directory: out/validation/bubble}
