# A layer of oil under water rises through it and ends floating on top
# (immiscible liquids, Sec. 6). The tank is narrow, so the oil can cover the
# whole surface. The test checks the separation: the oil's centre of mass above
# the water's, and under 5 % of the oil below the water's surface.
domain: {size: [0.5, 1.0, 0.125], cell_size: 0.03125}   # 16 x 32 x 4 cells
materials:
  water: {density: 1000}
  oil: {density: 800, immiscible: true, release_distance: 2.0, release: paper}
fluids:
  - {shape: box, material: oil, min: [0, 0, 0], max: [0.5, 0.125, 0.125]}
  - {shape: box, material: water, min: [0, 0.125, 0], max: [0.5, 0.5, 0.125]}
time: {frames: 90, fps: 30, cfl: 1.0}
flip: {ratio: 0.95, particles_per_cell: 8, seed: 1}
pressure: {rtol: 1.0e-6}
output: {directory: out/validation/oil_rises}
