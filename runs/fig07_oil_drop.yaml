# Fig. 7: a drop of oil falls into water, mixes with it and floats back up.
# The oil is an immiscible liquid (Sec. 6): a sparse shape-matching constraint
# (alpha 0.05, beta 0.8) with the release rule of Alg. 2, and an upward force
# of 0.2 g (Sec. 7.2.5). The paper's size:
# 64^3, about 470k particles. For CI: --set domain.cell_size=0.0625 (16^3).
# With the air phase of MultiFLIP: --set air.density=1.2 (air particles fill
# the rest of the tank; about four times the particles).
domain: {size: [1.0, 1.0, 1.0], cell_size: 0.015625}
materials:
  water: {density: 1000}
  oil: {density: 800, immiscible: true, buoyancy: 0.2, release_distance: 2.0, release: paper}
fluids:
  - {shape: box, material: water, min: [0, 0, 0], max: [1.0, 0.21, 1.0]}
  - {shape: sphere, material: oil, center: [0.5, 0.6, 0.5], radius: 0.15, velocity: [0, -1, 0]}
time: {frames: 90, fps: 30, cfl: 1.0}
flip: {ratio: 0.95, particles_per_cell: 8, seed: 1}
pressure: {rtol: 1.0e-5}
output: {directory: out/fig07_oil_drop}
