#include "floe/stages.hpp"
#include "kernels/faces_k.hpp"
#include "kernels/transfer_k.hpp"

namespace floe {

namespace {
/// u = momentum / weight where a particle reached the face; walls zero.
void normalise_faces(const Exec& ex, MacGrid& g, int a) {
  GridView v = g.view;
  double* u = g.u[a].data();
  const double* w = g.weight[a].data();
  int* valid = g.valid[a].data();
  const int* solid = g.solid.data();
  parallel_for(
      ex, v.count(), FLOE_LAMBDA(Index l) {
        if (!has_low_cell(v, a, l)) {
          u[l] = 0, valid[l] = 0;
        } else if (boundary_face(v, solid, a, l)) {
          u[l] = 0, valid[l] = 1;
        } else {
          bool ok = w[l] > 0 && !buried_face(v, solid, a, l);
          u[l] = ok ? u[l] / w[l] : 0.0;
          valid[l] = ok;
        }
      });
}
}  // namespace

void p2g(Simulation& sim, double) {
  MacGrid& g = sim.grid;
  const Exec& ex = sim.exec;
  GridView v = g.view;
  for (int a = 0; a < 3; ++a) {
    g.u[a].zero();
    g.weight[a].zero();
  }
  FaceFields mom{{g.u[0].data(), g.u[1].data(), g.u[2].data()}};
  FaceFields wt{{g.weight[0].data(), g.weight[1].data(), g.weight[2].data()}};
  const Vec3f* x = sim.particles.x.data();
  const Vec3f* vel = sim.particles.v.data();
  parallel_for(
      ex, sim.particles.size(), FLOE_LAMBDA(Index p) {
        double vp[3] = {vel[p].x, vel[p].y, vel[p].z};
        for (int a = 0; a < 3; ++a) {
          double ox, oy, oz;
          sample_offset(a, ox, oy, oz);
          splat(v, stencil(v, x[p].x, x[p].y, x[p].z, ox, oy, oz), vp[a], mom.c[a], wt.c[a]);
        }
      });
  for (int a = 0; a < 3; ++a) {
    sim.halo.scatter_add(g.u[a]);
    sim.halo.scatter_add(g.weight[a]);
    normalise_faces(ex, g, a);
    sim.halo.gather(g.u[a]);
    sim.halo.gather(g.valid[a]);
  }
  extrapolate_faces(sim, kGhost);
  for (int a = 0; a < 3; ++a) g.u_old[a].assign(g.u[a]);
}

}  // namespace floe
