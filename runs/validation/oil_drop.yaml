# Fig. 7 at test size: a drop of oil falls into water and floats back up
# (immiscible liquids, Sec. 6). As in the paper (Sec. 7.2.5) the oil also
# feels an upward force, a fraction of gravity. The separation test reads the
# last state.
domain: {size: [0.5, 0.75, 0.5], cell_size: 0.03125}   # 16 x 24 x 16 cells
materials:
  water: {density: 1000}
  oil: {density: 800, immiscible: true, release_distance: 2.0, release: paper, buoyancy: 0.2}
fluids:
  - {shape: box, material: water, min: [0, 0, 0], max: [0.5, 0.25, 0.5]}
  - {shape: sphere, material: oil, center: [0.25, 0.45, 0.25], radius: 0.1, velocity: [0, -1, 0]}
time: {frames: 60, fps: 30, cfl: 1.0}
flip: {ratio: 0.95, particles_per_cell: 8, seed: 1}
pressure: {rtol: 1.0e-6}
output: {directory: out/validation/oil_drop}
