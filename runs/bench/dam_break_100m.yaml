# Does 100M particles fit one 80 GB card: a 512 x 256 x 256 dam break, the
# column 1 x 0.75 x 1 of a 2 x 1 x 1 m tank, 8 particles per cell (about 100.7M).
domain: {size: [2.0, 1.0, 1.0], cell_size: 0.00390625}
materials:
  water: {density: 1000}
fluids:
  - {shape: box, material: water, min: [0, 0, 0], max: [1.0, 0.75, 1.0]}
time: {frames: 50, fps: 25, cfl: 1.0}
flip: {ratio: 0.95, particles_per_cell: 8, seed: 1}
pressure: {rtol: 1.0e-6}
output: {directory: out/dam_break_100m}
