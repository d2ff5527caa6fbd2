# The CI study: water at rest at three cell sizes. The hydrostatic error
# should shrink as the cells do (the test checks the trend).
scene: ../validation/hydrostatic.yaml
sweep:
  domain.cell_size: [0.125, 0.0625, 0.03125]
metrics: [hydrostatic_error, volume_drift, energy_drift]
