// Sec. 6, Alg. 2: a particle of an immiscible liquid that strays farther than
// c times its body's mean distance from the body's geometric centre x_cs is
// released from the constraint as free fluid of the same material. The paper
// compares |x - x_cm| with |c x_cs|, which depends on where the origin is; we
// read it as c times the mean of |x_i - x_cs| over the body (docs/design.md).
// The paper's rule puts the particle back near the centre of mass,
// x = x_cm + random(dx); the conservative rule leaves it where it is.
#include <cmath>

#include "stages/body_sums.hpp"
#include "backend/for_each.hpp"
#include "stages/stages.hpp"
#include "kernels/obstacles_k.hpp"
#include "kernels/release_k.hpp"
#include "state/make_grid.hpp"

namespace floe {

namespace {

/// Geometric centre x_cs and centre of mass x_cm of every body.
std::vector<double> body_centres(Simulation& sim) {
  const MaterialTable mt = sim.materials;
  const ParticleView P = sim.particles.view();
  return sum_over_bodies<8>(
      sim, FLOE_LAMBDA(Index p, double* o) {
        double m = mt.mass[P.material[p]];
        o[0] = 1, o[1] = P.x[p].x, o[2] = P.x[p].y, o[3] = P.x[p].z;
        o[4] = m, o[5] = m * P.x[p].x, o[6] = m * P.x[p].y, o[7] = m * P.x[p].z;
      });
}

/// Sum over each body of |x_i - x_cs|, given x_cs of every body (3 per body).
std::vector<double> distance_sums(Simulation& sim, const std::vector<double>& cs) {
  Array<double> centres(sim.exec, 0);
  centres.from_host(cs);
  const double* c = centres.data();
  const ParticleView P = sim.particles.view();
  return sum_over_bodies<1>(
      sim, FLOE_LAMBDA(Index p, double* o) {
        const double* k = c + 3 * P.body[p];
        double d[3] = {P.x[p].x - k[0], P.x[p].y - k[1], P.x[p].z - k[2]};
        o[0] = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      });
}
}  // namespace

void release_immiscible(Simulation& sim, double) {
  int nb = int(sim.bodies.size());
  std::vector<double> s = body_centres(sim), cs(3 * nb, 0.0);
  std::vector<ReleaseRow> table(nb);
  for (int b = 0; b < nb; ++b) {
    double n = s[8 * b], m = s[8 * b + 4];
    for (int a = 0; a < 3; ++a) cs[3 * b + a] = n > 0 ? s[8 * b + 1 + a] / n : 0.0;
    ReleaseRow& t = table[b];
    const Body& body = sim.bodies[b];
    const Material& mat = sim.scene.materials[body.material];
    t.on = body.immiscible && n > 1;
    t.c = mat.release_distance;
    t.conservative = mat.conservative_release;
    for (int a = 0; a < 3; ++a) t.com[a] = m > 0 ? s[8 * b + 5 + a] / m : 0.0;
  }
  std::vector<double> dist = distance_sums(sim, cs);
  for (int b = 0; b < nb; ++b) {
    double n = s[8 * b];
    table[b].mean_distance = n > 0 ? dist[b] / n : 0.0;
  }
  Array<ReleaseRow> tab(sim.exec, 0);
  tab.from_host(table);
  const ReleaseRow* T = tab.data();
  Array<int> released(sim.exec, sim.particles.size());
  int* rel = released.data();
  const ParticleView P = sim.particles.view();
  double h = sim.scene.h;
  DomainBox box = domain_box(sim.scene, sim.grid);
  std::uint64_t step = std::uint64_t(sim.step);
  FLOE_FOR(sim.exec, sim.particles.size(), p, {
    rel[p] = 0;
    int b = P.body[p];
    if (b < 0 || !strays(T[b], Vec3d(P.x[p]))) return;
    P.body[p] = -1;
    rel[p] = 1;
    if (T[b].conservative) return;
    Vec3d at = released_position(T[b], P.id[p], step, h);  // Alg. 2: back near x_cm
    double q[3] = {at.x, at.y, at.z};
    box.keep(q);
    P.x[p] = Vec3f{float(q[0]), float(q[1]), float(q[2])};
    P.x0[p] = P.x[p];
  });
  long long total = members_left(sim, released);
  if (total == 0) return;
  sim.report.released += total;
  rebuild_body_rest(sim);
}

}  // namespace floe
