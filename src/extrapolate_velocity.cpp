#include "floe/stages.hpp"

namespace floe {

namespace {
/// Layer s (from 0) of one component, in place: an invalid face with
/// neighbours valid before this layer (mark 1, or 2 + an earlier layer) takes
/// their mean and is marked 2 + s, so that no face of this layer reads another
/// of it. Only the faces that change are written.
void grow_layer(const Exec& ex, const GridView v, double* u, int* valid, int s) {
  int mark = 2 + s;
  parallel_for(
      ex, v.count(), FLOE_LAMBDA(Index l) {
        if (valid[l]) return;
        Index far = v.stride(2);  // the farthest neighbour (keeps m in the storage)
        if (l < far || l + far >= v.count()) return;
        Index sy = v.stride(1);
        // Most faces are far from the liquid: one test of all six marks first.
        if ((valid[l - 1] | valid[l + 1] | valid[l - sy] | valid[l + sy] | valid[l - far] |
             valid[l + far]) == 0)
          return;
        double sum = 0;
        int n = 0;
        for (int a = 0; a < 3; ++a)
          for (int d = -1; d <= 1; d += 2) {
            Index m = l + d * v.stride(a);
            if (valid[m] != 0 && valid[m] < mark) sum += u[m], ++n;
          }
        if (n == 0) return;  // most faces far from the liquid: no index arithmetic
        int i, j, k;
        v.ijk(l, i, j, k);
        if (!v.interior(i, j, k)) return;
        u[l] = sum / n;
        valid[l] = mark;
      });
}
}  // namespace

void extrapolate_faces(Simulation& sim, std::array<Array<double>, 3>& u,
                       std::array<Array<int>, 3>& valid, int layers) {
  // Layers grow over the whole extent without exchanges: a value `layers` deep
  // depends only on data within `layers` faces, and owned faces are kGhost from
  // the edge, so they come out exact; one gather then refreshes the ghosts.
  GridView v = sim.grid.view;
  for (int a = 0; a < 3; ++a) {
    int* ok = valid[a].data();
    // The layers' marks stay (2 + s, not set back to 1): what reads valid
    // after this tests it for nonzero, and p2g and the projection write it anew.
    for (int s = 0; s < layers; ++s) grow_layer(sim.exec, v, u[a].data(), ok, s);
    sim.halo.gather(u[a]);
  }
}

void extrapolate_velocity(Simulation& sim, double) {
  MacGrid& g = sim.grid;
  extrapolate_faces(sim, g.u, g.valid, kGhost);
  if (g.has_air()) extrapolate_faces(sim, g.ua, g.valid_a, kGhost);
}

}  // namespace floe
