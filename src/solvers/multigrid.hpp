// The pressure solver that stays where the grid is (device memory on cuda):
// conjugate gradients preconditioned by one geometric multigrid V-cycle
// (McAdams, Sifakis & Teran 2010), matrix-free on the rank's box. CG spans the
// ranks through the grid's halo and one allreduce an iteration (Chronopoulos &
// Gear's recurrences: every dot product of an iteration summed at once). The V-cycle
// spans the ranks too: each level on the ranks' boxes is smoothed box by box
// with its ghost layer held (block Jacobi between the boxes, red-black
// Gauss-Seidel inside), the layer exchanged twice a cycle, and the first coarse
// level small enough is gathered onto every rank, which runs the rest of the
// cycle on the whole domain alike. CG takes up to a fifth more iterations
// across ranks than on one, in about a third of the rounds that sweeping across the
// boxes took (runs/bench/NOTES.md, 2026-12-24).
#pragma once
#include <memory>
#include <vector>

#include <mpi.h>

#include "backend/array.hpp"
#include "solvers/pressure_solver.hpp"

namespace floe {

class MultigridSolver : public PressureSolver {
 public:
  MultigridSolver(const Exec& ex, const GridView& v, const SolverSettings& s,
                  const Decomposition& dec);
  ~MultigridSolver() override;
  MultigridSolver(const MultigridSolver&) = delete;
  MultigridSolver& operator=(const MultigridSolver&) = delete;

  /// \brief Solves A P = rhs to ||rhs - A P|| <= rtol ||rhs|| from the P given;
  /// P's ghost cells come back filled through the halo.
  SolveReport solve(const CellSystem& sys, const Array<double>& rhs, Array<double>& P,
                    Halo& halo) override;

  struct Impl;  // the levels and vectors (src/solvers/multigrid_levels.hpp)

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace floe
