#include "floe/balance.hpp"

#include <cmath>

#include "decomposition/migrate.hpp"
#include "floe/for_each.hpp"
#include "floe/stages.hpp"

namespace floe {

namespace {
// What a cell costs beside a particle: the grid stages visit every cell of a
// rank's box (level set, extrapolation, clearing), cheaply; a liquid cell holds
// 8 particles by default.
constexpr double kCellWork = 0.2;
}  // namespace

RankBalance rank_balance(Simulation& sim) {
  const Decomposition& d = sim.dec;
  double mine[2] = {double(sim.particles.size()),
                    double(d.hi[0] - d.lo[0]) * (d.hi[1] - d.lo[1]) * (d.hi[2] - d.lo[2])};
  double mx[2], sum[2];
  MPI_Allreduce(mine, mx, 2, MPI_DOUBLE, MPI_MAX, d.comm);
  MPI_Allreduce(mine, sum, 2, MPI_DOUBLE, MPI_SUM, d.comm);
  RankBalance b;
  b.particles_max = mx[0], b.particles_mean = sum[0] / d.size;
  b.cells_max = mx[1], b.cells_mean = sum[1] / d.size;
  return b;
}

std::array<std::vector<double>, 3> work_planes(Simulation& sim) {
  const Int3& n = sim.dec.cells;
  Array<double> planes(sim.exec, Index(n[0]) + n[1] + n[2]);
  planes.zero();
  double* w = planes.data();
  const ParticleView P = sim.particles.view();
  double h = sim.scene.h;
  int n0 = n[0], n1 = n[1], n2 = n[2];
  FLOE_FOR(sim.exec, sim.particles.size(), p, {
    int c[3] = {int(floor(P.x[p].x / h)), int(floor(P.x[p].y / h)), int(floor(P.x[p].z / h))};
    int top[3] = {n0, n1, n2}, at = 0;
    for (int a = 0; a < 3; ++a) {
      int i = c[a] < 0 ? 0 : (c[a] >= top[a] ? top[a] - 1 : c[a]);
      atomic_add(w + at + i, 1.0);
      at += top[a];
    }
  });
  std::vector<double> local = planes.to_host(), all(local.size());
  MPI_Allreduce(local.data(), all.data(), int(all.size()), MPI_DOUBLE, MPI_SUM, sim.dec.comm);
  std::array<std::vector<double>, 3> out;
  Index at = 0;
  for (int a = 0; a < 3; ++a) {
    double cells = kCellWork * double(n[(a + 1) % 3]) * n[(a + 2) % 3];
    for (int i = 0; i < n[a]; ++i) out[a].push_back(all[at + i] + cells);
    at += n[a];
  }
  return out;
}

void apply_cuts(Simulation& sim, const Cuts& cuts) {
  Decomposition d = decompose(sim.dec.comm, sim.dec.cells, sim.dec.dims, cuts);
  d.clock = sim.dec.clock;  // the run's communication time goes on
  redistribute_particles(sim.exec, d, sim.scene.h, sim.particles);
  sim.dec = d;
  sim.grid = make_grid(sim.exec, sim.scene, sim.dec);
  sim.halo = Halo(sim.exec, sim.dec, sim.grid.view);
  make_solvers(sim);
  build_level_set(sim, 0.0);
}

bool rebalance(Simulation& sim) {
  if (sim.dec.size == 1) return false;
  Cuts cuts = cuts_by_work(work_planes(sim), sim.dec.dims, kGhost + 1);
  if (cuts == sim.dec.counts) return false;
  apply_cuts(sim, cuts);
  ++sim.recuts;
  return true;
}

}  // namespace floe
