#include <algorithm>

#include "model/bodies.hpp"
#include "stages/body_sums.hpp"
#include "backend/for_each.hpp"
#include "stages/stages.hpp"
#include "kernels/obstacles_k.hpp"
#include "kernels/shape_match_k.hpp"
#include "kernels/transfer_k.hpp"
#include "state/make_grid.hpp"

namespace floe {

namespace {

/// Whether a body takes Eq. 16 in the frame turning with it: a soft body
/// under the paper's constraint, with APIC.
bool turns_with_eq16(const Body& b, bool affine) {
  return affine && b.mode != MatchMode::rigid && b.constraint == Constraint::shape_matching;
}

/// Shape matching is the body's own constraint: no torque acts in it. Eq. 16
/// in the turning frame keeps the frame's spin w x r whole at the matched
/// positions, so a body the spin stretches would gain angular momentum as its
/// particles move out at the same w (measured: 5.6 % of E in 5 turns at 64
/// cells, quadratic, beta 0.5); the spin dw = I^-1 (L_before - L_after) that
/// each turning body (not clamped) then takes gives it back the angular
/// momentum the grid gave its particles.
void keep_angular_momentum(Simulation& sim, const std::vector<double>& before) {
  const bool affine = sim.particles.columns.affine;
  std::vector<double> after = body_momentum_sums(sim, BodyAt::now);
  std::vector<double> dw(3 * sim.bodies.size(), 0.0);
  for (size_t b = 0; b < sim.bodies.size(); ++b) {
    const Body& body = sim.bodies[b];
    if (!turns_with_eq16(body, affine) || body.clamped) continue;
    spin_to_keep(&before[b * kMomentumSums], &after[b * kMomentumSums], &dw[3 * b]);
  }
  add_body_spin(sim, dw);
}

}  // namespace

void shape_match(Simulation& sim, double dt) {
  int nb = int(sim.bodies.size());
  if (nb == 0) return;
  const bool affine = sim.particles.columns.affine;
  bool any_rigid_fluid = false, any_turning = false;
  for (const Body& b : sim.bodies) {
    any_rigid_fluid |= b.constraint == Constraint::rigid_fluid;
    any_turning |= turns_with_eq16(b, affine);
  }
  std::vector<double> sums = body_step_sums(sim);
  std::vector<double> momentum;  // about the step's start, the grid's velocities
  if (any_rigid_fluid || any_turning) momentum = body_momentum_sums(sim);
  std::vector<BodyGoalRow> table(nb);
  for (int b = 0; b < nb; ++b) {
    Body& body = sim.bodies[b];
    BodyGoalRow& t = table[b];
    double before[3] = {body.com[0], body.com[1], body.com[2]}, V[3] = {0, 0, 0}, w[3] = {0, 0, 0};
    double turned[9];
    std::copy(body.rotation, body.rotation + 9, turned);
    BodyGoal g = body.constraint == Constraint::rigid_fluid
                     ? rigid_fluid_step(body, momentum.data() + Index(b) * kMomentumSums, dt, V, w)
                     : match_body(body, sums.data() + Index(b) * kBodySums);
    for (int a = 0; a < 3; ++a) body.velocity[a] = (body.com[a] - before[a]) / dt;
    // APIC: a rigid body's particles move with the body, V + w x (x - x_cm),
    // w from this step's turn R R_old^T (Eq. 16's mean of the particle's
    // velocity and its move lags the turn and takes the spin; the affine
    // transfer carries the body's motion to the grid and back unchanged). Soft
    // bodies take Eq. 16 in the frame turning with them (eq16_turning).
    // Macklin's goals are rigid whatever the mode (match_body).
    bool rigid_apic = affine && body.constraint != Constraint::rigid_fluid &&
                      (body.mode == MatchMode::rigid || body.constraint == Constraint::macklin);
    bool turning = turns_with_eq16(body, affine);
    if (rigid_apic || turning) {
      body_spin(turned, body.rotation, dt, w);
      for (int a = 0; a < 3; ++a) V[a] = body.velocity[a];
    }
    if (turning) {
      std::copy(body.rotation, body.rotation + 9, t.R);
      std::copy(turned, turned + 9, t.R0);
      t.com = Vec3d(body.com[0], body.com[1], body.com[2]);
      t.com0 = Vec3d(before[0], before[1], before[2]);
    }
    for (int i = 0; i < 27; ++i) t.C[i] = g.C[i];
    t.c = Vec3d(g.c[0], g.c[1], g.c[2]);
    bool ours = body.constraint == Constraint::shape_matching;
    t.alpha = body.members > 0 ? (ours ? body.alpha : 1.0) : 0.0;
    t.rule = rigid_apic ? VelocityRule::rigid_motion
                        : turning ? VelocityRule::eq16_turning : VelocityRule(int(body.constraint));
    t.V = Vec3d(V[0], V[1], V[2]), t.omega = Vec3d(w[0], w[1], w[2]);
    t.clamped = body.clamped;
    t.clamp_lo = Vec3d(body.clamp_lo[0], body.clamp_lo[1], body.clamp_lo[2]);
    t.clamp_hi = Vec3d(body.clamp_hi[0], body.clamp_hi[1], body.clamp_hi[2]);
    t.rest_com = Vec3d(body.rest_com[0], body.rest_com[1], body.rest_com[2]);
  }
  Array<BodyGoalRow> goals(sim.exec, 0);
  goals.from_host(table);
  const BodyGoalRow* G = goals.data();
  const MaterialTable mt = sim.materials;
  DomainBox box = domain_box(sim.scene, sim.grid);
  Vec3d grav(sim.scene.gravity[0], sim.scene.gravity[1], sim.scene.gravity[2]);
  const ParticleView P = sim.particles.view();
  FLOE_FOR(sim.exec, sim.particles.size(), p, {
    int b = P.body[p];
    if (b < 0) return;
    const BodyGoalRow& t = G[b];
    Vec3d q(P.rest[p]);
    Vec3d xs = toward_goal(Vec3d(P.x[p]), goal_position(t, q), t.alpha);    // Eqs. 13, 15
    Vec3d vs = matched_velocity(t, xs, Vec3d(P.x0[p]), Vec3d(P.v[p]), dt);  // Eq. 16
    vs = vs - (mt.buoyancy[P.material[p]] * dt) * grav;                     // Sec. 7.2.3: buoyancy
    hold_clamped(t, q, xs, vs);                                             // Fig. 9
    // Solids meet the walls in virtual_boundary (Eqs. 17-18); an immiscible
    // liquid meets them as fluid does, here.
    if (!mt.solid[P.material[p]]) {
      double k[3] = {xs.x, xs.y, xs.z};
      box.keep(k);
      xs = Vec3d(k[0], k[1], k[2]);
    }
    P.x[p] = xs.to_float();
    P.v[p] = vs.to_float();
    // APIC: a body moving rigidly carries its spin into p2g as the gradient
    // [omega]x of its velocity; other rules keep the gradient g2p read.
    if (affine && t.rule == VelocityRule::rigid_motion) {
      Vec3f c[3];
      spin_affine(t.omega.x, t.omega.y, t.omega.z, c);
      for (int a = 0; a < 3; ++a) P.c[a][p] = c[a];
    }
  });
  if (any_turning) keep_angular_momentum(sim, momentum);
}

}  // namespace floe
