#include "setup/rebalance.hpp"

#include <cstdio>

#include "decomposition/migrate.hpp"
#include "stages/stages.hpp"
#include "state/make_grid.hpp"

namespace floe {

void apply_cuts(Simulation& sim, const Int3& dims, const Cuts& cuts) {
  Decomposition d = decompose(sim.dec.comm, sim.dec.cells, dims, cuts);
  d.clock = sim.dec.clock;  // the run's communication time goes on
  redistribute_particles(sim.exec, d, sim.scene.h, sim.particles);
  MacGrid grid = make_grid(sim.exec, sim.scene, d, sim.time);
  // The pressure is the next solve's first guess: it moves with its cells, so a
  // re-cut costs the solver no iterations.
  redistribute_cells(sim.dec, sim.grid.view, sim.grid.pressure, d, grid.view, grid.pressure);
  sim.dec = d;
  sim.grid = std::move(grid);
  sim.halo = Halo(sim.exec, sim.dec, sim.grid.view);
  sim.halo.gather({HaloField::at_centres(sim.grid.pressure)});
  make_solvers(sim);
  build_level_set(sim, 0.0);
}

bool rebalance(Simulation& sim, double ahead) {
  if (sim.dec.size == 1) return false;
  std::array<std::vector<double>, 3> work =
      work_planes(sim.exec, sim.dec, sim.particles, sim.scene.h);
  const Int3& want = sim.scene.ranks;
  GridCut g{sim.dec.dims, {}, 0};
  if (want[0] * want[1] * want[2] == 0) {
    // Halfway from an even share to the imbalance that calls the next re-cut:
    // the flow drifts a while before it does.
    double good = 1 + 0.5 * (sim.scene.balance.above - 1);
    g = grid_for_work(sim.dec.cells, grids_by_halo(sim.dec.cells, sim.dec.size, kGhost + 1), work,
                      good, [&](const Int3& d, const Cuts& c) {
                        return particle_imbalance(sim.exec, sim.dec, sim.particles, sim.scene.h, d,
                                                  c, ahead);
                      });
  } else {
    g.cuts = cuts_by_work(work, g.dims, kGhost + 1);
  }
  if (g.dims == sim.dec.dims && g.cuts == sim.dec.counts) return false;
  if (g.dims != sim.dec.dims && sim.step > 0 && sim.dec.rank == 0)
    std::fprintf(
        stderr,
        "floe: step %lld: rank grid %d x %d x %d -> %d x %d x %d (busiest rank %.3f of the mean)\n",
        (long long)sim.step + 1, sim.dec.dims[0], sim.dec.dims[1], sim.dec.dims[2], g.dims[0],
        g.dims[1], g.dims[2], g.imbalance);
  apply_cuts(sim, g.dims, g.cuts);
  ++sim.recuts;
  return true;
}

}  // namespace floe
