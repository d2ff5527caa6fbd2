#include "setup/make_simulation.hpp"

#include "setup/rebalance.hpp"
#include "setup/seed_lattice.hpp"
#include "stages/body_sums.hpp"
#include "stages/stages.hpp"
#include "state/make_grid.hpp"

namespace floe {

namespace {

/// With the density projection (flip.density_projection), the seeding's
/// jitter leaves cells a few percent over- and under-full, and the liquid's
/// filled volume 3 % under its particles' (the default scene): sweeps of the
/// projection alone, moving no velocity, settle them before the first step,
/// so the run's first filled volume is the liquid's.
void settle_seeding(Simulation& sim) {
  // 8 sweeps: the default scene's first filled volume 0.9963 of its particles'
  // (0.9707 unsettled; 0.9874, 0.9926, 0.9974 after 1, 2, 4 one-sided sweeps).
  const int sweeps = 8;
  build_level_set(sim, 0.0);  // each sweep builds it again from where it left the particles
  for (int i = 0; i < sweeps; ++i) {
    if (sim.dec.size > 1) migrate(sim, 0.0);  // p2g's sums take the particles in owned cells
    p2g(sim, 0.0);                             // the faces' coefficients
    if (sim.scene.air >= 0) p2g_air(sim, 0.0);
    project_density_by(sim, 1.0, 0.0);
  }
  if (sim.dec.size > 1) migrate(sim, 0.0);
  follow_seeded_velocities(sim);
}

}  // namespace

Simulation make_simulation(const Scene& scene, MPI_Comm comm, const Exec& ex) {
  Simulation sim;
  sim.scene = scene;
  sim.materials = material_table(scene);
  sim.exec = ex;
  // Each rank's box must be deep enough to mirror a neighbour's ghost layers.
  sim.dec = decompose(comm, scene.cells, scene.ranks, kGhost + 1);
  sim.grid = make_grid(ex, scene, sim.dec);
  sim.halo = Halo(ex, sim.dec, sim.grid.view);
  sim.particles.columns = ParticleColumns{scene.heat.on, !scene.bodies.empty(), scene.affine()};
  sim.particles.bind(ex);
  make_solvers(sim);
  for (const BodySpec& b : scene.bodies) {
    Body body;
    const Material& m = scene.materials[b.material];
    body.material = b.material;
    body.mode = m.mode;
    body.constraint = m.constraint;
    body.alpha = m.alpha;
    body.beta = m.beta;
    body.immiscible = m.immiscible;
    body.shape = b.shape;
    body.clamped = b.clamped;
    for (int a = 0; a < 3; ++a) body.clamp_lo[a] = b.clamp_lo[a], body.clamp_hi[a] = b.clamp_hi[a];
    for (int a = 0; a < 3; ++a) body.velocity[a] = b.velocity[a];  // its centre's, as seeded
    sim.bodies.push_back(body);
  }
  seed_particles(sim);
  for (const SourceSpec& src : scene.sources)
    sim.flow.source_cells.push_back(covered_cells(src.shape, scene));
  for (const Shape& sink : scene.sinks) sim.flow.sink_cells.push_back(covered_cells(sink, scene));
  sim.flow.owed.assign(scene.sources.size(), 0.0);
  // The rank grid and cut planes where the particles are (domain.balance),
  // before anything is built from them.
  if (scene.balance.start) rebalance(sim);
  build_body_rest(sim);
  if (scene.flip.density_projection > 0) settle_seeding(sim);
  build_level_set(sim, 0.0);  // so the initial state is measured like every later one
  return sim;
}

}  // namespace floe
