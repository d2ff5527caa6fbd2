# Water at rest in a closed tank: the pressure must be rho g (H - y). The
# accuracy study sweeps the cell size on it (runs/study/tiny_hydrostatic.yaml).
domain: {size: [0.5, 0.5, 0.5], cell_size: 0.03125}
materials:
  water: {density: 1000}
fluids:
  - {shape: box, material: water, min: [0, 0, 0], max: [0.5, 0.3, 0.5]}
time: {frames: 6, fps: 24, cfl: 1.0}
flip: {ratio: 0.95, particles_per_cell: 8, seed: 1}
pressure: {rtol: 1.0e-8}
output: {directory: out/validation/hydrostatic}
