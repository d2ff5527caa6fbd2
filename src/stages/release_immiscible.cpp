// Sec. 6, Alg. 2: a particle of an immiscible liquid that strays farther than
// c times its body's mean distance from the body's geometric centre x_cs is
// released from the constraint as free fluid of the same material. The paper
// compares |x - x_cm| with |c x_cs|, which depends on where the origin is; we
// read it as c times the mean of |x_i - x_cs| over the body (docs/design.md).
// The paper's rule puts the particle back near the centre of mass,
// x = x_cm + random(dx); the conservative rule leaves it where it is.
#include <cmath>

#include "floe/body_sums.hpp"
#include "floe/stages.hpp"
#include "kernels/hash_k.hpp"
#include "kernels/obstacles_k.hpp"

namespace floe {

namespace {
/// Per body: flag (1: immiscible), c, conservative, x_cm (3), mean distance.
constexpr int kRelease = 7;

/// Geometric centre x_cs and centre of mass x_cm of every body.
std::vector<double> body_centres(Simulation& sim) {
  const MaterialTable mt = sim.materials;
  const Vec3f* x = sim.particles.x.data();
  const int* mat = sim.particles.material.data();
  return sum_over_bodies<8>(
      sim, FLOE_LAMBDA(Index p, double* o) {
        double m = mt.mass[mat[p]];
        o[0] = 1, o[1] = x[p].x, o[2] = x[p].y, o[3] = x[p].z;
        o[4] = m, o[5] = m * x[p].x, o[6] = m * x[p].y, o[7] = m * x[p].z;
      });
}

/// Sum over each body of |x_i - x_cs|, given x_cs of every body (3 per body).
std::vector<double> distance_sums(Simulation& sim, const std::vector<double>& cs) {
  Array<double> centres(sim.exec, 0);
  centres.from_host(cs);
  const double* c = centres.data();
  const Vec3f* x = sim.particles.x.data();
  const int* body = sim.particles.body.data();
  return sum_over_bodies<1>(
      sim, FLOE_LAMBDA(Index p, double* o) {
        const double* k = c + 3 * body[p];
        double d[3] = {x[p].x - k[0], x[p].y - k[1], x[p].z - k[2]};
        o[0] = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      });
}
}  // namespace

void release_immiscible(Simulation& sim, double) {
  int nb = int(sim.bodies.size());
  std::vector<double> s = body_centres(sim), cs(3 * nb, 0.0), table(kRelease * nb, 0.0);
  for (int b = 0; b < nb; ++b) {
    double n = s[8 * b], m = s[8 * b + 4];
    for (int a = 0; a < 3; ++a) cs[3 * b + a] = n > 0 ? s[8 * b + 1 + a] / n : 0.0;
    double* t = table.data() + kRelease * b;
    const Body& body = sim.bodies[b];
    const Material& mat = sim.scene.materials[body.material];
    t[0] = body.immiscible && n > 1 ? 1.0 : 0.0;
    t[1] = mat.release_distance;
    t[2] = mat.conservative_release ? 1.0 : 0.0;
    for (int a = 0; a < 3; ++a) t[3 + a] = m > 0 ? s[8 * b + 5 + a] / m : 0.0;
  }
  std::vector<double> dist = distance_sums(sim, cs);
  for (int b = 0; b < nb; ++b) {
    double n = s[8 * b];
    table[kRelease * b + 6] = n > 0 ? dist[b] / n : 0.0;
  }
  Array<double> tab(sim.exec, 0);
  tab.from_host(table);
  const double* T = tab.data();
  Array<int> released(sim.exec, sim.particles.size());
  int* rel = released.data();
  Vec3f* x = sim.particles.x.data();
  Vec3f* x0 = sim.particles.x0.data();
  int* body = sim.particles.body.data();
  const std::int64_t* id = sim.particles.id.data();
  double h = sim.scene.h;
  DomainBox box = domain_box(sim.scene);
  std::uint64_t step = std::uint64_t(sim.step);
  parallel_for(
      sim.exec, sim.particles.size(), FLOE_LAMBDA(Index p) {
        rel[p] = 0;
        int b = body[p];
        if (b < 0) return;
        const double* t = T + kRelease * b;
        if (t[0] == 0) return;
        double d[3] = {x[p].x - t[3], x[p].y - t[4], x[p].z - t[5]};
        if (sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) <= t[1] * t[6]) return;
        body[p] = -1;
        rel[p] = 1;
        if (t[2] != 0) return;
        // Alg. 2: back to x_cm + random(dx), from a hash of the particle and step.
        double q[3];
        for (int a = 0; a < 3; ++a) {
          std::uint64_t key = (std::uint64_t(id[p]) * 3 + a) ^ (step << 44);
          q[a] = t[3 + a] + (unit_random(key) - 0.5) * h;
        }
        box.keep(q);
        x[p] = Vec3f{float(q[0]), float(q[1]), float(q[2])};
        x0[p] = x[p];
      });
  long long total = members_left(sim, released);
  if (total == 0) return;
  sim.report.released += total;
  rebuild_body_rest(sim);
}

}  // namespace floe
