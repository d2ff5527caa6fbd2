// The pressure projection (Sec. 3.1): the ghost-fluid free-surface solve, or
// with air one solve over the closed box (MultiFLIP), and the faces' update.
#include <array>
#include <stdexcept>

#include "solvers/cell_solver.hpp"
#include "solvers/pressure_solver.hpp"
#include "backend/for_each.hpp"
#include "stages/body_sums.hpp"
#include "stages/projection.hpp"
#include "stages/stages.hpp"
#include "kernels/contact_k.hpp"
#include "kernels/faces_k.hpp"
#include "kernels/pressure_k.hpp"

namespace floe {

void assemble_cells(const Exec& ex, MacGrid& g, const std::array<Array<double>, 3>* u,
                    const std::array<Array<double>, 3>& coef, double share_h, bool closed) {
  GridView v = g.view;
  // Without u (the density solve) the divergence is 0 and the target alone is the rhs.
  const double* u0 = u ? (*u)[0].data() : nullptr;
  const double* u1 = u ? (*u)[1].data() : nullptr;
  const double* u2 = u ? (*u)[2].data() : nullptr;
  const double* c0 = coef[0].data();
  const double* c1 = coef[1].data();
  const double* c2 = coef[2].data();
  const int* cell = g.cell.data();
  const double* frac = g.fraction.data();
  double* rhs = g.rhs.data();
  double* diag = g.weight[0].data();  // scratch until the next p2g
  // A cell a mesh cuts holds its open share of a cell's volume (1/2 + phi / h,
  // the plane's, as fill takes it), so its deviation from rest is that share
  // of a full cell's: unscaled, the small rows of a cut cell (its faces
  // weighed by their open share) drove a shift many times the deviation.
  const double* phi = g.collider.size() > 0 ? g.collider.data() : nullptr;
  // Faces a mesh cuts (with mesh obstacles): their open shares, and the
  // obstacles' velocity on them where any moves.
  bool cut = g.open[0].size() > 0, moving = g.wall_u[0].size() > 0;
  const double* o0 = cut ? g.open[0].data() : nullptr;
  const double* o1 = cut ? g.open[1].data() : nullptr;
  const double* o2 = cut ? g.open[2].data() : nullptr;
  const double* w0 = moving ? g.wall_u[0].data() : nullptr;
  const double* w1 = moving ? g.wall_u[1].data() : nullptr;
  const double* w2 = moving ? g.wall_u[2].data() : nullptr;
  FLOE_FOR(ex, v.count(), l, {
    int i, j, k;
    v.ijk(l, i, j, k);
    bool own = v.owned(i, j, k) && (closed ? cell[l] != kSolid : cell[l] == kLiquid);
    const double* uu[3] = {u0, u1, u2};
    const double* cc[3] = {c0, c1, c2};
    double target =
        own && !u0 && cell[l] == kLiquid ? density_target(v, cell, frac, l, share_h) : 0.0;
    if (phi) target *= cell_open_share(phi[l], v.h);
    // Only an unknown's faces are read: the far ghost layer's upper faces lie
    // past the arrays' end.
    double d = 0;
    if (own && closed)
      for (int a = 0; a < 3; ++a) d += cc[a][l] + cc[a][l + v.stride(a)];
    else if (own)
      d = pressure_diagonal(v, cell, frac, cc, l, u0 != nullptr);
    const double* oo[3] = {o0, o1, o2};
    const double* ww[3] = {w0, w1, w2};
    double div = !u0 || !own ? 0.0
                 : o0        ? cut_divergence(v, uu, oo, w0 ? ww : nullptr, l)
                             : cell_divergence(v, uu, l);
    rhs[l] = own ? target - div : 0.0;
    diag[l] = d;  // 0 where no unknown
  });
}

const std::array<Array<double>, 3>& cut_coef(const Exec& ex, MacGrid& g,
                                             const std::array<Array<double>, 3>& coef) {
  if (g.open[0].size() == 0) return coef;
  GridView v = g.view;
  for (int a = 0; a < 3; ++a) {
    const double* c = coef[a].data();
    const double* open = g.open[a].data();
    double* out = g.open_coef[a].data();
    FLOE_FOR(ex, v.count(), l, { out[l] = c[l] * open[l]; });
  }
  return g.open_coef;
}

void two_phase_faces(const Exec& ex, MacGrid& g, double air_coef,
                     std::array<Array<double>, 3>& um) {
  GridView v = g.view;
  const int* cell = g.cell.data();
  const int* solid = g.solid.data();
  const double* frac = g.fraction.data();
  for (int a = 0; a < 3; ++a) {
    const double* ul = g.u[a].data();
    const double* ua = g.ua[a].data();
    const double* coef = g.coef[a].data();
    double* mix = g.mix[a].data();
    double* out = um[a].data();
    FLOE_FOR(ex, v.count(), l, {
      mix[l] = 0, out[l] = 0;
      if (!has_low_cell(v, a, l) || solid[l] || solid[l - v.stride(a)]) return;
      double share = liquid_share(cell, frac, l - v.stride(a), l);
      mix[l] = two_phase_coef(share, coef[l], air_coef);
      out[l] = share >= 0.5 ? ul[l] : ua[l];
    });
  }
}

namespace {

/// 1 + a body's index in the cells that hold a solid body's particle (one of
/// them where two share a cell), 0 elsewhere (ghost cells from their owners):
/// where a wall lets a body part from it (hold_liquid) and APIC keeps the air
/// faces p2g gave a velocity (an immiscible liquid's body is a fluid here).
void mark_body_cells(Simulation& sim) {
  MacGrid& g = sim.grid;
  GridView v = g.view;
  g.body.zero();
  int* body = g.body.data();
  const ParticleView P = sim.particles.view();
  const MaterialTable mt = sim.materials;
  FLOE_FOR(sim.exec, sim.particles.size(), p, {
    if (P.body[p] < 0 || !mt.solid[P.material[p]]) return;
    Index l = owned_cell_of(v, P.x[p]);
    if (l >= 0) body[l] = 1 + P.body[p];
  });
  sim.halo.gather({g.body});
}

/// A wall holds the liquid to it (u . n = u_wall . n); a body, which the
/// projection sees as liquid, may leave it (u . n >= u_wall . n): p2g kept the
/// velocity of each wall face its particles moved away from, and here every
/// such face gets the wall's again unless a body's cell lies beside it and the
/// body's centre leaves the wall faster than two steps of gravity bring (a body
/// at rest against it stays held: with its particles' noise let go, one
/// resting in a corner crept 1.4 % of a cell in 2 s). Without it a rigid block
/// leaving a wall at 0.2 m/s kept 0.190 of it (the wall's face held while the
/// block's cell emptied); letting the liquid part from walls too made the
/// validation page worse (Torricelli 1.3 -> 9.6 % at 320 cells, the sloshing
/// wave growing; runs/bench/NOTES.md, 2026-12-23).
void hold_liquid(Simulation& sim, double dt) {
  MacGrid& g = sim.grid;
  const Exec& ex = sim.exec;
  GridView v = g.view;
  const int* solid = g.solid.data();
  const int* body = g.body.data();
  // Each body's centre velocity now: its particles' momentum over their mass
  // (after last step's contact kicks; the centre's move over the last step
  // still pointed into the wall a body had just bounced off, and held it back:
  // a full bounce came back at 0.85 of its speed).
  std::vector<double> sums = body_momentum_sums(sim), table(3 * sim.bodies.size(), 0.0);
  for (std::size_t b = 0; b < sim.bodies.size(); ++b) {
    const double* m = &sums[b * kMomentumSums];
    for (int a = 0; a < 3; ++a) table[3 * b + a] = m[0] > 0 ? m[1 + a] / m[0] : 0.0;
  }
  Array<double> centre(ex, 0);
  centre.from_host(table);
  const double* V = centre.data();
  double resting = resting_speed(sim.scene.gravity, dt);
  for (int a = 0; a < 3; ++a) {
    double* u = g.u[a].data();
    double* u_old = g.u_old[a].data();  // the FLIP base too: no change where the wall held
    const double* wall = g.wall_u[a].size() > 0 ? g.wall_u[a].data() : nullptr;
    FLOE_FOR(ex, v.count(), l, {
      if (!has_low_cell(v, a, l) || !boundary_face(v, solid, a, l)) return;
      Index fluid = solid[l] ? l - v.stride(a) : l;
      double w = wall ? wall[l] : 0.0;
      // The body's speed away from the wall: the fluid lies below a solid high cell.
      double away = 0.0;
      if (body[fluid]) {
        double along = V[3 * (body[fluid] - 1) + a] - w;
        away = solid[l] ? -along : along;
      }
      if (!(away > resting)) u[l] = u_old[l] = w;
    });
  }
}

/// u -= grad P on faces next to liquid; marks which faces now hold a value.
/// With `walls_kept` (bodies: hold_liquid has set every wall face) the wall
/// faces keep what they hold.
void subtract_gradient(const Exec& ex, MacGrid& g, bool keep_air_faces, bool walls_kept) {
  GridView v = g.view;
  const int* cell = g.cell.data();
  const int* body = g.body.size() > 0 ? g.body.data() : nullptr;
  const int* solid = g.solid.data();
  const double* frac = g.fraction.data();
  const double* P = g.pressure.data();
  for (int a = 0; a < 3; ++a) {
    double* u = g.u[a].data();
    const double* coef = g.coef[a].data();
    int* valid = g.valid[a].data();
    const double* wall = g.wall_u[a].size() > 0 ? g.wall_u[a].data() : nullptr;
    // A face a mesh closes between two open cells is a wall's: no pressure
    // acts across it (the operator weighs it 0), so it takes the obstacle's
    // velocity, not what gravity and an unbalanced gradient would give it.
    const double* shut = g.open[a].size() > 0 ? g.open[a].data() : nullptr;
    // APIC: a face between two air cells feels no pressure (both sides' are
    // 0), so where particles gave it a velocity (valid 1 from p2g) it keeps
    // that one and only the faces no particle reached are extrapolated.
    // Overwriting them from the projected faces took a turning body's spin
    // (10 % in 20 steps at 32 cells); FLIP keeps the overwrite, which its
    // tests and scenes were tuned with. Not beside a fluid's own cells: there
    // the particles above the surface are the liquid's, and a kept face let
    // them fall freely onto it (0.56 m/s within 2 s over a column at rest, its
    // pressure 1.7 % off rho g d).
    FLOE_FOR(ex, v.count(), l, {
      bool projected =
          projected_face(v, solid, cell, frac, P, coef[l], a, l, u[l], wall ? wall[l] : 0.0,
                         walls_kept);
      if (projected && shut && shut[l] == 0) u[l] = wall ? wall[l] : 0.0;
      valid[l] = projected || (keep_air_faces && valid[l] == 1 && has_low_cell(v, a, l) &&
                               !beside_fluid(v, cell, body, a, l))
                     ? 1
                     : 0;
    });
  }
}

/// Both fields take the projected velocity on the faces their phase touches
/// (so the normal velocity is shared at the surface, the tangential ones are
/// free: free slip between the phases); elsewhere they are extrapolated later.
void subtract_two_phase(const Exec& ex, MacGrid& g, const std::array<Array<double>, 3>& um) {
  GridView v = g.view;
  const int* cell = g.cell.data();
  const int* solid = g.solid.data();
  const double* P = g.pressure.data();
  for (int a = 0; a < 3; ++a) {
    double* ul = g.u[a].data();
    double* ua = g.ua[a].data();
    int* vl = g.valid[a].data();
    int* va = g.valid_a[a].data();
    const double* mix = g.mix[a].data();
    const double* sel = um[a].data();
    FLOE_FOR(ex, v.count(), l, {
      vl[l] = 0, va[l] = 0;
      if (!has_low_cell(v, a, l)) return;
      Index m = l - v.stride(a);
      if (boundary_face(v, solid, a, l)) {
        ul[l] = 0, ua[l] = 0, vl[l] = 1, va[l] = 1;
        return;
      }
      if (solid[l]) return;  // buried
      double u = sel[l] - mix[l] * (P[l] - P[m]);
      bool liquid = cell[l] == kLiquid || cell[m] == kLiquid;
      bool air = cell[l] == kAir || cell[m] == kAir;
      if (liquid) ul[l] = u, vl[l] = 1;
      if (air) ua[l] = u, va[l] = 1;
    });
  }
}

/// Solves for P with the scene's solver (the system: rhs, and the diagonal in
/// weight[0], from assemble_cells) and reports; throws if it did not converge.
void solve(Simulation& sim, const std::array<Array<double>, 3>& coef, bool closed) {
  MacGrid& g = sim.grid;
  SolveReport r =
      sim.pressure->solve({&g.cell, &g.weight[0], &coef, closed}, g.rhs, g.pressure, sim.halo);
  sim.report.pressure_iterations = r.iterations;
  sim.report.pressure_residual = r.residual;
  sim.report.pressure_converged = r.converged;
  if (!r.converged)
    throw SolveFailure("pressure solve did not converge at step " + std::to_string(sim.step + 1) +
                       " (" + r.reason + ", " + std::to_string(r.iterations) +
                       " iterations, residual " + std::to_string(r.residual) + ")");
}

}  // namespace

void project_pressure(Simulation& sim, double dt) {
  if (!(dt > 0)) throw std::logic_error("project_pressure: the time step must be positive");
  MacGrid& g = sim.grid;
  if (!g.has_air()) {
    if (g.body.size() > 0) {
      mark_body_cells(sim);
      hold_liquid(sim, dt);
    }
    const std::array<Array<double>, 3>& op = cut_coef(sim.exec, g, g.coef);
    assemble_cells(sim.exec, g, &g.u, op, 0.0, false);
    solve(sim, op, false);
    subtract_gradient(sim.exec, g, sim.particles.columns.affine, g.body.size() > 0);
    return;
  }
  const MaterialTable mt = sim.materials;
  double air_coef = mt.reference / mt.density[sim.scene.air];
  two_phase_faces(sim.exec, g, air_coef, g.seen);
  const std::array<Array<double>, 3>& op = cut_coef(sim.exec, g, g.mix);
  assemble_cells(sim.exec, g, &g.seen, op, 0.0, true);
  solve(sim, op, true);
  subtract_two_phase(sim.exec, g, g.seen);
}

}  // namespace floe
