#include "floe/stages.hpp"
#include "kernels/obstacles_k.hpp"
#include "kernels/transfer_k.hpp"

namespace floe {

void advect(Simulation& sim, double dt) {
  MacGrid& g = sim.grid;
  GridView v = g.view;
  ConstFaceFields u{{g.u[0].data(), g.u[1].data(), g.u[2].data()}};
  ConstFaceFields ua{{g.ua[0].data(), g.ua[1].data(), g.ua[2].data()}};  // air, MultiFLIP
  const int* mat = sim.particles.material.data();
  MaterialTable mt = material_table(sim.scene);
  Vec3f* x = sim.particles.x.data();
  Vec3f* x0 = sim.particles.x0.data();
  const Vec3f* vel = sim.particles.v.data();
  const int* body = sim.particles.body.data();
  DomainBox box = domain_box(sim.scene);
  parallel_for(
      sim.exec, sim.particles.size(), FLOE_LAMBDA(Index p) {
        x0[p] = x[p];  // start of the step: the shape-matching velocity (Eq. 16) needs it
        double q[3] = {x[p].x, x[p].y, x[p].z}, k1[3], k2[3], mid[3];
        if (body[p] >= 0) {
          // Eq. 12: a solid particle predicts x0 + u_p dt with its own velocity,
          // so shape matching (Eqs. 15-16) moves the body without changing its
          // momentum: the goals are centred on its centre of mass.
          k2[0] = vel[p].x, k2[1] = vel[p].y, k2[2] = vel[p].z;
        } else {
          ConstFaceFields f = mt.air[mat[p]] ? ua : u;
          sample_velocity(v, f, q[0], q[1], q[2], k1);
          for (int c = 0; c < 3; ++c) mid[c] = q[c] + 0.5 * dt * k1[c];
          sample_velocity(v, f, mid[0], mid[1], mid[2], k2);
        }
        for (int c = 0; c < 3; ++c) q[c] += dt * k2[c];
        box.keep(q);
        x[p] = Vec3f{float(q[0]), float(q[1]), float(q[2])};
      });
}

}  // namespace floe
