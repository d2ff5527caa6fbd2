# What accuracy costs for a floating rigid block (runs/validation/floating_block.yaml):
# cell size, particles per cell, the shape-matching mode, the constraint and the
# transfer (FLIP or APIC) and the density projection's share.
scene: ../validation/floating_block.yaml
set: [time.frames=30]
sweep:
  domain.cell_size: [0.03125, 0.0625, 0.0234375]
  flip.particles_per_cell: [8, 27]
  materials.pine.mode: [rigid, linear, quadratic]
  materials.pine.constraint: [shape_matching, macklin, rigid_fluid]
  flip.transfer: [flip, apic]
  flip.density_projection: [0.75, 0, 0.5, 1]
metrics: [rigid_error, penetration, volume_drift, energy_drift]
