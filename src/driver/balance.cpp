#include "floe/balance.hpp"

#include <algorithm>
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

void apply_cuts(Simulation& sim, const Int3& dims, const Cuts& cuts) {
  Decomposition d = decompose(sim.dec.comm, sim.dec.cells, dims, cuts);
  d.clock = sim.dec.clock;  // the run's communication time goes on
  redistribute_particles(sim.exec, d, sim.scene.h, sim.particles);
  sim.dec = d;
  sim.grid = make_grid(sim.exec, sim.scene, sim.dec);
  sim.halo = Halo(sim.exec, sim.dec, sim.grid.view);
  make_solvers(sim);
  build_level_set(sim, 0.0);
}

Int3 evenest_grid(const std::vector<Int3>& grids, const std::array<std::vector<double>, 3>& work) {
  // A cut across an axis along which the work lies evenly (a scene drawn out
  // along it) stays balanced wherever the work moves along the others; a cut
  // across an axis where it gathers must chase it. Each axis is scored by the
  // spread of its planes' work (standard deviation over mean), each grid by
  // that spread times how many times it halves the axis.
  double spread[3];
  for (int a = 0; a < 3; ++a) {
    double sum = 0, squares = 0, n = double(work[a].size());
    for (double w : work[a]) sum += w, squares += w * w;
    double mean = sum / n;
    spread[a] = mean > 0 ? std::sqrt(std::max(0.0, squares / n - mean * mean)) / mean : 0;
  }
  Int3 best = grids.front();
  double best_score = 1e300;
  for (const Int3& d : grids) {
    double score = 0;
    for (int a = 0; a < 3; ++a) score += std::log2(double(d[a])) * spread[a];
    if (score < best_score - 1e-12) best_score = score, best = d;
  }
  return best;
}

bool rebalance(Simulation& sim) {
  if (sim.dec.size == 1) return false;
  Cuts cuts = cuts_by_work(work_planes(sim), sim.dec.dims, kGhost + 1);
  if (cuts == sim.dec.counts) return false;
  apply_cuts(sim, sim.dec.dims, cuts);
  ++sim.recuts;
  return true;
}

void balance_at_start(Simulation& sim) {
  if (sim.dec.size == 1) return;
  std::array<std::vector<double>, 3> work = work_planes(sim);
  Int3 dims = sim.dec.dims;
  const Int3& want = sim.scene.ranks;
  if (want[0] * want[1] * want[2] == 0)
    dims = evenest_grid(least_cut_grids(sim.dec.cells, sim.dec.size, kGhost + 1), work);
  Cuts cuts = cuts_by_work(work, dims, kGhost + 1);
  if (dims == sim.dec.dims && cuts == sim.dec.counts) return;
  apply_cuts(sim, dims, cuts);
  ++sim.recuts;
}

}  // namespace floe
