#include "floe/body_sums.hpp"
#include "floe/stages.hpp"
#include "kernels/shape_match_k.hpp"

namespace floe {

void shape_match(Simulation& sim, double dt) {
  int nb = int(sim.bodies.size());
  if (nb == 0) return;
  std::vector<double> sums = body_step_sums(sim);
  std::vector<double> table(Index(nb) * kBodyGoal);
  for (int b = 0; b < nb; ++b) {
    Body& body = sim.bodies[b];
    double before[3] = {body.com[0], body.com[1], body.com[2]};
    BodyGoal g = match_body(body, sums.data() + Index(b) * kBodySums);
    for (int a = 0; a < 3; ++a) body.velocity[a] = (body.com[a] - before[a]) / dt;
    double* t = table.data() + Index(b) * kBodyGoal;
    for (int i = 0; i < 27; ++i) t[i] = g.C[i];
    for (int a = 0; a < 3; ++a) t[27 + a] = g.c[a];
    t[30] = sim.bodies[b].members > 0 ? sim.bodies[b].alpha : 0.0;
  }
  Array<double> goals(sim.exec, 0);
  goals.from_host(table);
  const double* G = goals.data();
  MaterialTable mt = material_table(sim.scene);
  double g0 = sim.scene.gravity[0], g1 = sim.scene.gravity[1], g2 = sim.scene.gravity[2];
  Vec3f* x = sim.particles.x.data();
  Vec3f* v = sim.particles.v.data();
  const Vec3f* x0 = sim.particles.x0.data();
  const Vec3f* rest = sim.particles.rest.data();
  const int* body = sim.particles.body.data();
  const int* mat = sim.particles.material.data();
  parallel_for(
      sim.exec, sim.particles.size(), FLOE_LAMBDA(Index p) {
        int b = body[p];
        if (b < 0) return;
        const double* t = G + Index(b) * kBodyGoal;
        double qt[9];
        quadratic_terms(rest[p].x, rest[p].y, rest[p].z, qt);
        double xp[3] = {x[p].x, x[p].y, x[p].z}, xs[3], vs[3];
        double start[3] = {x0[p].x, x0[p].y, x0[p].z}, vp[3] = {v[p].x, v[p].y, v[p].z};
        double alpha = t[30], grav[3] = {g0, g1, g2}, buoy = mt.buoyancy[mat[p]];
        for (int r = 0; r < 3; ++r) {
          double goal = t[27 + r];  // Eq. 13: g = C q~ + x_cm
          for (int c = 0; c < 9; ++c) goal += t[9 * r + c] * qt[c];
          xs[r] = xp[r] + alpha * (goal - xp[r]);           // Eq. 15
          vs[r] = 0.5 * (vp[r] + (xs[r] - start[r]) / dt);  // Eq. 16
          vs[r] -= buoy * grav[r] * dt;                     // Sec. 7.2.3: buoyancy force
        }
        x[p] = Vec3f{float(xs[0]), float(xs[1]), float(xs[2])};
        v[p] = Vec3f{float(vs[0]), float(vs[1]), float(vs[2])};
      });
}

}  // namespace floe
