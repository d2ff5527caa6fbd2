# Density ratio 1000:1: a water column thrown at the far wall through air
# (MultiFLIP), a violent splash in a closed tank.
domain: {size: [0.5, 0.375, 0.125], cell_size: 0.03125}   # 16 x 12 x 4 cells
materials:
  water: {density: 1000}
air: {density: 1.2}
fluids:
  - {shape: box, material: water, min: [0, 0, 0], max: [0.1875, 0.25, 0.125], velocity: [3, 0, 0]}
time: {frames: 12, fps: 24, cfl: 1.0}
flip: {ratio: 0.95, particles_per_cell: 8, seed: 1}
pressure: {rtol: 1.0e-6}
output: {directory: out/stability/air_splash}
