# What accuracy costs on the default dam break: cell size, particles per cell,
# the PIC/FLIP ratio, the CFL number, the pressure tolerance and solver, the
# transfer (FLIP or APIC), the density projection's share, the pressure predicted along
# the move, the move itself and FLIP's increment beside the surface, one at a time from
# the first values. front_error is against the finest point.
scene: ../default.yaml
set: [time.frames=25]
sweep:
  domain.cell_size: [0.025, 0.05, 0.0125]
  flip.particles_per_cell: [8, 1, 27]
  flip.ratio: [0.95, 0.99, 0.8]
  time.cfl: [1.0, 0.5, 2.0]
  pressure.rtol: [1.0e-6, 1.0e-3, 1.0e-9]
  pressure.solver: [mgpcg, gamg, hypre, jacobi]
  flip.transfer: [flip, apic]
  flip.density_projection: [0.75, 0, 0.5, 1]
  flip.predict_pressure: [false, true]
  flip.move: [auto, rk2]
  flip.consistent_increment: [true, false]
metrics: [front_error, volume_drift, energy_drift]
