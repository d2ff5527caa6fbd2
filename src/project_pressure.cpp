#include <array>
#include <stdexcept>

#include "floe/cell_solver.hpp"
#include "floe/stages.hpp"
#include "kernels/faces_k.hpp"
#include "kernels/pressure_k.hpp"

namespace floe {

namespace {

/// rhs = -h div u and the diagonal of every liquid cell (both stored on the grid).
void assemble_cells(const Exec& ex, MacGrid& g, double expand) {
  GridView v = g.view;
  const double* u0 = g.u[0].data();
  const double* u1 = g.u[1].data();
  const double* u2 = g.u[2].data();
  const double* c0 = g.coef[0].data();
  const double* c1 = g.coef[1].data();
  const double* c2 = g.coef[2].data();
  const int* cell = g.cell.data();
  const double* frac = g.fraction.data();
  double* rhs = g.rhs.data();
  double* diag = g.weight[0].data();  // scratch until the next p2g
  parallel_for(
      ex, v.count(), FLOE_LAMBDA(Index l) {
        int i, j, k;
        v.ijk(l, i, j, k);
        bool own = v.owned(i, j, k) && cell[l] == kLiquid;
        const double* uu[3] = {u0, u1, u2};
        const double* cc[3] = {c0, c1, c2};
        // Over-full cells (fraction > 1, particles bunched by FLIP drift) are given
        // a small outflow so the liquid keeps its volume.
        double target = frac[l] > 1.0 ? expand * (frac[l] - 1.0) : 0.0;
        rhs[l] = own ? target - cell_divergence(v, uu, l) : 0.0;
        diag[l] = own ? pressure_diagonal(v, cell, frac, cc, l) : 0.0;
      });
}

/// u -= grad P on faces next to liquid; marks which faces now hold a value.
void subtract_gradient(const Exec& ex, MacGrid& g) {
  GridView v = g.view;
  const int* cell = g.cell.data();
  const int* solid = g.solid.data();
  const double* frac = g.fraction.data();
  const double* P = g.pressure.data();
  for (int a = 0; a < 3; ++a) {
    double* u = g.u[a].data();
    const double* coef = g.coef[a].data();
    int* valid = g.valid[a].data();
    parallel_for(
        ex, v.count(), FLOE_LAMBDA(Index l) {
          if (!has_low_cell(v, a, l)) {
            valid[l] = 0;
            return;
          }
          Index m = l - v.stride(a);
          if (boundary_face(v, solid, a, l)) {
            u[l] = 0, valid[l] = 1;
          } else if (fluid_face(v, cell, a, l)) {
            double p1 = cell[l] == kLiquid ? P[l] : side_pressure(cell, frac, P, l, m);
            double p0 = cell[m] == kLiquid ? P[m] : side_pressure(cell, frac, P, m, l);
            u[l] -= coef[l] * (p1 - p0);
            valid[l] = 1;
          } else {
            valid[l] = 0;
          }
        });
  }
}

}  // namespace

void project_pressure(Simulation& sim, double dt) {
  if (!(dt > 0)) throw std::logic_error("project_pressure: the time step must be positive");
  MacGrid& g = sim.grid;
  // The outflow that would undo the excess fraction over `volume_correction` steps' worth.
  double expand = sim.scene.flip.volume_correction * g.view.h / dt;
  assemble_cells(sim.exec, g, expand);
  // PETSc works on the host: the cell kinds, diagonal and rhs go over, P comes back.
  std::vector<int> cell = g.cell.to_host();
  std::vector<double> diag = g.weight[0].to_host();
  std::array<std::vector<double>, 3> coef = {g.coef[0].to_host(), g.coef[1].to_host(),
                                             g.coef[2].to_host()};
  std::vector<double> rhs = g.rhs.to_host();
  std::vector<double> P = g.pressure.to_host();
  SolveReport r = sim.pressure->solve(g.view, cell, diag, coef, rhs, P);
  sim.report.pressure_iterations = r.iterations;
  sim.report.pressure_residual = r.residual;
  sim.report.pressure_converged = r.converged;
  if (!r.converged)
    throw SolveFailure("pressure solve did not converge at step " + std::to_string(sim.step + 1) +
                       " (" + r.reason + ", " + std::to_string(r.iterations) +
                       " iterations, residual " + std::to_string(r.residual) + ")");
  g.pressure.from_host(P);
  sim.halo.gather(g.pressure);
  subtract_gradient(sim.exec, g);
}

}  // namespace floe
