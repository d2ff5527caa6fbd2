#include "tools/metrics.hpp"

#include <cmath>
#include <vector>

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

std::array<double, 3> angular_momentum(Simulation& sim) {
  HostParticles hp = to_host(sim.particles);
  std::vector<double> mass(sim.scene.materials.size());
  for (size_t m = 0; m < mass.size(); ++m) mass[m] = particle_mass(sim.scene, int(m));
  // About the origin and the centre apart: L_cm = L_0 - x_cm x P, in one
  // allreduce of the mass, its moment, the momentum and L_0.
  double local[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0}, all[10];
  for (size_t p = 0; p < hp.x.size(); ++p) {
    double m = mass[hp.material[p]];
    double x[3] = {hp.x[p].x, hp.x[p].y, hp.x[p].z}, u[3] = {hp.v[p].x, hp.v[p].y, hp.v[p].z};
    local[0] += m;
    for (int a = 0; a < 3; ++a) local[1 + a] += m * x[a], local[4 + a] += m * u[a];
    for (int a = 0; a < 3; ++a) {
      int b = (a + 1) % 3, c = (a + 2) % 3;
      local[7 + a] += m * (x[b] * u[c] - x[c] * u[b]);
    }
  }
  MPI_Allreduce(local, all, 10, MPI_DOUBLE, MPI_SUM, sim.dec.comm);
  std::array<double, 3> L{0, 0, 0};
  if (!(all[0] > 0)) return L;
  double cm[3] = {all[1] / all[0], all[2] / all[0], all[3] / all[0]};
  for (int a = 0; a < 3; ++a) {
    int b = (a + 1) % 3, c = (a + 2) % 3;
    L[a] = all[7 + a] - (cm[b] * all[4 + c] - cm[c] * all[4 + b]);
  }
  return L;
}

}  // namespace floe
