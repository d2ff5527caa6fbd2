#include "floe/stages.hpp"
#include "kernels/faces_k.hpp"
#include "kernels/transfer_k.hpp"

namespace floe {

namespace {
/// u = momentum / mass where a particle reached the face; walls zero. The face
/// density is mass / weight; coef = rho_ref / rho enters the pressure solve.
void normalise_faces(const Exec& ex, MacGrid& g, int a, double rho_ref) {
  GridView v = g.view;
  double* u = g.u[a].data();
  const double* w = g.weight[a].data();
  double* coef = g.coef[a].data();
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
          coef[l] = ok && coef[l] > 0 ? rho_ref * coef[l] / w[l] : 1.0;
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
    g.coef[a].zero();
  }
  // Mass-weighted: momentum rho v, mass rho and plain weight per face.
  FaceFields mom{{g.u[0].data(), g.u[1].data(), g.u[2].data()}};
  FaceFields mass{{g.weight[0].data(), g.weight[1].data(), g.weight[2].data()}};
  FaceFields count{{g.coef[0].data(), g.coef[1].data(), g.coef[2].data()}};
  const Vec3f* x = sim.particles.x.data();
  const Vec3f* vel = sim.particles.v.data();
  const int* mat = sim.particles.material.data();
  MaterialTable mt = material_table(sim.scene);
  parallel_for(
      ex, sim.particles.size(), FLOE_LAMBDA(Index p) {
        double rho = mt.density[mat[p]];
        double vp[3] = {vel[p].x, vel[p].y, vel[p].z};
        for (int a = 0; a < 3; ++a) {
          double ox, oy, oz;
          sample_offset(a, ox, oy, oz);
          Stencil st = stencil(v, x[p].x, x[p].y, x[p].z, ox, oy, oz);
          splat(v, st, rho * vp[a], mom.c[a], nullptr);
          splat(v, st, rho, mass.c[a], count.c[a]);
        }
      });
  for (int a = 0; a < 3; ++a) {
    sim.halo.scatter_add(g.u[a]);
    sim.halo.scatter_add(g.weight[a]);
    sim.halo.scatter_add(g.coef[a]);
    normalise_faces(ex, g, a, mt.reference);
    sim.halo.gather(g.coef[a]);
    sim.halo.gather(g.u[a]);
    sim.halo.gather(g.valid[a]);
  }
  extrapolate_faces(sim, kGhost);
  for (int a = 0; a < 3; ++a) g.u_old[a].assign(g.u[a]);
}

}  // namespace floe
