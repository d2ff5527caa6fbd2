#include "decomposition/balance.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "backend/for_each.hpp"
#include "model/grid.hpp"

namespace floe {

namespace {
// What a cell costs beside a particle: the grid stages visit every cell of a
// rank's box (level set, extrapolation, clearing), cheaply; a liquid cell holds
// 8 particles by default.
constexpr double kCellWork = 0.2;
}  // namespace

RankBalance rank_balance(const Decomposition& d, Index particles) {
  double mine[2] = {double(particles),
                    double(d.hi[0] - d.lo[0]) * (d.hi[1] - d.lo[1]) * (d.hi[2] - d.lo[2])};
  double mx[2], sum[2];
  MPI_Allreduce(mine, mx, 2, MPI_DOUBLE, MPI_MAX, d.comm);
  MPI_Allreduce(mine, sum, 2, MPI_DOUBLE, MPI_SUM, d.comm);
  RankBalance b;
  b.particles_max = mx[0], b.particles_mean = sum[0] / d.size;
  b.cells_max = mx[1], b.cells_mean = sum[1] / d.size;
  return b;
}

std::array<std::vector<double>, 3> work_planes(const Exec& ex, const Decomposition& dec,
                                               ParticleSet& particles, double h) {
  const Int3& n = dec.cells;
  Array<double> planes(ex, Index(n[0]) + n[1] + n[2]);
  planes.zero();
  double* w = planes.data();
  const ParticleView P = particles.view();
  int n0 = n[0], n1 = n[1], n2 = n[2];
  FLOE_FOR(ex, particles.size(), p, {
    int c[3] = {int(floor(P.x[p].x / h)), int(floor(P.x[p].y / h)), int(floor(P.x[p].z / h))};
    int top[3] = {n0, n1, n2}, at = 0;
    for (int a = 0; a < 3; ++a) {
      int i = c[a] < 0 ? 0 : (c[a] >= top[a] ? top[a] - 1 : c[a]);
      atomic_add(w + at + i, 1.0);
      at += top[a];
    }
  });
  std::vector<double> local = planes.to_host(), all(local.size());
  MPI_Allreduce(local.data(), all.data(), int(all.size()), MPI_DOUBLE, MPI_SUM, dec.comm);
  std::array<std::vector<double>, 3> out;
  Index at = 0;
  for (int a = 0; a < 3; ++a) {
    double cells = kCellWork * double(n[(a + 1) % 3]) * n[(a + 2) % 3];
    for (int i = 0; i < n[a]; ++i) out[a].push_back(all[at + i] + cells);
    at += n[a];
  }
  return out;
}

double particle_imbalance(const Exec& ex, const Decomposition& dec, ParticleSet& particles,
                          double h, const Int3& dims, const Cuts& cuts, double ahead) {
  // Each axis's planes as the first cell of every rank coordinate after the
  // first; a particle's coordinate is how many of them lie at or below its cell.
  std::vector<int> host_planes;
  for (int a = 0; a < 3; ++a)
    for (int r = 0, at = 0; r + 1 < dims[a]; ++r) host_planes.push_back(at += cuts[a][r]);
  Array<int> planes(ex, Index(host_planes.size()));
  planes.from_host(host_planes);
  int boxes = dims[0] * dims[1] * dims[2];
  Array<double> count(ex, boxes);
  count.zero();
  const int* pl = planes.data();
  const ParticleView P = particles.view();
  int d0 = dims[0], d1 = dims[1], d2 = dims[2];
  sum_by_key<1>(
      ex, particles.size(), boxes,
      FLOE_LAMBDA(Index p) {
        // Where the particle will be `ahead` seconds on at its velocity.
        double q[3] = {(P.x[p].x + ahead * P.v[p].x) / h, (P.x[p].y + ahead * P.v[p].y) / h,
                       (P.x[p].z + ahead * P.v[p].z) / h};
        int d[3] = {d0, d1, d2}, c[3], at = 0;
        for (int a = 0; a < 3; ++a) {
          c[a] = 0;
          for (int r = 0; r + 1 < d[a]; ++r) c[a] += floor(q[a]) >= pl[at + r] ? 1 : 0;
          at += d[a] - 1;
        }
        return c[0] + d0 * (c[1] + d1 * c[2]);
      },
      FLOE_LAMBDA(Index, double* v) { v[0] = 1.0; }, count.data());
  std::vector<double> local = count.to_host(), all(local.size());
  MPI_Allreduce(local.data(), all.data(), int(all.size()), MPI_DOUBLE, MPI_SUM, dec.comm);
  double most = 0, sum = 0;
  for (double n : all) most = std::max(most, n), sum += n;
  return sum > 0 ? most * double(all.size()) / sum : 1.0;
}

GridCut grid_for_work(const Int3& cells, const std::vector<Int3>& grids,
                      const std::array<std::vector<double>, 3>& work, double good,
                      const std::function<double(const Int3&, const Cuts&)>& imbalance) {
  // A rank grid that cuts more faces costs every step its halo; one whose busiest
  // rank holds more than its share costs every step the wait for that rank. The
  // least halo that keeps the wait small wins: of each run of grids alike in halo
  // (grids come by halo), the evenest, taken when it brings the busiest rank
  // within `good` of the mean. Among equals the evenest, not the first that
  // passes: 1 x 2 x 1 passes on the 64^3 dam break's 2 ranks, but leaves the
  // lower rank 1.44 times the mean cells.
  GridCut best, evenest;
  for (size_t i = 0; i < grids.size(); ++i) {
    GridCut g{grids[i], cuts_by_work(work, grids[i], kGhost + 1), 0};
    g.imbalance = imbalance(g.dims, g.cuts);
    if (evenest.imbalance < 0 || g.imbalance < evenest.imbalance) evenest = g;
    bool last_alike =
        i + 1 == grids.size() || cut_faces(cells, grids[i + 1]) > cut_faces(cells, grids[i]);
    if (!last_alike) continue;
    if (evenest.imbalance <= good) return evenest;
    if (best.imbalance < 0 || evenest.imbalance < best.imbalance) best = evenest;
    evenest = GridCut{};
  }
  return best;
}

}  // namespace floe
