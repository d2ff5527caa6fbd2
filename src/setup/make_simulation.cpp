#include "setup/make_simulation.hpp"

#include "setup/rebalance.hpp"
#include "stages/body_sums.hpp"
#include "stages/stages.hpp"
#include "state/make_grid.hpp"

namespace floe {

Simulation make_simulation(const Scene& scene, MPI_Comm comm, const Exec& ex) {
  Simulation sim;
  sim.scene = scene;
  sim.materials = material_table(scene);
  sim.exec = ex;
  // Each rank's box must be deep enough to mirror a neighbour's ghost layers.
  sim.dec = decompose(comm, scene.cells, scene.ranks, kGhost + 1);
  sim.grid = make_grid(ex, scene, sim.dec);
  sim.halo = Halo(ex, sim.dec, sim.grid.view);
  sim.particles.columns = ParticleColumns{scene.heat.on, !scene.bodies.empty(), scene.flip.apic};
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
    sim.bodies.push_back(body);
  }
  seed_particles(sim);
  // The rank grid and cut planes where the particles are (domain.balance),
  // before anything is built from them.
  if (scene.balance.start) rebalance(sim);
  build_body_rest(sim);
  build_level_set(sim, 0.0);  // so the initial state is measured like every later one
  return sim;
}

}  // namespace floe
