#include "floe/stages.hpp"
#include "kernels/transfer_k.hpp"

namespace floe {

void g2p(Simulation& sim, double dt) {
  MacGrid& g = sim.grid;
  GridView v = g.view;
  ConstFaceFields u{{g.u[0].data(), g.u[1].data(), g.u[2].data()}};
  ConstFaceFields u0{{g.u_old[0].data(), g.u_old[1].data(), g.u_old[2].data()}};
  // Air particles (MultiFLIP) read their own field.
  ConstFaceFields ua{{g.ua[0].data(), g.ua[1].data(), g.ua[2].data()}};
  ConstFaceFields ua0{{g.ua_old[0].data(), g.ua_old[1].data(), g.ua_old[2].data()}};
  Vec3f* x = sim.particles.x.data();
  Vec3f* vel = sim.particles.v.data();
  const int* mat = sim.particles.material.data();
  MaterialTable mt = material_table(sim.scene);
  double a = sim.scene.flip.ratio;
  const int* body = sim.particles.body.data();
  double g0 = sim.scene.gravity[0], g1 = sim.scene.gravity[1], g2 = sim.scene.gravity[2];
  parallel_for(
      sim.exec, sim.particles.size(), FLOE_LAMBDA(Index p) {
        bool air = mt.air[mat[p]] != 0;
        double un[3], uo[3];
        sample_velocity_pair(v, air ? ua : u, air ? ua0 : u0, x[p].x, x[p].y, x[p].z, un, uo);
        double vp[3] = {vel[p].x, vel[p].y, vel[p].z};
        double out[3], grav[3] = {g0, g1, g2};
        // Sec. 7.2.5: free particles of an immiscible liquid feel its buoyancy
        // force too (body members get it from the constraint, shape_match).
        double lift = body[p] < 0 ? mt.buoyancy[mat[p]] * dt : 0.0;
        for (int c = 0; c < 3; ++c) {
          double flip = vp[c] + (un[c] - uo[c]);
          out[c] = a * flip + (1 - a) * un[c] - lift * grav[c];  // Eq. 3
        }
        vel[p] = Vec3f{float(out[0]), float(out[1]), float(out[2])};
      });
}

}  // namespace floe
