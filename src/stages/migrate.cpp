#include "decomposition/migrate.hpp"
#include "stages/stages.hpp"

namespace floe {

void migrate(Simulation& sim, double) {
  sim.report.migrated = migrate_particles(sim.exec, sim.dec, sim.grid.view, sim.particles);
}

}  // namespace floe
