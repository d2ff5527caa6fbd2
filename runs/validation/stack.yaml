# A static stack of two liquids, heavy under light, in a closed tank with air
# above (or the free surface with --set-less runs of the oil case). Nothing
# should move: the test measures the spurious speed the solve creates.
domain: {size: [0.5, 0.5, 0.125], cell_size: 0.03125}   # 16 x 16 x 4 cells
materials:
  water: {density: 1000}
  oil: {density: 800}
fluids:
  - {shape: box, material: water, min: [0, 0, 0], max: [0.5, 0.1875, 0.125]}
  - {shape: box, material: oil, min: [0, 0.1875, 0], max: [0.5, 0.375, 0.125]}
time: {frames: 15, fps: 30, cfl: 1.0}
flip: {ratio: 0.95, particles_per_cell: 8, seed: 1}
pressure: {rtol: 1.0e-8}
output: {directory: out/validation/stack}
