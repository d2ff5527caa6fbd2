#include <array>
#include <stdexcept>

#include "solvers/cell_solver.hpp"
#include "solvers/pressure_solver.hpp"
#include "backend/for_each.hpp"
#include "stages/stages.hpp"
#include "kernels/contact_k.hpp"
#include "kernels/faces_k.hpp"
#include "kernels/pressure_k.hpp"
#include "kernels/transfer_k.hpp"
#include "state/make_grid.hpp"

namespace floe {

namespace {

/// rhs = target - h div u and the diagonal of every unknown cell (both stored
/// on the grid), from face velocities u and coefficients coef; the target is 0
/// (Sec. 3.1), or without u the density projection's (`share_h`: its share
/// times h, density_target). Free surface: the
/// liquid cells are the unknowns, ghost fluid at the surface. Closed
/// (two-phase): every open cell is, its diagonal the sum of its faces'
/// coefficients (0 at walls).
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
  FLOE_FOR(ex, v.count(), l, {
    int i, j, k;
    v.ijk(l, i, j, k);
    bool own = v.owned(i, j, k) && (closed ? cell[l] != kSolid : cell[l] == kLiquid);
    const double* uu[3] = {u0, u1, u2};
    const double* cc[3] = {c0, c1, c2};
    double target =
        own && !u0 && cell[l] == kLiquid ? density_target(v, cell, frac, l, share_h) : 0.0;
    // Only an unknown's faces are read: the far ghost layer's upper faces lie
    // past the arrays' end.
    double d = 0;
    if (own && closed)
      for (int a = 0; a < 3; ++a) d += cc[a][l] + cc[a][l + v.stride(a)];
    else if (own)
      d = pressure_diagonal(v, cell, frac, cc, l, u0 != nullptr);
    rhs[l] = own ? target - (u0 ? cell_divergence(v, uu, l) : 0.0) : 0.0;
    diag[l] = d;  // 0 where no unknown
  });
}

/// 1 in the cells that hold a solid body's particle, 0 elsewhere (ghost cells
/// from their owners): where APIC keeps the air faces p2g gave a velocity (an
/// immiscible liquid's body is a fluid here).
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
    if (l >= 0) body[l] = 1;
  });
  sim.halo.gather({g.body});
}

/// u -= grad P on faces next to liquid; marks which faces now hold a value.
void subtract_gradient(const Exec& ex, MacGrid& g, bool keep_air_faces) {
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
      bool projected = projected_face(v, solid, cell, frac, P, coef[l], a, l, u[l]);
      valid[l] = projected || (keep_air_faces && valid[l] == 1 && has_low_cell(v, a, l) &&
                               !beside_fluid(v, cell, body, a, l))
                     ? 1
                     : 0;
    });
  }
}

/// Two-phase faces: the combined coefficient into g.mix, and the velocity the
/// solve sees, that of the phase the face lies in (liquid where the liquid
/// share of its span is at least 1/2), into um.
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
/// weight[0], from assemble_cells); throws, naming `what`, if it did not converge.
SolveReport solve(Simulation& sim, const std::array<Array<double>, 3>& coef, bool closed,
                  Array<double>& P, const char* what) {
  MacGrid& g = sim.grid;
  SolveReport r = sim.pressure->solve({&g.cell, &g.weight[0], &coef, closed}, g.rhs, P, sim.halo);
  if (!r.converged)
    throw SolveFailure(std::string(what) + " solve did not converge at step " +
                       std::to_string(sim.step + 1) + " (" + r.reason + ", " +
                       std::to_string(r.iterations) + " iterations, residual " +
                       std::to_string(r.residual) + ")");
  return r;
}

void report_pressure(Simulation& sim, const SolveReport& r) {
  sim.report.pressure_iterations = r.iterations;
  sim.report.pressure_residual = r.residual;
  sim.report.pressure_converged = r.converged;
}

/// The particles' shift from the density solve's potential Q on every face:
/// d = -coef (Q_1 - Q_0), Q 0 at the air cells' centres (theta 1: a surface
/// cell's excess leaves by its faces' coefficients, not scaled up by the ghost
/// fluid's 1/theta where the interface nears its centre; the two forms measured
/// alike on the splash and the floating block, runs/bench/NOTES.md 2026-12-22)
/// or across both phases (closed); 0 on walls and where no unknown is beside
/// the face.
void shift_faces(const Exec& ex, MacGrid& g, const std::array<Array<double>, 3>& coef,
                 bool closed) {
  GridView v = g.view;
  const int* cell = g.cell.data();
  const int* solid = g.solid.data();
  const double* Q = g.potential.data();
  for (int a = 0; a < 3; ++a) {
    double* d = g.weight[a].data();  // the shift, for shift_particles
    const double* c = coef[a].data();
    FLOE_FOR(ex, v.count(), l, {
      double s = 0;
      if (has_low_cell(v, a, l) && !solid[l] && !solid[l - v.stride(a)]) {
        Index m = l - v.stride(a);
        bool hi = closed || cell[l] == kLiquid, lo = closed || cell[m] == kLiquid;
        if (hi || lo) s = -c[l] * ((hi ? Q[l] : 0.0) - (lo ? Q[m] : 0.0));
      }
      d[l] = s;
    });
  }
}

