#include "floe/body_sums.hpp"
#include "floe/stages.hpp"
#include "kernels/obstacles_k.hpp"
#include "kernels/shape_match_k.hpp"

namespace floe {

void shape_match(Simulation& sim, double dt) {
  int nb = int(sim.bodies.size());
  if (nb == 0) return;
  bool any_rigid_fluid = false;
  for (const Body& b : sim.bodies) any_rigid_fluid |= b.constraint == Constraint::rigid_fluid;
  std::vector<double> sums = body_step_sums(sim);
  std::vector<double> momentum;
  if (any_rigid_fluid) momentum = body_momentum_sums(sim);
  std::vector<double> table(Index(nb) * kBodyGoal, 0.0);
  for (int b = 0; b < nb; ++b) {
    Body& body = sim.bodies[b];
    double before[3] = {body.com[0], body.com[1], body.com[2]};
    double* t = table.data() + Index(b) * kBodyGoal;
    BodyGoal g =
        body.constraint == Constraint::rigid_fluid
            ? rigid_fluid_step(body, momentum.data() + Index(b) * kMomentumSums, dt, t + 32, t + 35)
            : match_body(body, sums.data() + Index(b) * kBodySums);
    for (int a = 0; a < 3; ++a) body.velocity[a] = (body.com[a] - before[a]) / dt;
    for (int i = 0; i < 27; ++i) t[i] = g.C[i];
    for (int a = 0; a < 3; ++a) t[27 + a] = g.c[a];
    bool ours = body.constraint == Constraint::shape_matching;
    t[30] = body.members > 0 ? (ours ? body.alpha : 1.0) : 0.0;
    t[31] = double(int(body.constraint));
    t[38] = body.clamped ? 1.0 : 0.0;
    for (int a = 0; a < 3; ++a) {
      t[39 + a] = body.clamp_lo[a], t[42 + a] = body.clamp_hi[a], t[45 + a] = body.rest_com[a];
    }
  }
  Array<double> goals(sim.exec, 0);
  goals.from_host(table);
  const double* G = goals.data();
  MaterialTable mt = material_table(sim.scene);
  DomainBox box = domain_box(sim.scene);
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
        double xp[3] = {x[p].x, x[p].y, x[p].z}, xs[3], vs[3] = {0, 0, 0};
        double start[3] = {x0[p].x, x0[p].y, x0[p].z}, vp[3] = {v[p].x, v[p].y, v[p].z};
        double alpha = t[30], grav[3] = {g0, g1, g2}, buoy = mt.buoyancy[mat[p]];
        for (int r = 0; r < 3; ++r) {
          double goal = t[27 + r];  // Eq. 13: g = C q~ + x_cm
          for (int c = 0; c < 9; ++c) goal += t[9 * r + c] * qt[c];
          xs[r] = xp[r] + alpha * (goal - xp[r]);  // Eq. 15
        }
        int rule = int(t[31]);
        for (int r = 0; r < 3; ++r) {
          if (rule == 0) vs[r] = 0.5 * (vp[r] + (xs[r] - start[r]) / dt);  // Eq. 16
          if (rule == 1) vs[r] = (xs[r] - start[r]) / dt;                  // PBD velocity
        }
        if (rule == 2) {  // rigid motion V + omega x (x - c)
          const double *V = t + 32, *w = t + 35, *c = t + 27;
          double d[3] = {xs[0] - c[0], xs[1] - c[1], xs[2] - c[2]};
          vs[0] = V[0] + w[1] * d[2] - w[2] * d[1];
          vs[1] = V[1] + w[2] * d[0] - w[0] * d[2];
          vs[2] = V[2] + w[0] * d[1] - w[1] * d[0];
        }
        for (int r = 0; r < 3; ++r) vs[r] -= buoy * grav[r] * dt;  // Sec. 7.2.3: buoyancy
        if (t[38] != 0) {  // a clamped end (Fig. 9): held at its rest position
          double at[3] = {t[45] + rest[p].x, t[46] + rest[p].y, t[47] + rest[p].z};
          bool in = true;
          for (int r = 0; r < 3; ++r) in = in && at[r] >= t[39 + r] && at[r] <= t[42 + r];
          if (in)
            for (int r = 0; r < 3; ++r) xs[r] = at[r], vs[r] = 0;
        }
        // Solids meet the walls in virtual_boundary (Eqs. 17-18); an immiscible
        // liquid meets them as fluid does, here.
        if (!mt.solid[mat[p]]) box.keep(xs);
        x[p] = Vec3f{float(xs[0]), float(xs[1]), float(xs[2])};
        v[p] = Vec3f{float(vs[0]), float(vs[1]), float(vs[2])};
      });
}

}  // namespace floe
