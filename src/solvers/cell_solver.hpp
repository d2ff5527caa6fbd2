// A symmetric 7-point system on the cells (the pressure Poisson problem, the
// implicit heat step) on PETSc: a DMDA with the decomposition's ownership
// ranges, a preallocated AIJ matrix refilled every step, KSPCG with a multigrid
// or Jacobi preconditioner. Options carry the prefix given (pressure_ / heat_),
// so `-pressure_ksp_rtol 1e-8` or `-heat_pc_type gamg` work as PETSc users expect.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "decomposition/decomposition.hpp"
#include "model/grid.hpp"
#include "model/scene.hpp"

namespace floe {

struct SolveReport {
  int iterations = 0;
  double residual = 0;  // ||b - A x|| / ||b||
  bool converged = false;
  std::string reason;
};

class CellSolver {
 public:
  CellSolver(const Decomposition& dec, const SolverSettings& s, const std::string& prefix);
  ~CellSolver();
  CellSolver(const CellSolver&) = delete;
  CellSolver& operator=(const CellSolver&) = delete;

  /// \brief Solves A P = rhs on the unknown cells. All arrays span the rank's grid
  /// extent (host copies); `cell` marks the unknowns (kLiquid), `diag` their
  /// diagonal; unknown neighbours couple with -coef of the face between them.
  /// P gets the owned values. `closed`: no cell holds a fixed value (the
  /// two-phase box), so P is defined up to a constant over the unknowns; that
  /// null space is given to PETSc and removed from the rhs. `rtol` > 0: this
  /// solve's tolerance in place of the settings'.
  SolveReport solve(const GridView& v, const std::vector<int>& cell,
                    const std::vector<double>& diag, const std::array<std::vector<double>, 3>& coef,
                    const std::vector<double>& rhs, std::vector<double>& P, bool closed = false,
                    double rtol = 0);
  /// \brief Drops the reused preconditioner: the next solve sets it up afresh.
  void reset();
  /// \brief The preconditioner's name as PETSc reports it.
  std::string preconditioner() const;

 private:
  struct Impl;
  Impl* impl_;
};

}  // namespace floe
