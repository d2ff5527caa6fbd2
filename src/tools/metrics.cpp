#include "tools/metrics.hpp"

#include <cmath>

namespace floe {

namespace {
/// Liquid volume per (i, k) column, in cells, over all ranks.
std::vector<double> column_heights(Simulation& sim, const std::vector<double>& frac) {
  const GridView& v = sim.grid.view;
  std::vector<double> local(size_t(v.n[0]) * v.n[2], 0.0), global(local.size());
  for (int k = v.lo[2]; k < v.hi[2]; ++k)
    for (int j = v.lo[1]; j < v.hi[1]; ++j)
      for (int i = v.lo[0]; i < v.hi[0]; ++i) local[size_t(k) * v.n[0] + i] += frac[v.idx(i, j, k)];
  MPI_Allreduce(local.data(), global.data(), int(local.size()), MPI_DOUBLE, MPI_SUM, sim.dec.comm);
  return global;
}
}  // namespace

double hydrostatic_error(Simulation& sim) {
  const GridView& v = sim.grid.view;
  std::vector<double> frac = sim.grid.fraction.to_host(), P = sim.grid.pressure.to_host();
  std::vector<double> H = column_heights(sim, frac);
  const Scene& s = sim.scene;
  double rho = material_table(s).reference, g = -s.gravity[1];
  double to_pa = pressure_to_pascals(sim);
  double local[3] = {0, 0, 0}, global[3];
  for (int k = v.lo[2]; k < v.hi[2]; ++k)
    for (int j = v.lo[1]; j < v.hi[1]; ++j)
      for (int i = v.lo[0]; i < v.hi[0]; ++i) {
        Index l = v.idx(i, j, k);
        double height = H[size_t(k) * v.n[0] + i] * v.h, y = (j + 0.5) * v.h;
        if (frac[l] < 0.99 || y > height - v.h) continue;
        double exact = rho * g * (height - y), e = P[l] * to_pa - exact;
        local[0] += e * e, local[1] += 1;
        local[2] = std::max(local[2], rho * g * height);
      }
  MPI_Allreduce(local, global, 2, MPI_DOUBLE, MPI_SUM, sim.dec.comm);
  MPI_Allreduce(&local[2], &global[2], 1, MPI_DOUBLE, MPI_MAX, sim.dec.comm);
  return global[1] > 0 && global[2] > 0 ? std::sqrt(global[0] / global[1]) / global[2] : 0.0;
}

double front_position(Simulation& sim) {
  const GridView& v = sim.grid.view;
  std::vector<double> H = column_heights(sim, sim.grid.fraction.to_host());
  int front = -1;
  for (int i = 0; i < v.n[0]; ++i) {
    double mean = 0;
    for (int k = 0; k < v.n[2]; ++k) mean += H[size_t(k) * v.n[0] + i];
    if (mean / v.n[2] >= 0.5) front = i;
  }
  return (front + 1) * v.h;
}

}  // namespace floe
