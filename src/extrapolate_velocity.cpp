#include "floe/stages.hpp"
#include "kernels/transfer_k.hpp"

namespace floe {

namespace {
/// The valid marks of the three face grids, passed to kernels by value.
struct FaceMarks {
  int* c[3];
};

/// Layer s (from 0) of all three components in one launch, in place: an
/// invalid face with neighbours valid before this layer (mark 1, or 2 + an
/// earlier layer) takes their mean and is marked 2 + s, so no face of this
/// layer reads another of it. Only the faces that change are written.
void grow_layer(const Exec& ex, const GridView v, FaceFields u, FaceMarks valid, int s) {
  Index count = v.count();
  parallel_for(
      ex, 3 * count, FLOE_LAMBDA(Index at) {
        int a = int(at / count);
        Index l = at - a * count;
        int* ok = valid.c[a];
        double* f = u.c[a];
        if (ok[l]) return;
        Index far = v.stride(2);  // the farthest neighbour (keeps m in the storage)
        if (l < far || l + far >= count) return;
        double sum = 0;
        int n = 0;
        for (int b = 0; b < 3; ++b)
          for (int d = -1; d <= 1; d += 2) {
            Index m = l + d * v.stride(b);
            if (ok[m] != 0 && ok[m] < 2 + s) sum += f[m], ++n;
          }
        if (n == 0) return;  // most faces far from the liquid: no index arithmetic
        int i, j, k;
        v.ijk(l, i, j, k);
        if (!v.interior(i, j, k)) return;
        f[l] = sum / n;
        ok[l] = 2 + s;
      });
}
}  // namespace

void extrapolate_faces(Simulation& sim, std::array<Array<double>, 3>& u,
                       std::array<Array<int>, 3>& valid, int layers) {
  // Layers grow over the whole extent without exchanges: a value `layers` deep
  // depends only on data within `layers` faces, and owned faces are kGhost from
  // the edge, so they come out exact; one gather then refreshes the ghosts.
  GridView v = sim.grid.view;
  FaceFields f{{u[0].data(), u[1].data(), u[2].data()}};
  FaceMarks ok{{valid[0].data(), valid[1].data(), valid[2].data()}};
  for (int s = 0; s < layers; ++s) grow_layer(sim.exec, v, f, ok, s);
  Index count = v.count();
  parallel_for(
      sim.exec, 3 * count, FLOE_LAMBDA(Index at) {
        int a = int(at / count);
        int* m = ok.c[a];
        Index l = at - a * count;
        if (m[l] > 1) m[l] = 1;
      });
  for (int a = 0; a < 3; ++a) sim.halo.gather(u[a]);
}

void extrapolate_velocity(Simulation& sim, double) {
  MacGrid& g = sim.grid;
  extrapolate_faces(sim, g.u, g.valid, kGhost);
  if (g.has_air()) extrapolate_faces(sim, g.ua, g.valid_a, kGhost);
}

}  // namespace floe
