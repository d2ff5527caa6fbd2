// The pressure's turn of the velocity along the move (flip.predict_pressure):
// a second-order split of advection and projection. The projection applies
// the pressure where the particles arrive, so a velocity that should turn
// along a curved path (Du/Dt = -grad p / rho) is projected instead: a liquid
// turning at w loses (w dt)^2 / 2 of its spin a step. The pressure's push is
// a gradient, which the next projection supplies wherever it is taken; what
// it misses is the push's change along the move, G(x - v dt / 2) - G(x) with
// G the last step's push (the middle of the move RK2 just made, to second
// order): for a rigid turn, (w dt)^2 / 2 of v, the loss. Only that
// difference is added, so a liquid at rest gets nothing (the push itself,
// sampled at one point, put the noise of its jumps at the surface and the
// walls into every step, which FLIP kept: a column at rest reached 2.5 m/s
// within a second).
#include <math.h>

#include "backend/for_each.hpp"
#include "stages/stages.hpp"
#include "kernels/obstacles_k.hpp"
#include "kernels/pressure_k.hpp"
#include "kernels/transfer_k.hpp"
#include "state/make_grid.hpp"

namespace floe {

void predict_pressure(Simulation& sim, double dt) {
  MacGrid& g = sim.grid;
  GridView v = g.view;
  const double* P = g.pressure.data();
  const int* solid = g.solid.data();
  // The push on every face once, into u_old (free until p2g keeps its faces
  // there; g.valid likewise until p2g marks it anew): the particles read 48
  // faces each. Where a face holds none (past the surface, on the walls) it
  // grows from its neighbours' as far as the velocity does (kGhost layers,
  // the extrapolation's rule and round), so that a particle at the surface,
  // where a turning liquid keeps most of its spin, is predicted too: with the
  // push one face past the surface only, 30 % of a turning ball's particles,
  // holding 40-50 % of its spin, read a face without one and were left to the
  // projection alone (a turning column, free surface and all, pure FLIP, 12
  // steps at CFL 2: 0.990 of its spin kept with the push one face past the
  // surface, 0.996 with the layers; NOTES.md, 2026-12-24). A face still
  // without one is NaN.
  for (int a = 0; a < 3; ++a) {
    const double* shut = g.open[a].size() > 0 ? g.open[a].data() : nullptr;
    double* push = g.u_old[a].data();
    int* held = g.valid[a].data();
    FLOE_FOR(sim.exec, v.count(), l, {
      double f = 0;
      bool ok = carried_push(v, solid, shut, P, a, l, f);
      push[l] = ok ? f : NAN;  // the layers read held faces only, so NaN stays where none grows
      held[l] = ok ? 1 : 0;
    });
  }
  extrapolate_faces(sim, g.u_old, g.valid, kGhost);
  ConstFaceFields G{{g.u_old[0].data(), g.u_old[1].data(), g.u_old[2].data()}};
  const ParticleView Q = sim.particles.view();
  const MaterialTable mt = sim.materials;
  const Move move = sim.scene.flip.move;
  DomainBox box = domain_box(sim.scene, sim.grid);
  FLOE_FOR(sim.exec, sim.particles.size(), p, {
    int m = Q.material[p];
    // Free liquid only: a body's particles move as shape matching says, and
    // the air of a two-phase run has its own pressure (not predicted).
    if (Q.body[p] >= 0 || mt.air[m] != 0) return;
    double x[3] = {Q.x[p].x, Q.x[p].y, Q.x[p].z}, vp[3] = {Q.v[p].x, Q.v[p].y, Q.v[p].z};
    // A particle that moved straight (flip.move; where it is now tells) took
    // the projection's push where it was, as symplectic Euler does: it keeps
    // x x v and has no turn to be given back (given one, a turning ball
    // gained 2.5 % of its spin in a turn at 64 cells).
    if (moves_straight(move, v, solid, box.col, x)) return;
    Stencil mid[3], end[3];
    face_stencils(v, x[0] - 0.5 * dt * vp[0], x[1] - 0.5 * dt * vp[1], x[2] - 0.5 * dt * vp[2], mid);
    face_stencils(v, x[0], x[1], x[2], end);
    double c = mt.reference / mt.density[m];
    for (int a = 0; a < 3; ++a) {
      // Only where every face both samples read has a push (held or grown;
      // a NaN makes the difference NaN): where the push ends (P 0 past the
      // surface), a jump sampled along the move fed FLIP's noise back into
      // itself (a column at rest reached 0.5 m/s in 2.3 s); there the
      // projection alone acts.
      double turn = interpolate(v, mid[a], G.c[a]) - interpolate(v, end[a], G.c[a]);
      if (turn == turn) vp[a] += c * turn;
    }
    Q.v[p] = Vec3f{float(vp[0]), float(vp[1]), float(vp[2])};
  });
}

}  // namespace floe
