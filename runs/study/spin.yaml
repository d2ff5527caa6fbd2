# What keeping a spin costs (runs/validation/spin.yaml, one turn): the transfer
# (FLIP's blend or APIC) against the shape-matching constraint and the body's
# mode (linear and quadratic with beta 0.5), every pair, at two cell sizes. spin_loss is |L_end / L_0 - 1|
# of the angular momentum about the centre of mass, which nothing acting on the
# body should change.
scene: ../validation/spin.yaml
sweep:
  flip.transfer: [flip, apic]
  materials.steel.constraint: [shape_matching, macklin, rigid_fluid]
  materials.steel.mode: [rigid, linear, quadratic]
  domain.cell_size: [0.03125, 0.015625]
combine: product
metrics: [spin_loss, energy_drift]
