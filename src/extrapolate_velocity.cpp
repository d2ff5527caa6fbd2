#include "floe/stages.hpp"

namespace floe {

namespace {
/// One sweep: an invalid face takes the mean of its valid neighbours (same component).
void sweep(const Exec& ex, const GridView v, const double* u, const int* valid, double* out,
           int* out_valid) {
  parallel_for(
      ex, v.count(), FLOE_LAMBDA(Index l) {
        if (valid[l]) {
          out[l] = u[l];
          out_valid[l] = 1;
          return;
        }
        int i, j, k;  // the index arithmetic only off the valid faces
        v.ijk(l, i, j, k);
        if (!v.interior(i, j, k)) {
          out[l] = u[l];
          out_valid[l] = 0;
          return;
        }
        double sum = 0;
        int n = 0;
        for (int a = 0; a < 3; ++a)
          for (int s = -1; s <= 1; s += 2) {
            Index m = l + s * v.stride(a);
            if (valid[m]) sum += u[m], ++n;
          }
        out[l] = n ? sum / n : u[l];
        out_valid[l] = n > 0;
      });
}
}  // namespace

void extrapolate_faces(Simulation& sim, std::array<Array<double>, 3>& u,
                       std::array<Array<int>, 3>& valid, int layers) {
  // Sweeps run over the whole extent without exchanges: a value `layers` deep
  // depends only on data within `layers` faces, and owned faces are kGhost from
  // the edge, so they come out exact; one gather then refreshes the ghosts.
  MacGrid& g = sim.grid;
  Array<int> scratch(sim.exec, g.view.count());
  for (int a = 0; a < 3; ++a) {
    for (int s = 0; s < layers; ++s) {
      sweep(sim.exec, g.view, u[a].data(), valid[a].data(), g.weight[a].data(), scratch.data());
      u[a].swap(g.weight[a]);
      valid[a].swap(scratch);
    }
    sim.halo.gather(u[a]);
  }
}

void extrapolate_velocity(Simulation& sim, double) {
  MacGrid& g = sim.grid;
  extrapolate_faces(sim, g.u, g.valid, kGhost);
  if (g.has_air()) extrapolate_faces(sim, g.ua, g.valid_a, kGhost);
}

}  // namespace floe
