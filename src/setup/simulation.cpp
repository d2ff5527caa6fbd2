#include "floe/simulation.hpp"

#include "floe/balance.hpp"
#include "floe/body_sums.hpp"
#include "floe/cell_solver.hpp"
#include "floe/pressure_solver.hpp"
#include "floe/stages.hpp"

namespace floe {

Simulation::Simulation() = default;
Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

void make_solvers(Simulation& sim) {
  const Scene& scene = sim.scene;
  sim.pressure.reset();
  sim.heat.reset();
  sim.pressure = make_pressure_solver(sim.exec, sim.grid.view, scene.pressure, sim.dec);
  if (scene.heat.on) sim.heat = std::make_unique<CellSolver>(sim.dec, scene.heat.solver, "heat_");
}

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