/// Moves the particles outside bodies by the shift on the faces (in weight);
/// bodies keep the positions shape matching gives them.
void shift_particles(Simulation& sim) {
  GridView v = sim.grid.view;
  ConstFaceFields d{{sim.grid.weight[0].data(), sim.grid.weight[1].data(),
                     sim.grid.weight[2].data()}};
  const ParticleView P = sim.particles.view();
  DomainBox box = domain_box(sim.scene);
  FLOE_FOR(sim.exec, sim.particles.size(), p, {
    if (P.body[p] >= 0) return;
    double q[3] = {P.x[p].x, P.x[p].y, P.x[p].z}, moved[3];
    sample_velocity(v, d, q[0], q[1], q[2], moved);
    for (int c = 0; c < 3; ++c) q[c] += moved[c];
    box.keep(q);
    P.x[p] = Vec3f{float(q[0]), float(q[1]), float(q[2])};
  });
}

}  // namespace

void project_pressure(Simulation& sim, double dt) {
  if (!(dt > 0)) throw std::logic_error("project_pressure: the time step must be positive");
  MacGrid& g = sim.grid;
  if (!g.has_air()) {
    assemble_cells(sim.exec, g, &g.u, g.coef, 0.0, false);
    report_pressure(sim, solve(sim, g.coef, false, g.pressure, "pressure"));
    if (g.body.size() > 0) mark_body_cells(sim);
    subtract_gradient(sim.exec, g, sim.particles.columns.affine);
    return;
  }
  const MaterialTable mt = sim.materials;
  double air_coef = mt.reference / mt.density[sim.scene.air];
  two_phase_faces(sim.exec, g, air_coef, g.seen);
  assemble_cells(sim.exec, g, &g.seen, g.mix, 0.0, true);
  report_pressure(sim, solve(sim, g.mix, true, g.pressure, "pressure"));
  subtract_two_phase(sim.exec, g, g.seen);
}

void project_density(Simulation& sim, double) {
  // To 1e-3 of the target's norm: 3.8 iterations a step on the default scene
  // (6.7 at the pressure's 1e-6), its filled volume the same to 0.01 % as at
  // 1e-2 and 1e-6; at 1e-2 the runs on 1 and 2 ranks part by 2.9e-3 cells in
  // 20 steps (DamBreak.OneAndTwoRanksAgreeAfter20Steps allows 1e-3).
  project_density_by(sim, sim.scene.flip.density_projection, 1e-3);
}

void project_density_by(Simulation& sim, double share, double rtol) {
  MacGrid& g = sim.grid;
  // The implicit density projection (Kugelstadt et al. 2021): with the
  // projection's own operator A (its faces' coefficients, its free surface),
  // A Q = s h (f - 1) in the liquid's cells off their rest fraction 1 (FLIP
  // bunches its particles: some cells over-full, others holed; the surface's
  // cells are left to be partly empty, density_target), and the particles
  // move by d = -coef grad Q, whose outflow s h (f - 1) per cell (in cell
  // widths, as the divergence) carries the share s of each cell's deviation
  // across its faces. It moves positions, not velocities: the flow gains no
  // energy and its divergence stays the projection's. It runs on the level
  // set of the step's start, before the pressure solve, and rebuilds it: the
  // solve sees the corrected liquid (after the pressure solve, with the shift
  // added to g2p's move, the default scene's filled volume strayed 1.27 % from
  // its first value over 4 s; here 0.91 %).
  double s = share * g.view.h;
  // A liquid that fills the box has no surface to give its excess to: its
  // system is the closed one, solved up to a constant (A's rows sum to 0).
  GridView v = g.view;
  const int* cell = g.cell.data();
  double air = FLOE_SUM(sim.exec, v.count(), l, {
    int i, j, k;
    v.ijk(l, i, j, k);
    return v.owned(i, j, k) && cell[l] == kAir ? 1.0 : 0.0;
  });
  double air_all = 0;
  sim.dec.allreduce(&air, &air_all, 1, MPI_SUM);
  bool closed = g.has_air() || air_all == 0;
  if (g.has_air()) {  // the two-phase faces' coefficients (project_pressure makes its own)
    const MaterialTable mt = sim.materials;
    two_phase_faces(sim.exec, g, mt.reference / mt.density[sim.scene.air], g.seen);
  }
  const std::array<Array<double>, 3>& coef = g.has_air() ? g.mix : g.coef;
  assemble_cells(sim.exec, g, nullptr, coef, s, closed);
  g.potential.zero();  // from 0 every step: nothing carries over to a restart
  SolveReport r = sim.pressure->solve({&g.cell, &g.weight[0], &coef, closed, rtol}, g.rhs,
                                      g.potential, sim.halo);
  sim.report.density_iterations = r.iterations;
  // Unlike the pressure's, this solve is a correction the step can do
  // without: where it fails the particles stay where they are.
  if (!r.converged) {
    if (sim.report.density_failures++ == 0)
      sim.report.notes.push_back("the density projection's solve did not converge at step " +
                                 std::to_string(sim.step + 1) + " (" + r.reason + ", residual " +
                                 std::to_string(r.residual) +
                                 "): the particles were not shifted (said once a run)");
    return;
  }
  shift_faces(sim.exec, g, coef, closed);
  shift_particles(sim);
  build_level_set(sim, 0.0);
}

}  // namespace floe
