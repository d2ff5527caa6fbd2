#include "floe/body_sums.hpp"
#include "floe/stages.hpp"

namespace floe {

namespace {
/// Per material: the shrunk walls P_min, P_max (Eq. 17) and the damping d.
struct Walls {
  double lo[kMaxMaterials], hi[kMaxMaterials][3], d[kMaxMaterials];
  int solid[kMaxMaterials];  // an immiscible liquid meets the walls as fluid does
};
}  // namespace

void virtual_boundary(Simulation& sim, double dt) {
  int nb = int(sim.bodies.size());
  if (nb == 0) return;
  const Scene& s = sim.scene;
  Walls w{};
  for (size_t m = 0; m < s.materials.size(); ++m) {
    w.lo[m] = s.materials[m].shrink * s.h;
    for (int a = 0; a < 3; ++a) w.hi[m][a] = s.size[a] - s.materials[m].shrink * s.h;
    w.d[m] = s.materials[m].damping;
    w.solid[m] = s.materials[m].solid;
  }
  Array<double> pen(sim.exec, 3 * nb);
  pen.zero();
  double* P = pen.data();
  Vec3f* x = sim.particles.x.data();
  Vec3f* v = sim.particles.v.data();
  const int* body = sim.particles.body.data();
  const int* mat = sim.particles.material.data();
  parallel_for(
      sim.exec, sim.particles.size(), FLOE_LAMBDA(Index p) {
        int b = body[p];
        if (b < 0) return;
        int m = mat[p];
        if (!w.solid[m]) return;
        double q[3] = {x[p].x, x[p].y, x[p].z}, u[3] = {v[p].x, v[p].y, v[p].z};
        double pushed[3] = {0, 0, 0};  // P_0 - P of this particle; non-zero where it hit
        for (int a = 0; a < 3; ++a) {
          double to = q[a] < w.lo[m] ? w.lo[m] : (q[a] > w.hi[m][a] ? w.hi[m][a] : q[a]);
          if (to == q[a]) continue;
          pushed[a] = to - q[a];
          // The particle stops moving into the wall: a goal past the wall (a
          // rotated body's corner) would otherwise feed Eq. 16 a velocity
          // that grows every step; the bounce is the body's, Eq. 18.
          if (pushed[a] * u[a] < 0) u[a] = 0;
          q[a] = to;
        }
        if (pushed[0] == 0 && pushed[1] == 0 && pushed[2] == 0) return;
        atomic_add_keyed<3>(P + 3 * b, b, pushed);  // summed over the body
        // Friction: the velocity along the wall loses the share d (Fig. 4a).
        for (int a = 0; a < 3; ++a)
          if (pushed[a] == 0) u[a] *= 1.0 - w.d[m];
        x[p] = Vec3f{float(q[0]), float(q[1]), float(q[2])};
        v[p] = Vec3f{float(u[0]), float(u[1]), float(u[2])};
      });
  // Eq. 18: the whole body takes the velocity change gamma (P_0 - P), summed
  // over its penetrating particles and spread over its N particles per step.
  std::vector<double> total = sum_over_ranks(sim, pen), kick(3 * nb, 0.0);
  bool any = false;
  for (int b = 0; b < nb; ++b) {
    const Body& body_b = sim.bodies[b];
    double gamma = s.materials[body_b.material].bounce;
    for (int a = 0; a < 3; ++a) {
      kick[3 * b + a] = body_b.members > 0 ? gamma * total[3 * b + a] / (body_b.members * dt) : 0;
      any = any || kick[3 * b + a] != 0;
    }
  }
  if (any) add_body_velocity(sim, kick);
}

}  // namespace floe
