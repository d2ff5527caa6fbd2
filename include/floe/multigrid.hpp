// The pressure solver that stays where the grid is (device memory on cuda):
// conjugate gradients preconditioned by one geometric multigrid V-cycle
// (McAdams, Sifakis & Teran 2010), matrix-free on the rank's box. CG spans the
// ranks through the grid's halo and an allreduce per dot product. The finest
// level's Gauss-Seidel sweeps span the ranks too (a halo exchange before each
// half-sweep); the coarse levels work on each rank's box alone (a Schwarz
// coarse correction: what it leaves across ranks is CG's to remove).
#pragma once
#include <memory>
#include <vector>

#include <mpi.h>

#include "floe/array.hpp"
#include "floe/cell_solver.hpp"
#include "floe/grid.hpp"
#include "floe/scene.hpp"

namespace floe {

class Halo;

/// \brief One 7-point system on the cells of a rank's grid, in the arrays the
/// grid holds: the cell kinds (ghost cells included, from the neighbours), the
/// diagonal of the unknowns, and the coefficient of each cell's low face. The
/// unknowns are the liquid cells, or every open cell when `closed`.
struct CellSystem {
  const Array<int>* cell;
  const Array<double>* diag;
  const std::array<Array<double>, 3>* coef;
  bool closed;  // no fixed value anywhere: P is defined up to a constant
};

class MultigridSolver {
 public:
  MultigridSolver(const Exec& ex, const GridView& v, const SolverSettings& s, MPI_Comm comm);
  ~MultigridSolver();
  MultigridSolver(const MultigridSolver&) = delete;
  MultigridSolver& operator=(const MultigridSolver&) = delete;

  /// \brief Solves A P = rhs to ||rhs - A P|| <= rtol ||rhs|| from the P given;
  /// P's ghost cells come back filled through the halo.
  SolveReport solve(const CellSystem& sys, const Array<double>& rhs, Array<double>& P, Halo& halo);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace floe
