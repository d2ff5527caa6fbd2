// Eqs. 17-18 and solid-solid contact: solid particles keep inside the walls
// shrunk by lambda h, out of the obstacles grown by it and out of the other
// bodies' volumes. A soft body's particles are moved one by one (shape matching
// brings the body back); a rigid body moves as a whole, by the one translation
// that takes its deepest particle on each axis out, so it stays on a rigid
// motion through every contact.
#include <mpi.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "floe/bodies.hpp"
#include "floe/body_sums.hpp"
#include "floe/comm_clock.hpp"
#include "floe/for_each.hpp"
#include "floe/stages.hpp"
#include "kernels/contact_k.hpp"
#include "kernels/shape_match_k.hpp"

namespace floe {

namespace {
/// Passes of body-body contact per step (each halves what overlap is left where
/// one of the two cannot move).
constexpr int kContactPasses = 8;
/// A wall's push on a rigid body is estimated from the pressure of the cells
/// beside it (wall_push_share). Measured on a cube flush in a corner under
/// gravity, which nothing else pushes: the body's velocity away from a side
/// wall exceeds that estimate by 1-3 % of it, FLIP carries the excess on and
/// each step adds to it, and the cube crept 0.25 h off the walls in 2 s. The
/// push is taken with this much to spare (hold_against_walls): 0.01 h in 2 s.
constexpr double kWallPushSpare = 1.05;

/// Per material: the shrunk walls P_min, P_max (Eq. 17) and the damping d.
struct Walls {
  double lo[kMaxMaterials], hi[kMaxMaterials][3], d[kMaxMaterials];
  int solid[kMaxMaterials];  // an immiscible liquid meets the walls as fluid does
};

Walls shrunk_walls(const Scene& s) {
  Walls w{};
  for (size_t m = 0; m < s.materials.size(); ++m) {
    w.lo[m] = s.materials[m].shrink * s.h;
    for (int a = 0; a < 3; ++a) w.hi[m][a] = s.size[a] - s.materials[m].shrink * s.h;
    w.d[m] = s.materials[m].damping;
    w.solid[m] = s.materials[m].solid;
  }
  return w;
}

/// What the contact kernel leaves, summed or maximised over the particles: per
/// body P_0 - P (Eq. 18) and the deepest move along +x, +y, +z, -x, -y, -z
/// (rigid bodies); per pair (b, o) of bodies the outward normals of o at b's
/// particles inside o, and their count.
struct ContactSums {
  std::vector<double> pushed, deepest, pairs;
};

/// 1 for each rigid body (is_rigid), 0 for the others.
std::vector<int> rigid_bodies(const Simulation& sim) {
  std::vector<int> out;
  for (const Body& b : sim.bodies) out.push_back(is_rigid(b, sim.scene.materials[b.material]));
  return out;
}

/// A per-body flag list on the backend, for the kernels.
Array<int> on_backend(const Simulation& sim, const std::vector<int>& flags) {
  Array<int> a(sim.exec, 0);
  a.from_host(flags);
  return a;
}

/// How far inside the walls every particle stays (DomainBox::eps).
double box_eps(const Scene& s) {
  return domain_box(s).eps;
}

/// Where a rigid body may go on each axis: its particles' lowest and highest
/// coordinates against the walls shrunk by lambda h. Measured only for the
/// bodies that moved (6 reductions each: contact steps only).
std::vector<double> room(Simulation& sim, const std::vector<int>& which) {
  int nb = int(sim.bodies.size());
  std::vector<double> local(6 * nb, -1e300), out(6 * nb);
  const ParticleView pt = sim.particles.view();
  for (int b = 0; b < nb; ++b)
    for (int a = 0; a < 3 && which[b]; ++a)
      for (int side = 0; side < 2; ++side) {
        double sign = side ? -1.0 : 1.0;  // the highest coordinate, and minus the lowest
        local[6 * b + 3 * side + a] = FLOE_MAX(sim.exec, sim.particles.size(), p, {
          return pt.body[p] == b ? sign * double((&pt.x[p].x)[a]) : -1e300;
        });
      }
  sim.dec.allreduce(local.data(), out.data(), 6 * nb, MPI_MAX);
  return out;
}

/// How each rigid body moves after a contact pass: its deepest move out on
/// each axis less its deepest move back, kept where the walls leave it room;
/// a body with no room on an axis (turned wider than the shrunk box) is
/// squeezed, for unsqueeze.
struct RigidMoves {
  std::vector<double> t;
  std::vector<int> squeezed;
};

RigidMoves rigid_moves(Simulation& sim, const std::vector<double>& deepest) {
  int nb = int(sim.bodies.size());
  RigidMoves m{std::vector<double>(3 * nb, 0.0), std::vector<int>(nb, 0)};
  std::vector<int> moved(nb, 0);
  bool any = false;
  for (int b = 0; b < nb; ++b)
    for (int k = 0; k < 6; ++k) moved[b] |= deepest[6 * b + k] > 0, any = any || moved[b];
  if (!any) return m;
  std::vector<double> r = room(sim, moved);
  const Scene& s = sim.scene;
  for (int b = 0; b < nb; ++b) {
    if (!moved[b]) continue;
    double lambda_h = s.materials[sim.bodies[b].material].shrink * s.h;
    for (int a = 0; a < 3; ++a) {
      double lowest = -r[6 * b + 3 + a], highest = r[6 * b + a];
      double down = lambda_h - lowest, up = s.size[a] - lambda_h - highest;  // t in [down, up]
      // No room inside the shrunk walls: the band between them and the walls
      // takes it (Sec. 5.1 allows the body into the virtual boundary).
      if (down > up) down = box_eps(s) - lowest, up = s.size[a] - box_eps(s) - highest;
      double t = deepest[6 * b + a] - deepest[6 * b + 3 + a];
      m.squeezed[b] |= down > up;
      m.t[3 * b + a] = down > up ? t : std::min(std::max(t, down), up);
    }
  }
  return m;
}

void translate_rigid_bodies(Simulation& sim, const std::vector<double>& t) {
  bool any = false;
  for (double d : t) any = any || d != 0;
  if (!any) return;
  Array<double> shift(sim.exec, 0);
  shift.from_host(t);
  const double* T = shift.data();
  const ParticleView P = sim.particles.view();
  for (size_t b = 0; b < sim.bodies.size(); ++b)
    for (int a = 0; a < 3; ++a) sim.bodies[b].com[a] += t[3 * b + a];
  Array<int> rigid = on_backend(sim, rigid_bodies(sim));
  const int* rg = rigid.data();
  FLOE_FOR(sim.exec, sim.particles.size(), p, {
    int b = P.body[p];
    if (b < 0 || !rg[b]) return;
    P.x[p] = Vec3f{float(P.x[p].x + T[3 * b]), float(P.x[p].y + T[3 * b + 1]),
                   float(P.x[p].z + T[3 * b + 2])};
  });
}

/// What one contact pass meets and does.
struct Pass {
  bool bodies = true, walls = true;  // other bodies' volumes; walls and obstacles
  bool velocities = true;            // Eqs. 18-19 and the pair sums, or the positions alone
};

ContactSums contact(Simulation& sim, Pass pass) {
  int nb = int(sim.bodies.size());
  const Scene& s = sim.scene;
  Walls w = shrunk_walls(s);
  DomainBox box = domain_box(s);
  ObstacleList obs = box.obs;
  double top[3] = {box.hi[0], box.hi[1], box.hi[2]};
  Array<int> rigid = on_backend(sim, rigid_bodies(sim));
  Array<BodyFrame> frames = body_frames(sim);
  Array<double> sums(sim.exec, 3 * nb + 4 * nb * nb), deep(sim.exec, 6 * nb);
  sums.zero();
  deep.zero();
  double* P = sums.data();
  double* C = P + 3 * nb;
  double* D = deep.data();
  const int* rg = rigid.data();
  const BodyFrame* F = frames.data();
  const ParticleView pt = sim.particles.view();
  FLOE_FOR(sim.exec, sim.particles.size(), p, {
    int b = pt.body[p];
    if (b < 0) return;
    int m = pt.material[p];
    if (!w.solid[m]) return;
    double q[3] = {pt.x[p].x, pt.x[p].y, pt.x[p].z}, u[3] = {pt.v[p].x, pt.v[p].y, pt.v[p].z};
    double start[3] = {q[0], q[1], q[2]}, pushed[3] = {0, 0, 0};
    bool touched = false;
    // Other bodies' volumes: each pair counts its contacts and sums the
    // normals, for the one impulse the pair exchanges (pair_impulses).
    for (int o = 0; o < nb && pass.bodies; ++o) {
      if (o == b) continue;
      double n[4] = {0, 0, 0, 1};
      if (!leave_body(F[o], q, F[b].c, n)) continue;
      touched = true;
      atomic_add_keyed<4>(C + 4 * (Index(b) * nb + o), b * nb + o, n);
    }
    if (pass.walls) keep_off_walls(q, u, w.lo[m], w.hi[m], obs, top, w.lo[m], pushed);
    bool walled = pushed[0] != 0 || pushed[1] != 0 || pushed[2] != 0;
    if (!touched && !walled) return;
    if (!rg[b]) {  // a soft body: this particle alone
      if (walled && pass.velocities) {
        atomic_add_keyed<3>(P + 3 * b, b, pushed);  // summed over the body, Eq. 18
        wall_friction(u, pushed, w.d[m]);           // Fig. 4a
      }
      if (pass.velocities) pt.v[p] = Vec3f{float(u[0]), float(u[1]), float(u[2])};
      pt.x[p] = Vec3f{float(q[0]), float(q[1]), float(q[2])};
      return;
    }
    // A rigid body moves and changes its velocity as a whole (rigid_moves,
    // rigid_wall_impulses).
    for (int a = 0; a < 3; ++a) {
      double d = q[a] - start[a];
      if (d > 0) atomic_max_nonneg(D + 6 * b + a, d);
      if (d < 0) atomic_max_nonneg(D + 6 * b + 3 + a, -d);
    }
  });
  ContactSums out;
  std::vector<double> total = sum_over_ranks(sim, sums), local = deep.to_host();
  out.pushed.assign(total.begin(), total.begin() + 3 * nb);
  out.pairs.assign(total.begin() + 3 * nb, total.end());
  out.deepest.resize(6 * nb);
  sim.dec.allreduce(local.data(), out.deepest.data(), 6 * nb, MPI_MAX);
  return out;
}

/// Moves the particles of the flagged bodies by move(p, q) on their positions q.
template <class Move>
void move_members(Simulation& sim, const Array<int>& flagged, Move move) {
  const ParticleView P = sim.particles.view();
  const int* on = flagged.data();
  FLOE_FOR(sim.exec, sim.particles.size(), p, {
    int b = P.body[p];
    if (b < 0 || !on[b]) return;
    double q[3] = {P.x[p].x, P.x[p].y, P.x[p].z};
    move(p, q);
    P.x[p] = Vec3f{float(q[0]), float(q[1]), float(q[2])};
  });
}

/// A rigid body squeezed between two walls (turned so that it is wider than
/// the shrunk box on an axis): its particles are moved inside one by one and
/// the body takes the best rigid motion of where they went (Eqs. 9-10, alpha
/// 1), which turns it away from the walls; a few rounds, then the translation.
void unsqueeze(Simulation& sim, std::vector<int> which) {
  int nb = int(sim.bodies.size());
  Walls w = shrunk_walls(sim.scene);
  DomainBox box = domain_box(sim.scene);
  ObstacleList obs = box.obs;
  double top[3] = {box.hi[0], box.hi[1], box.hi[2]};
  const ParticleView P = sim.particles.view();
  for (int round = 0; round <= kContactPasses; ++round) {
    bool any = false;
    for (int s : which) any = any || s;
    if (!any) return;
    Array<int> on = on_backend(sim, which);
    const int* sq = on.data();
    move_members(
        sim, on, FLOE_LAMBDA(Index p, double q[3]) {
          int m = P.material[p];
          double u[3] = {0, 0, 0}, pushed[3] = {0, 0, 0};
          keep_off_walls(q, u, w.lo[m], w.hi[m], obs, top, w.lo[m], pushed);
        });
    std::vector<double> sums = body_step_sums(sim);
    std::vector<BodyGoalRow> table(nb);
    for (int b = 0; b < nb; ++b) {
      if (!which[b]) continue;
      BodyGoal g = match_body(sim.bodies[b], sums.data() + Index(b) * kBodySums);
      for (int i = 0; i < 27; ++i) table[b].C[i] = g.C[i];  // rigid: C = [R 0 0]
      table[b].c = Vec3d(g.c[0], g.c[1], g.c[2]);
    }
    Array<BodyGoalRow> goals(sim.exec, 0);
    goals.from_host(table);
    const BodyGoalRow* G = goals.data();
    FLOE_FOR(sim.exec, sim.particles.size(), p, {
      int b = P.body[p];
      if (b < 0 || !sq[b]) return;
      P.x[p] = goal_position(G[b], Vec3d(P.rest[p])).to_float();  // Eq. 13
    });
    RigidMoves m = rigid_moves(sim, contact(sim, Pass{false, true, false}).deepest);
    translate_rigid_bodies(sim, m.t);
    which = m.squeezed;
  }
  // Still wider than the box: its particles stay inside the walls one by one
  // this step (the only case where contact bends a rigid body), and the run log
  // says so.
  move_members(
      sim, on_backend(sim, which), FLOE_LAMBDA(Index, double q[3]) { box.keep(q); });
  int rank = 0;
  MPI_Comm_rank(sim.dec.comm, &rank);
  for (size_t b = 0; b < which.size() && rank == 0; ++b)
    if (which[b])
      std::fprintf(
          stderr,
          "floe: step %lld: rigid body %zu is wider than the box; kept inside it particle "
          "by particle\n",
          (long long)sim.step, b);
}

/// Two bodies in contact exchange one impulse along the pair's mean normal,
/// as two rigid bodies with the restitution of their mean bounce would: the
/// relative velocity of their centres along it goes, and comes back gamma
/// times; momentum is kept. Adds the velocity changes to kick.
void pair_impulses(const Simulation& sim, const std::vector<double>& pairs,
                   std::vector<double>& kick) {
  int nb = int(sim.bodies.size());
  for (int b = 0; b < nb; ++b)
    for (int o = b + 1; o < nb; ++o) {
      const double *bo = &pairs[4 * (Index(b) * nb + o)], *ob = &pairs[4 * (Index(o) * nb + b)];
      if (bo[3] + ob[3] == 0) continue;
      const Body &B = sim.bodies[b], &O = sim.bodies[o];
      if (!(B.mass > 0 && O.mass > 0)) continue;
      double n[3], len = 0, vn = 0;  // from o towards b
      for (int a = 0; a < 3; ++a) n[a] = bo[a] - ob[a], len += n[a] * n[a];
      if (!(len > 0)) continue;
      for (int a = 0; a < 3; ++a)
        n[a] /= std::sqrt(len), vn += (B.velocity[a] - O.velocity[a]) * n[a];
      if (vn >= 0) continue;  // separating
      double e =
          0.5 * (sim.scene.materials[B.material].bounce + sim.scene.materials[O.material].bounce);
      double j = -(1 + e) * vn / (1 / B.mass + 1 / O.mass);
      for (int a = 0; a < 3; ++a) {
        kick[3 * b + a] += j * n[a] / B.mass;
        kick[3 * o + a] -= j * n[a] / O.mass;
      }
    }
}

/// Eq. 18 for a rigid body as a whole: where the walls or an obstacle moved it
/// back along an axis (t, this step) while its centre was moving into them,
/// its velocity along that axis comes back gamma times reversed, and along the
/// other axes loses the share d (friction); an impulse on the body, its spin
/// kept. A body that met the wall no faster than two steps of gravity bring
/// is resting on it, not landing: it stops there (gamma 0), or it would hop
/// off the floor every step. Adds the velocity changes to kick.
void rigid_wall_impulses(Simulation& sim, const std::vector<double>& t, double dt,
                         std::vector<double>& kick) {
  const Vec3& g = sim.scene.gravity;
  double resting = 2 * std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]) * dt;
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
        Vec3d r = Vec3d(pt.x0[p]) - Vec3d(c[3 * b], c[3 * b + 1], c[3 * b + 2]);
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

/// The pressure solve sees a rigid body as liquid: against a wall the body's own
/// pressure pushes on the wall, and the wall pushes back as it would on a liquid
/// column that spreads, so a body resting against a side wall slides off it, and
/// the spreading turns it. A wall holds a rigid body but does not push it away
/// (Eq. 18 with gamma 0; the bounce is rigid_wall_impulses'): each wall's push
/// on the body this step is kept only as far as it stops the body moving into
/// the wall, and what it keeps holds the body against turning as far as its
/// contact patch reaches (patch_turn). The particles lose the velocity and
/// the spin, and the distance and the turn they made this step.
void hold_against_walls(Simulation& sim, double dt) {
  std::vector<int> rigid = rigid_bodies(sim);
  bool any = false;
  for (int r : rigid) any = any || r;
  if (!any) return;
  Array<int> on = on_backend(sim, rigid);
  if (!rigid_beside_walls(sim, on)) return;
  std::vector<double> rows = wall_contacts(sim, on), mom = body_momentum_sums(sim);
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
    Eigen::Matrix3d I = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(m + 7);
    if (I.determinant() > 0) {  // a line of particles has no turn to hold
      Eigen::Vector3d w = I.inverse() * Eigen::Vector3d(turn.x, turn.y, turn.z);
      for (int a = 0; a < 3; ++a) spin[3 * b + a] = w(a);
    }
    for (int a = 0; a < 3; ++a) moved = moved || kick[3 * b + a] != 0 || spin[3 * b + a] != 0;
  }
  if (moved) move_rigidly(sim, kick, spin, dt);
}

}  // namespace

