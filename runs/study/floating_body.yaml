# What accuracy costs for a floating rigid block (runs/validation/floating_block.yaml):
# cell size, particles per cell, the shape-matching mode, the constraint and the
# transfer (FLIP or APIC).
scene: ../validation/floating_block.yaml
set: [time.frames=30]
sweep:
  domain.cell_size: [0.03125, 0.0625, 0.0234375]
  flip.particles_per_cell: [8, 27]
  materials.pine.mode: [rigid, linear, quadratic]
  materials.pine.constraint: [shape_matching, macklin, rigid_fluid]
  flip.transfer: [flip, apic]
metrics: [rigid_error, penetration, volume_drift, energy_drift]
