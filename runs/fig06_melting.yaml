# Fig. 6: a solid melts beside a heat source while hot water pours onto it.
# The paper's bowl is a thick box here. CI size; the paper's run has 120k fluid
# particles on 64^3: --set domain.cell_size=0.015625.
domain: {size: [1.0, 1.0, 1.0], cell_size: 0.03125}   # 32^3
materials:
  water: {density: 1000, diffusivity: 5.0e-4}
  wax: {density: 1000, mode: quadratic, alpha: 0.5, beta: 0.5, diffusivity: 5.0e-4,
        melting_point: 40, melts_into: water}
fluids:
  - {shape: cylinder, material: water, center: [0.45, 0.75, 0.5], radius: 0.08, height: 0.3, axis: y,
     velocity: [0, -1, 0], temperature: 90}
bodies:
  - {shape: box, material: wax, min: [0.3, 0.0, 0.3], max: [0.7, 0.2, 0.7], temperature: 20}
heat:
  sources: [{shape: box, min: [0.75, 0.0, 0.3], max: [0.9, 0.3, 0.7], temperature: 120}]
time: {frames: 60, fps: 30, cfl: 1.0}
flip: {ratio: 0.95, particles_per_cell: 8, seed: 1}
output: {directory: out/fig06_melting}
