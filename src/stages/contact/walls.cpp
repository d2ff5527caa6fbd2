// Rigid bodies against the walls and obstacles: held, not pushed away, and
// bounced (Eq. 18 for a body as a whole).
#include "stages/contact/contact.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "backend/for_each.hpp"
#include "decomposition/comm_clock.hpp"
#include "kernels/contact_k.hpp"
#include "kernels/shape_match_k.hpp"
#include "model/bodies.hpp"
#include "stages/body_sums.hpp"
#include "stages/stages.hpp"
#include "state/make_grid.hpp"

namespace floe::contact {

namespace {

/// A wall's push on a rigid body is estimated from the pressure of the cells
/// beside it (wall_push_share). Measured on a cube flush in a corner under
/// gravity, which nothing else pushes: the body's velocity away from a side
/// wall exceeds that estimate by 1-3 % of it, FLIP carries the excess on and
/// each step adds to it, and the cube crept 0.25 h off the walls in 2 s. The
/// push is taken with this much to spare (hold_against_walls): 0.01 h in 2 s.
constexpr double kWallPushSpare = 1.05;

/// How many particles are in each cell of the grid at their start-of-step
/// positions x0 (where p2g put them, so in cells this rank owns).
Array<int> particles_per_cell(Simulation& sim) {
  GridView v = sim.grid.view;
  Array<int> n(sim.exec, v.count());
  n.zero();
  int* c = n.data();
  const ParticleView pt = sim.particles.view();
  FLOE_FOR(sim.exec, sim.particles.size(), p, {
    Index l = owned_cell_of(v, pt.x0[p]);
    if (l >= 0) atomic_add(c + l, 1);
  });
  return n;
}

/// Whether any rigid body's particle, over all ranks, is in a cell beside a
/// wall or an obstacle: most steps none is, and then nothing needs counting.
bool rigid_beside_walls(Simulation& sim, const Array<int>& rigid) {
  GridView v = sim.grid.view;
  const int *solid = sim.grid.solid.data(), *rig = rigid.data();
  const ParticleView pt = sim.particles.view();
  double local = FLOE_SUM(sim.exec, sim.particles.size(), p, {
    int b = pt.body[p];
    if (b < 0 || !rig[b]) return 0.0;
    Index l = owned_cell_of(v, pt.x0[p]);
    return l >= 0 && beside_solid(v, solid, l) ? 1.0 : 0.0;
  });
  double total = 0;
  sim.dec.allreduce(&local, &total, 1, MPI_SUM);
  return total > 0;
}

/// Per rigid body, the contact row (wall_contact_rows) of each of the six wall
/// directions this step: +x, -x, +y, -y, +z, -z.
std::vector<double> wall_contacts(Simulation& sim, const Array<int>& rigid) {
  GridView v = sim.grid.view;
  Array<int> count = particles_per_cell(sim);
  Array<double> centres = body_centres(sim);
  const int *n = count.data(), *solid = sim.grid.solid.data(), *rig = rigid.data();
  const double *P = sim.grid.pressure.data(), *c = centres.data();
  const ParticleView pt = sim.particles.view();
  double unit = sim.materials.density[0] * v.h * v.h * v.h;  // rho_ref h^3
  return sum_over_bodies<6 * kWallRow>(
      sim, FLOE_LAMBDA(Index p, double* o) {
        double push[6] = {0, 0, 0, 0, 0, 0};
        int b = pt.body[p];
        Index l = owned_cell_of(v, pt.x0[p]);
        if (rig[b] && l >= 0) wall_push_share(v, solid, P[l] * unit, n[l], l, push);
        Vec3d r = Vec3d(pt.x[p]) - Vec3d(c[3 * b], c[3 * b + 1], c[3 * b + 2]);
        wall_contact_rows(push, r, o);
      });
}

/// Moves the particles of each body b by kick[3 b..] dt and turns them by
/// spin[3 b..] dt about its centre; their velocities gain the kick and the
/// spin's, as the body's centre and frame do.
void move_rigidly(Simulation& sim, const std::vector<double>& kick, const std::vector<double>& spin,
                  double dt) {
  int nb = int(sim.bodies.size());
  std::vector<double> row(9 * nb);  // kick, spin, centre after the move
  for (int b = 0; b < nb; ++b) {
    Body& body = sim.bodies[b];
    Vec3d w(spin[3 * b], spin[3 * b + 1], spin[3 * b + 2]);
    for (int a = 0; a < 3; ++a) {
      body.velocity[a] += kick[3 * b + a], body.com[a] += kick[3 * b + a] * dt;
      row[9 * b + a] = kick[3 * b + a], row[9 * b + 3 + a] = w[a], row[9 * b + 6 + a] = body.com[a];
    }
    for (int k = 0; k < 3; ++k) {  // R <- turn(w dt) R, column by column
      Vec3d col =
          turned(dt * w, Vec3d(body.rotation[k], body.rotation[3 + k], body.rotation[6 + k]));
      body.rotation[k] = col.x, body.rotation[3 + k] = col.y, body.rotation[6 + k] = col.z;
    }
  }
  Array<double> rows(sim.exec, 0);
  rows.from_host(row);
  const double* R = rows.data();
  const ParticleView pt = sim.particles.view();
  FLOE_FOR(sim.exec, sim.particles.size(), p, {
    int b = pt.body[p];
    if (b < 0) return;
    const double* t = R + 9 * b;
    Vec3d kick(t[0], t[1], t[2]), w(t[3], t[4], t[5]), c(t[6], t[7], t[8]);
    if (dot(kick, kick) == 0 && dot(w, w) == 0) return;  // a body the walls left alone
    Vec3d r = turned(dt * w, Vec3d(pt.x[p]) + dt * kick - c);
    pt.x[p] = (c + r).to_float();
    pt.v[p] = (Vec3d(pt.v[p]) + kick + cross(w, r)).to_float();
  });
}

}  // namespace

void rigid_wall_impulses(Simulation& sim, const std::vector<double>& t, double dt,
                         std::vector<double>& kick) {
  double resting = resting_speed(sim.scene.gravity, dt);
  int nb = int(sim.bodies.size());
  std::vector<int> rigid = rigid_bodies(sim);
  bool any = false;
  for (int b = 0; b < nb; ++b)
    for (int a = 0; a < 3; ++a) any = any || (rigid[b] && t[3 * b + a] != 0);
  if (!any) return;
  // The velocity of each body's centre now: its particles' momentum over their mass.
  std::vector<double> sums = body_momentum_sums(sim);
  for (int b = 0; b < nb; ++b) {
    const double* now = &sums[Index(b) * kMomentumSums];  // mass, momentum, ...
    if (!rigid[b] || !(now[0] > 0)) continue;
    const Material& mtl = sim.scene.materials[sim.bodies[b].material];
    const double* into = sim.bodies[b].velocity;  // its centre's over the step, before contact
    bool hit = false;
    for (int a = 0; a < 3; ++a) hit = hit || t[3 * b + a] * into[a] < 0;
    if (!hit) continue;
    for (int a = 0; a < 3; ++a) {
      double V = now[1 + a] / now[0];
      bool normal = t[3 * b + a] * into[a] < 0;
      double bounce = std::fabs(into[a]) > resting ? mtl.bounce : 0.0;
      kick[3 * b + a] +=
          normal ? -bounce * into[a] - V : (t[3 * b + a] == 0 ? -mtl.damping * V : 0.0);
    }
  }
}

void collider_impulses(Simulation& sim, const std::vector<double>& carried,
                       std::vector<double>& kick) {
  int nb = int(sim.bodies.size());
  std::vector<int> rigid = rigid_bodies(sim);
  bool any = false;
  for (int b = 0; b < nb; ++b)
    for (int k = 0; k < 6; ++k) any = any || (rigid[b] && carried[kCarried * b + k] > 0);
  if (!any) return;
  std::vector<double> sums = body_momentum_sums(sim);
  for (int b = 0; b < nb; ++b) {
    const double* now = &sums[Index(b) * kMomentumSums];  // mass, momentum, ...
    if (!rigid[b] || !(now[0] > 0)) continue;
    for (int a = 0; a < 3; ++a)
      for (int side = 0; side < 2; ++side) {
        int dir = a + 3 * side;
        if (!(carried[kCarried * b + dir] > 0)) continue;
        double sign = side ? -1.0 : 1.0, least = carried[kCarried * b + 6 + dir];
        double along = sign * (now[1 + a] / now[0] + kick[3 * b + a]);
        if (along < least) kick[3 * b + a] += sign * (least - along);
      }
  }
}

void hold_against_walls(Simulation& sim, double dt) {
  std::vector<int> rigid = rigid_bodies(sim);
  bool any = false;
  for (int r : rigid) any = any || r;
  if (!any) return;
  Array<int> on = on_backend(sim, rigid);
  if (!rigid_beside_walls(sim, on)) return;
  // Offsets from where the particles are now, about the com shape matching
  // moved: move_rigidly turns them there. Taken from x0 about the new com, the
  // step's fall dc read as a spin (-dc x P) and the hold left 1.8 % of each
  // step's turn: a cube resting in a corner turned on, 0.84 mm in 2 s (APIC).
  std::vector<double> rows = wall_contacts(sim, on), mom = body_momentum_sums(sim, BodyAt::now);
  int nb = int(sim.bodies.size());
  std::vector<double> kick(3 * nb, 0.0), spin(3 * nb, 0.0);
  bool moved = false;
  for (int b = 0; b < nb; ++b) {
    const double* m = &mom[Index(b) * kMomentumSums];  // mass, momentum, L, inertia
    if (!rigid[b] || !(m[0] > 0)) continue;
    Vec3d L(m[4], m[5], m[6]), turn;
    for (int w = 0; w < 6; ++w) {
      const double* row = &rows[Index(b) * 6 * kWallRow + kWallRow * w];
      int a = w / 2;
      double sign = w % 2 ? -1.0 : 1.0, dv = row[0] / m[0];
      double away = sign * (m[1 + a] / m[0] + kick[3 * b + a]);
      double taken = dv > 0 && away > 0 ? std::min(kWallPushSpare * dv, away) : 0.0;
      kick[3 * b + a] -= sign * taken;
      turn = turn + patch_turn(row, w, row[0] - taken * m[0], L + turn);
    }
    const double held[3] = {turn.x, turn.y, turn.z};
    spin_from(m, held, &spin[3 * b]);
    for (int a = 0; a < 3; ++a) moved = moved || kick[3 * b + a] != 0 || spin[3 * b + a] != 0;
  }
  if (moved) move_rigidly(sim, kick, spin, dt);
}

}  // namespace floe::contact
