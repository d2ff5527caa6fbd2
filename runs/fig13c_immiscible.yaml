# Fig. 13c: the scene of Fig. 13a/b with an immiscible liquid (Sec. 6, Alg. 2)
# in place of the solid: it drops into the pool, spreads and floats. The
# paper's size: 64^3, about 460k particles.
# For a quick look: --set domain.cell_size=0.03125 (32^3).
domain: {size: [1.0, 1.0, 1.0], cell_size: 0.015625}
materials:
  water: {density: 1000}
  oil: {density: 700, immiscible: true, buoyancy: 0.2, release_distance: 2.0, release: paper}
fluids:
  - {shape: box, material: water, min: [0, 0, 0], max: [1.0, 0.2, 1.0]}
  - {shape: box, material: oil, min: [0.35, 0.55, 0.35], max: [0.65, 0.85, 0.65]}
time: {frames: 60, fps: 30, cfl: 1.0}
flip: {ratio: 0.95, particles_per_cell: 8, seed: 1}
pressure: {rtol: 1.0e-5}
output: {directory: out/fig13c_immiscible}
