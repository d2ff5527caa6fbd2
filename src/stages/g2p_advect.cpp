// Grid to particles and the particles' move, in one pass over the particles:
// the velocity the move starts from (RK2's first stage) is the grid velocity
// g2p has just read at the same point, so it is not sampled twice, and each
// particle is read and written once.
#include "backend/for_each.hpp"
#include "stages/stages.hpp"
#include "kernels/obstacles_k.hpp"
#include "kernels/transfer_k.hpp"
#include "state/make_grid.hpp"

namespace floe {

void g2p_advect(Simulation& sim, double dt) {
  MacGrid& g = sim.grid;
  GridView v = g.view;
  ConstFaceFields u{{g.u[0].data(), g.u[1].data(), g.u[2].data()}};
  ConstFaceFields u0{{g.u_old[0].data(), g.u_old[1].data(), g.u_old[2].data()}};
  // Air particles (MultiFLIP) read their own field.
  ConstFaceFields ua{{g.ua[0].data(), g.ua[1].data(), g.ua[2].data()}};
  ConstFaceFields ua0{{g.ua_old[0].data(), g.ua_old[1].data(), g.ua_old[2].data()}};
  const ParticleView P = sim.particles.view();
  const MaterialTable mt = sim.materials;
  DomainBox box = domain_box(sim.scene, sim.grid);
  double a = sim.scene.flip.ratio;
  const bool apic = sim.particles.columns.affine;
  double g0 = sim.scene.gravity[0], g1 = sim.scene.gravity[1], g2 = sim.scene.gravity[2];
  // APIC: where the density projection moved the free particles this step,
  // each one's shift is in its velocity (project_density).
  const bool shifted = apic && sim.report.density_shifted;
  const int* solid = g.solid.data();
  const Move move = sim.scene.flip.move;
  FLOE_FOR(sim.exec, sim.particles.size(), p, {
    bool air = mt.air[P.material[p]] != 0;
    ConstFaceFields f = air ? ua : u;
    double q[3] = {P.x[p].x, P.x[p].y, P.x[p].z}, un[3], uo[3];
    double vp[3] = {P.v[p].x, P.v[p].y, P.v[p].z}, grav[3] = {g0, g1, g2};
    // Sec. 7.2.5: free particles of an immiscible liquid feel its buoyancy
    // force too (body members get it from the constraint, shape_match).
    double lift = P.body[p] < 0 ? mt.buoyancy[P.material[p]] * dt : 0.0;
    float out[3];
    if (apic) {
      // APIC: the grid's velocity and its gradient (no FLIP increment).
      double grad[3][3];
      sample_velocity_affine(v, f, q[0], q[1], q[2], un, grad);
      // The density projection moved a shifted particle by d from where p2g
      // splatted it: it takes the velocity of the place as far behind that
      // as d took it on, u - 2 C d read where it landed (FLIP's is v - G d:
      // shift_particles says why). (x + d) x u(x - d) is x x u(x) to first
      // order in a rigid turn, so a liquid drawn together spins faster as it
      // should. A turning ball lost 4.5 % of L in a turn at 64 cells read
      // where it landed, 2.6 % read where it was (u - C d), 1.4 % so
      // (runs/bench/NOTES.md, 2026-12-25).
      if (shifted && P.body[p] < 0)
        for (int c = 0; c < 3; ++c)
          un[c] -= 2 * (grad[c][0] * vp[0] + grad[c][1] * vp[1] + grad[c][2] * vp[2]);
      for (int c = 0; c < 3; ++c) {
        out[c] = float(un[c] - lift * grav[c]);
        P.c[c][p] = Vec3f{float(grad[c][0]), float(grad[c][1]), float(grad[c][2])};
      }
    } else {
      sample_velocity_pair(v, f, air ? ua0 : u0, q[0], q[1], q[2], un, uo);
      for (int c = 0; c < 3; ++c) out[c] = float(flip_pic(vp[c], un[c], uo[c], a) - lift * grav[c]);
    }
    P.v[p] = Vec3f{out[0], out[1], out[2]};
    if (P.x0) P.x0[p] = P.x[p];  // start of the step: the shape-matching velocity (Eq. 16) needs it
    double k2[3], mid[3];
    if (P.body[p] >= 0) {
      // Eq. 12: a solid particle predicts x0 + u_p dt with its own velocity,
      // so shape matching (Eqs. 15-16) moves the body without changing its
      // momentum: the goals are centred on its centre of mass.
      for (int c = 0; c < 3; ++c) k2[c] = out[c];
    } else if (moves_straight(move, v, solid, box.col, q)) {
      // The free liquid away from the walls (flip.move auto): x + dt u with
      // the new velocity, after the pressure's push (symplectic Euler; Jiang
      // et al. 2015), which leaves x x u as it was, as the push (central) and
      // APIC's transfers leave the angular momentum. RK2's midpoint bent each
      // path by (w dt)^2 / 2 that nothing turned the velocity by: 12.9 / 12.4 %
      // of a turning ball's L in a turn at 64 cells (APIC / FLIP). APIC moves
      // by its own velocity; FLIP by the grid's here, without its noise (by
      // its own, the default scene's filled volume strayed 1.12 % from its
      // first value against 0.95 %). Within about a cell of a wall, a box or
      // a mesh the liquid moves by RK2: the wall's push turns the flow there
      // (the liquid's angular momentum is not its own to keep) and RK2 follows
      // the curved path along it; moved straight there too, the liquid
      // crossed a gap a mesh narrows 3.6 % too fast at 16 cells with APIC
      // (4.5 % with FLIP by its own velocity), against 0.0 %
      // (runs/bench/NOTES.md, 2026-12-25).
      for (int c = 0; c < 3; ++c) k2[c] = apic ? out[c] : un[c];
    } else {  // RK2 through the grid velocity; its first stage is un
      for (int c = 0; c < 3; ++c) mid[c] = q[c] + 0.5 * dt * un[c];
      sample_velocity(v, f, mid[0], mid[1], mid[2], k2);
    }
    for (int c = 0; c < 3; ++c) q[c] += dt * k2[c];
    box.keep(q, P.body[p] < 0);  // the free liquid may pass an open face: drain takes it out
    P.x[p] = Vec3f{float(q[0]), float(q[1]), float(q[2])};
  });
}

}  // namespace floe
