# Fig. 12: a bunny of oil-like immiscible liquid (Sec. 6) is hit by a dam
# break; the two liquids mix as the water flows and then separate, the oil
# floating on the water. The oil feels an upward force of 0.2 g besides the
# pressure (Sec. 7.2.5). Paper-like size: 64^3.
# For CI: --set domain.cell_size=0.0625 (16^3).
domain: {size: [1.0, 1.0, 1.0], cell_size: 0.015625}
materials:
  water: {density: 1000}
  oil: {density: 800, immiscible: true, buoyancy: 0.2, release_distance: 2.0, release: paper}
fluids:
  - {shape: box, material: water, min: [0, 0, 0], max: [0.3, 0.6, 1.0]}
  - {shape: mesh, file: bunny.obj, center: [0.7, 0.17, 0.5], size: 0.35, material: oil}
time: {frames: 120, fps: 30, cfl: 1.0}
flip: {ratio: 0.95, particles_per_cell: 8, seed: 1}
pressure: {rtol: 1.0e-5}
output: {directory: out/fig12_oil_bunny}
