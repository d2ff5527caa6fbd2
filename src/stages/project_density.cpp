// The density projection (flip.density_projection, Kugelstadt et al. 2021):
// the pressure's operator, a right-hand side from each liquid cell's
// deviation from rest density, and the particles moved down the gradient of
// what it solves for.
#include <algorithm>
#include <array>
#include <string>

#include "backend/for_each.hpp"
#include "solvers/pressure_solver.hpp"
#include "stages/projection.hpp"
#include "stages/stages.hpp"
#include "kernels/faces_k.hpp"
#include "kernels/transfer_k.hpp"
#include "state/make_grid.hpp"

namespace floe {

namespace {

/// The particles' shift from the density solve's potential Q on every face:
/// d = -coef (Q_1 - Q_0), Q 0 at the air cells' centres (theta 1: a surface
/// cell's excess leaves by its faces' coefficients, not scaled up by the ghost
/// fluid's 1/theta where the interface nears its centre; the two forms measured
/// alike on the splash and the floating block, runs/bench/NOTES.md 2026-12-22)
/// or across both phases (closed); 0 on walls, on faces a mesh shuts and where
/// no unknown is beside the face.
void shift_faces(const Exec& ex, MacGrid& g, const std::array<Array<double>, 3>& coef,
                 bool closed) {
  GridView v = g.view;
  const int* cell = g.cell.data();
  const int* solid = g.solid.data();
  const double* Q = g.potential.data();
  for (int a = 0; a < 3; ++a) {
    double* d = g.weight[a].data();  // the shift, for shift_particles
    const double* c = coef[a].data();
    const double* open = g.open[a].size() > 0 ? g.open[a].data() : nullptr;  // 0: a mesh shuts it
    FLOE_FOR(ex, v.count(), l, {
      double s = 0;
      if (has_low_cell(v, a, l) && !solid[l] && !solid[l - v.stride(a)] && !(open && open[l] == 0)) {
        Index m = l - v.stride(a);
        bool hi = closed || cell[l] == kLiquid, lo = closed || cell[m] == kLiquid;
        if (hi || lo) s = -c[l] * ((hi ? Q[l] : 0.0) - (lo ? Q[m] : 0.0));
      }
      d[l] = s;
    });
  }
}

/// Moves the particles outside bodies by the shift on the faces (in weight);
/// bodies keep the positions shape matching gives them. In a step (`in_step`)
/// under APIC (p2g has taken the velocities and g2p overwrites them) each
/// moved particle's shift is left in its velocity for g2p; under FLIP each
/// moved particle's velocity becomes v - G d, G the gradient of p2g's field
/// where it was: the velocity of the place as far behind it as the shift d
/// took it on. (x + d) x (v - G d) is x x v to first
/// order in a rigid turn (G d = w x d, and d x (w x x) = x x (w x d) about w),
/// and in any linear flow whose shift is a uniform squeeze (d = -k x), so a
/// liquid drawn together spins faster as it should. Keeping v (x x v changing
/// by d x v), a ball turning once a second lost 1.9 % more of its spin in the
/// turn at 64 cells (runs/bench/NOTES.md, 2026-12-25).
void shift_particles(Simulation& sim, bool in_step) {
  const bool shift_in_v = in_step && sim.particles.columns.affine;
  const bool turn_v = in_step && !sim.particles.columns.affine;
  MacGrid& g = sim.grid;
  GridView v = g.view;
  ConstFaceFields d{{g.weight[0].data(), g.weight[1].data(), g.weight[2].data()}};
  ConstFaceFields u{{g.u[0].data(), g.u[1].data(), g.u[2].data()}};
  ConstFaceFields ua{{g.ua[0].data(), g.ua[1].data(), g.ua[2].data()}};
  const ParticleView P = sim.particles.view();
  const MaterialTable mt = sim.materials;
  DomainBox box = domain_box(sim.scene, sim.grid);
  FLOE_FOR(sim.exec, sim.particles.size(), p, {
    if (P.body[p] >= 0) return;
    double q[3] = {P.x[p].x, P.x[p].y, P.x[p].z}, moved[3];
    sample_velocity(v, d, q[0], q[1], q[2], moved);
    double un[3], grad[3][3];
    if (turn_v)  // the air of a two-phase run reads its own field
      sample_velocity_affine(v, mt.air[P.material[p]] ? ua : u, q[0], q[1], q[2], un, grad);
    for (int c = 0; c < 3; ++c) q[c] += moved[c];
    box.keep(q, true);
    Vec3f x{float(q[0]), float(q[1]), float(q[2])};
    double s[3] = {x.x - P.x[p].x, x.y - P.x[p].y, x.z - P.x[p].z};
    if (shift_in_v) P.v[p] = Vec3f{float(s[0]), float(s[1]), float(s[2])};
    if (turn_v) {
      double w[3], vp[3] = {P.v[p].x, P.v[p].y, P.v[p].z};
      for (int c = 0; c < 3; ++c)
        w[c] = vp[c] - (grad[c][0] * s[0] + grad[c][1] * s[1] + grad[c][2] * s[2]);
      P.v[p] = Vec3f{float(w[0]), float(w[1]), float(w[2])};
    }
    P.x[p] = x;
  });
}

}  // namespace

void project_density(Simulation& sim, double) {
  // To 1e-3 of the target's norm: 3.8 iterations a step on the default scene
  // (6.7 at the pressure's 1e-6), its filled volume the same to 0.01 % as at
  // 1e-2 and 1e-6; at 1e-2 the runs on 1 and 2 ranks part by 2.9e-3 cells in
  // 20 steps (DamBreak.OneAndTwoRanksAgreeAfter20Steps allows 1e-3). A scene
  // that asks more of the pressure (pressure.rtol below 1e-6) asks as much
  // more of this solve.
  project_density_by(sim, sim.scene.flip.density_projection,
                     std::min(1e-3, 1e3 * sim.scene.pressure.rtol), true);
}

void project_density_by(Simulation& sim, double share, double rtol, bool in_step) {
  MacGrid& g = sim.grid;
  sim.report.density_shifted = false;
  // The implicit density projection (Kugelstadt et al. 2021): with the
  // projection's own operator A (its faces' coefficients, its free surface),
  // A Q = s h (f - 1) in the liquid's cells off their rest fraction 1 (FLIP
  // bunches its particles: some cells over-full, others holed; the surface's
  // cells are left to be partly empty, density_target), and the particles
  // move by d = -coef grad Q, whose outflow s h (f - 1) per cell (in cell
  // widths, as the divergence) carries the share s of each cell's deviation
  // across its faces. It moves positions; a velocity only turns with its
  // particle's shift (shift_particles), so a liquid at rest (G = 0) gains no
  // speed and the divergence stays the projection's. It runs on the level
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
  bool closed = g.has_air() || (air_all == 0 && !sim.scene.any_open());  // open: p 0 past the face
  if (g.has_air()) {  // the two-phase faces' coefficients (project_pressure makes its own)
    const MaterialTable mt = sim.materials;
    two_phase_faces(sim.exec, g, mt.reference / mt.density[sim.scene.air], g.seen);
  }
  const std::array<Array<double>, 3>& coef = g.has_air() ? g.mix : g.coef;
  const std::array<Array<double>, 3>& op = cut_coef(sim.exec, g, coef);  // the projection's A
  assemble_cells(sim.exec, g, nullptr, op, s, closed);
  if (!closed && may_seal(sim.scene)) balance_sealed_regions(sim);
  g.potential.zero();  // from 0 every step: nothing carries over to a restart
  // The shift is sampled at the particles, all in owned cells (migrated at
  // the step's start): Q's ghosts beside the box are all it reads.
  CellSystem sys{&g.cell, &g.weight[0], &op, closed, rtol};
  sys.near_ghosts = true;
  sys.zero_start = true;
  SolveReport r = sim.pressure->solve(sys, g.rhs, g.potential, sim.halo);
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
  shift_particles(sim, in_step);
  sim.report.density_shifted = in_step && sim.particles.columns.affine;  // g2p reads the shifts
  build_level_set(sim, 0.0);
}

}  // namespace floe
