#include "floe/stages.hpp"

namespace floe {

namespace {
/// One layer, in place: an invalid face with valid neighbours (same component)
/// takes their mean and is marked 2, so that no face of this layer reads
/// another of it; the marks become 1 afterwards. Only the faces that change
/// are written (a copying sweep moved the whole field every layer).
void grow_layer(const Exec& ex, const GridView v, double* u, int* valid) {
  parallel_for(
      ex, v.count(), FLOE_LAMBDA(Index l) {
        if (valid[l]) return;
        Index far = v.stride(2);  // the farthest neighbour (keeps m in the storage)
        if (l < far || l + far >= v.count()) return;
        double sum = 0;
        int n = 0;
        for (int a = 0; a < 3; ++a)
          for (int s = -1; s <= 1; s += 2) {
            Index m = l + s * v.stride(a);
            if (valid[m] == 1) sum += u[m], ++n;
          }
        if (n == 0) return;  // most faces far from the liquid: no index arithmetic
        int i, j, k;
        v.ijk(l, i, j, k);
        if (!v.interior(i, j, k)) return;
        u[l] = sum / n;
        valid[l] = 2;
      });
  parallel_for(
      ex, v.count(), FLOE_LAMBDA(Index l) {
        if (valid[l] == 2) valid[l] = 1;
      });
}
}  // namespace

void extrapolate_faces(Simulation& sim, std::array<Array<double>, 3>& u,
                       std::array<Array<int>, 3>& valid, int layers) {
  // Layers grow over the whole extent without exchanges: a value `layers` deep
  // depends only on data within `layers` faces, and owned faces are kGhost from
  // the edge, so they come out exact; one gather then refreshes the ghosts.
  for (int a = 0; a < 3; ++a) {
    for (int s = 0; s < layers; ++s)
      grow_layer(sim.exec, sim.grid.view, u[a].data(), valid[a].data());
    sim.halo.gather(u[a]);
  }
}

void extrapolate_velocity(Simulation& sim, double) {
  MacGrid& g = sim.grid;
  extrapolate_faces(sim, g.u, g.valid, kGhost);
  if (g.has_air()) extrapolate_faces(sim, g.ua, g.valid_a, kGhost);
}

}  // namespace floe
