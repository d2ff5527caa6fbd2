# What accuracy costs for the oil drop (runs/validation/oil_drop.yaml): cell
# size, the release distance c of Alg. 2, the release rule and the transfer.
scene: ../validation/oil_drop.yaml
set: [time.frames=30]
sweep:
  domain.cell_size: [0.03125, 0.0625, 0.015625]
  materials.oil.release_distance: [2.0, 1.0, 3.0]
  materials.oil.release: [paper, conservative]
  flip.transfer: [flip, apic]
  flip.density_projection: [0.75, 0, 0.5, 1]
metrics: [volume_drift, energy_drift]