void virtual_boundary(Simulation& sim, double dt) {
  int nb = int(sim.bodies.size());
  if (nb == 0) return;
  hold_against_walls(sim, dt);
  // Walls first, then the other bodies (a body the walls moved may now
  // overlap another), each pass with its velocity changes.
  ContactSums c = contact(sim, Pass{false, true, true});
  RigidMoves walls = rigid_moves(sim, c.deepest);
  translate_rigid_bodies(sim, walls.t);
  unsqueeze(sim, walls.squeezed);
  std::vector<double> pairs(4 * nb * nb, 0.0);
  if (nb > 1) {
    ContactSums touching = contact(sim, Pass{true, false, true});
    translate_rigid_bodies(sim, rigid_moves(sim, touching.deepest).t);
    pairs = touching.pairs;
  }
  // A body pressed between another and a wall moves out by half the overlap
  // per pass, and the walls take it back: a few rounds of the two, positions
  // only, close what is left, the walls last.
  bool any_pair = false;
  for (double n : pairs) any_pair = any_pair || n != 0;
  for (int round = 1; round < kContactPasses && any_pair; ++round)
    for (Pass p : {Pass{false, true, false}, Pass{true, false, false}})
      translate_rigid_bodies(sim, rigid_moves(sim, contact(sim, p).deepest).t);
  if (any_pair)
    translate_rigid_bodies(sim, rigid_moves(sim, contact(sim, Pass{false, true, false}).deepest).t);
  // Eq. 18: a soft body takes the velocity change gamma (P_0 - P), summed over
  // its penetrating particles (contact sums them for soft bodies only) and
  // spread over its N particles per step; a rigid body its impulse off the
  // walls; and both the impulses of the bodies they touch.
  std::vector<double> kick(3 * nb, 0.0);
  pair_impulses(sim, pairs, kick);
  rigid_wall_impulses(sim, walls.t, dt, kick);
  bool any = false;
  for (int b = 0; b < nb; ++b) {
    const Body& body = sim.bodies[b];
    double gamma = sim.scene.materials[body.material].bounce;
    for (int a = 0; a < 3; ++a) {
      double& k = kick[3 * b + a];
      if (body.members > 0) k += gamma * c.pushed[3 * b + a] / (body.members * dt);
      any = any || k != 0;
    }
  }
  if (any) add_body_velocity(sim, kick);
}

}  // namespace floe
