// The pressure solve the projection calls (Sec. 3.1), whichever solver the
// scene names: floe's own mgpcg (src/solvers/multigrid.cpp, where the grid is)
// or PETSc's KSP (src/solvers/petsc_pressure.cpp over cell_solver.hpp, on the
// host). One interface, chosen once in make_pressure_solver.
#pragma once
#include <array>
#include <memory>
#include <string>

#include "backend/array.hpp"
#include "solvers/cell_solver.hpp"
#include "model/grid.hpp"
#include "model/scene.hpp"

namespace floe {

class Halo;
struct Decomposition;

/// \brief One 7-point system on the cells of a rank's grid, in the arrays the
/// grid holds: the cell kinds (ghost cells included, from the neighbours), the
/// diagonal of the unknowns, and the coefficient of each cell's low face. The
/// unknowns are the liquid cells, or every open cell when `closed`.
struct CellSystem {
  const Array<int>* cell;
  const Array<double>* diag;
  const std::array<Array<double>, 3>* coef;
  bool closed;  // no fixed value anywhere: P is defined up to a constant
  double rtol = 0;  // > 0: this solve's tolerance in place of the scene's
  // P's ghost cells come back filled in the layer beside the box alone
  // (Halo::gather_near: what a sample at a particle in an owned cell reads),
  // as floats, not in all kGhost layers (fill_solution_ghosts).
  bool near_ghosts = false;
  // P is 0 on entry, ghost cells included: the first residual is rhs, with no
  // product (nor its halo round) to take.
  bool zero_start = false;
};

class PressureSolver {
 public:
  virtual ~PressureSolver() = default;
  /// \brief Solves A P = rhs to ||rhs - A P|| <= rtol ||rhs|| (sys.rtol, or the
  /// settings') from the P given;
  /// P's ghost cells come back filled through the halo (sys.near_ghosts: one layer).
  virtual SolveReport solve(const CellSystem& sys, const Array<double>& rhs, Array<double>& P,
                            Halo& halo) = 0;
  /// \brief Drops what the solver reuses between steps (a preconditioner): the
  /// next solve sets it up afresh, as after a restart.
  virtual void reset() {}
};

/// \brief P's ghost cells as the stages read them, in one round: the layer
/// beside the box as floats (sys.near_ghosts: the density shift's potential,
/// which moves particles by a hundredth of a cell a step, and a float's
/// rounding of it by 1e-9 cells), or all kGhost layers as doubles (the
/// pressure: its ghosts set the faces beside the box, where a float's rounding
/// of rho g depth is a push a liquid at rest feels, 2.3e-4 m/s in
/// TwoPhase.StackOfTwoDensitiesStaysAtRest on 2 ranks).
void fill_solution_ghosts(const CellSystem& sys, Array<double>& P, Halo& halo);

/// \brief The scene's pressure solver (`pressure.solver`) on this rank's box.
std::unique_ptr<PressureSolver> make_pressure_solver(const Exec& ex, const GridView& v,
                                                     const SolverSettings& s,
                                                     const Decomposition& dec);

}  // namespace floe
