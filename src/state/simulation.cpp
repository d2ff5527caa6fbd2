#include "state/simulation.hpp"

#include "solvers/cell_solver.hpp"
#include "solvers/pressure_solver.hpp"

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

}  // namespace floe
