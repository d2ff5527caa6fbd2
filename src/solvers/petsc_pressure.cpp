// The pressure solve on PETSc (pressure.solver gamg, hypre, jacobi, ...): the
// system goes to the host for CellSolver, P comes back and its ghost cells are
// exchanged. make_pressure_solver chooses between this and mgpcg.
#include <vector>

#include "decomposition/halo.hpp"
#include "solvers/multigrid.hpp"
#include "solvers/pressure_solver.hpp"

namespace floe {

namespace {

class PetscPressureSolver : public PressureSolver {
 public:
  PetscPressureSolver(const GridView& v, const SolverSettings& s, const Decomposition& dec)
      : view_(v), solver_(dec, s, "pressure_") {}

  SolveReport solve(const CellSystem& sys, const Array<double>& rhs, Array<double>& P,
                    Halo& halo) override {
    std::vector<int> cell = sys.cell->to_host();
    // In the closed two-phase box every open cell is an unknown.
    if (sys.closed)
      for (int& c : cell) c = c == kSolid ? kSolid : kLiquid;
    std::vector<double> diag = sys.diag->to_host();
    const std::array<Array<double>, 3>& coef = *sys.coef;
    std::array<std::vector<double>, 3> c = {coef[0].to_host(), coef[1].to_host(),
                                            coef[2].to_host()};
    std::vector<double> b = rhs.to_host(), p = P.to_host();
    SolveReport r = solver_.solve(view_, cell, diag, c, b, p, sys.closed, sys.rtol);
    P.from_host(p);
    fill_solution_ghosts(sys, P, halo);
    return r;
  }

  void reset() override { solver_.reset(); }

 private:
  GridView view_;
  CellSolver solver_;
};

}  // namespace

void fill_solution_ghosts(const CellSystem& sys, Array<double>& P, Halo& halo) {
  if (sys.near_ghosts)
    halo.gather_near({HaloField::single(P)});
  else
    halo.gather({HaloField::at_centres(P)});
}

std::unique_ptr<PressureSolver> make_pressure_solver(const Exec& ex, const GridView& v,
                                                     const SolverSettings& s,
                                                     const Decomposition& dec) {
  if (s.solver == "mgpcg") return std::make_unique<MultigridSolver>(ex, v, s, dec);
  return std::make_unique<PetscPressureSolver>(v, s, dec);
}

}  // namespace floe
