#include "solvers/cell_solver.hpp"

#include <petscdmda.h>
#include <petscksp.h>

#include <cmath>
#include <stdexcept>

namespace floe {

namespace {
void check(PetscErrorCode e, const char* what) {
  if (e)
    throw std::runtime_error(std::string("PETSc: ") + what + " failed (error " +
                             std::to_string(int(e)) + ")");
}
}  // namespace

struct CellSolver::Impl {
  DM da = nullptr;
  Mat A = nullptr;
  Vec b = nullptr, x = nullptr;
  KSP ksp = nullptr;
  MPI_Comm comm;
  SolverSettings settings;
  std::string prefix;
  int fresh_iterations = -1;  // iterations of the first solve after the last setup

  void make_ksp();
  void set_null_space(const GridView& v, const std::vector<int>& cell, bool closed);
};

void CellSolver::Impl::set_null_space(const GridView& v, const std::vector<int>& cell,
                                      bool closed) {
  if (!closed) {
    check(MatSetNullSpace(A, nullptr), "MatSetNullSpace");
    return;
  }
  // The constant over the unknowns (the identity rows of other cells are not in it).
  Vec n;
  check(VecDuplicate(b, &n), "VecDuplicate");
  PetscScalar*** a;
  check(DMDAVecGetArray(da, n, &a), "DMDAVecGetArray");
  for (int k = v.lo[2]; k < v.hi[2]; ++k)
    for (int j = v.lo[1]; j < v.hi[1]; ++j)
      for (int i = v.lo[0]; i < v.hi[0]; ++i) a[k][j][i] = cell[v.idx(i, j, k)] == kLiquid;
  check(DMDAVecRestoreArray(da, n, &a), "DMDAVecRestoreArray");
  check(VecNormalize(n, nullptr), "VecNormalize");
  MatNullSpace ns;
  check(MatNullSpaceCreate(comm, PETSC_FALSE, 1, &n, &ns), "MatNullSpaceCreate");
  check(MatSetNullSpace(A, ns), "MatSetNullSpace");
  check(MatNullSpaceRemove(ns, b), "MatNullSpaceRemove");  // a consistent right-hand side
  MatNullSpaceDestroy(&ns);
  VecDestroy(&n);
}

namespace {
/// Sets a PETSc option under the prefix unless the user gave it.
void default_option(const std::string& prefix, const char* name, const char* value) {
  PetscBool has = PETSC_FALSE;
  PetscOptionsHasName(nullptr, prefix.c_str(), name, &has);
  if (!has) PetscOptionsSetValue(nullptr, ("-" + prefix + (name + 1)).c_str(), value);
}
}  // namespace

void CellSolver::Impl::make_ksp() {
  if (ksp) KSPDestroy(&ksp);
  check(KSPCreate(comm, &ksp), "KSPCreate");
  check(KSPSetOptionsPrefix(ksp, prefix.c_str()), "KSPSetOptionsPrefix");
  check(KSPSetType(ksp, KSPCG), "KSPSetType");
  check(KSPSetNormType(ksp, KSP_NORM_UNPRECONDITIONED), "KSPSetNormType");
  check(KSPSetTolerances(ksp, settings.rtol, 1e-30, 1e10, settings.max_iterations),
        "KSPSetTolerances");
  check(KSPSetInitialGuessNonzero(ksp, PETSC_TRUE), "KSPSetInitialGuessNonzero");
  PC pc;
  check(KSPGetPC(ksp, &pc), "KSPGetPC");
  if (settings.solver == "gamg") {
    check(PCSetType(pc, PCGAMG), "PCSetType(gamg)");
    // Measured on the dam break: smoothed aggregation with a reused hierarchy
    // turns indefinite as the liquid moves; plain aggregation stays SPD, and
    // reusing its interpolation avoids most of the setup cost.
    default_option(prefix, "-pc_gamg_agg_nsmooths", "0");
    default_option(prefix, "-pc_gamg_reuse_interpolation", "true");
  } else if (settings.solver == "hypre") {
    check(PCSetType(pc, PCHYPRE), "PCSetType(hypre)");
    check(PCHYPRESetType(pc, "boomeramg"), "PCHYPRESetType");
  } else {
    check(PCSetType(pc, PCJACOBI), "PCSetType(jacobi)");
  }
  check(KSPSetFromOptions(ksp), "KSPSetFromOptions");
  fresh_iterations = -1;
}

CellSolver::CellSolver(const Decomposition& dec, const SolverSettings& s, const std::string& prefix)
    : impl_(new Impl) {
  std::vector<PetscInt> l[3];
  for (int a = 0; a < 3; ++a) l[a].assign(dec.counts[a].begin(), dec.counts[a].end());
  check(DMDACreate3d(dec.comm, DM_BOUNDARY_NONE, DM_BOUNDARY_NONE, DM_BOUNDARY_NONE,
                     DMDA_STENCIL_STAR, dec.cells[0], dec.cells[1], dec.cells[2], dec.dims[0],
                     dec.dims[1], dec.dims[2], 1, 1, l[0].data(), l[1].data(), l[2].data(),
                     &impl_->da),
        "DMDACreate3d");
  check(DMSetUp(impl_->da), "DMSetUp");
  PetscInt xs, ys, zs, xm, ym, zm;
  DMDAGetCorners(impl_->da, &xs, &ys, &zs, &xm, &ym, &zm);
  if (xs != dec.lo[0] || ys != dec.lo[1] || zs != dec.lo[2] || xs + xm != dec.hi[0] ||
      ys + ym != dec.hi[1] || zs + zm != dec.hi[2])
    throw std::logic_error("PETSc DMDA ownership differs from the decomposition");
  check(DMCreateMatrix(impl_->da, &impl_->A), "DMCreateMatrix");
  check(MatSetOption(impl_->A, MAT_SPD, PETSC_TRUE), "MatSetOption");
  check(DMCreateGlobalVector(impl_->da, &impl_->b), "DMCreateGlobalVector");
  check(VecDuplicate(impl_->b, &impl_->x), "VecDuplicate");
  check(VecSet(impl_->x, 0.0), "VecSet");

  impl_->comm = dec.comm;
  impl_->settings = s;
  impl_->prefix = prefix;
  impl_->make_ksp();
}

CellSolver::~CellSolver() {
  KSPDestroy(&impl_->ksp);
  VecDestroy(&impl_->x);
  VecDestroy(&impl_->b);
  MatDestroy(&impl_->A);
  DMDestroy(&impl_->da);
  delete impl_;
}

void CellSolver::reset() {
  impl_->make_ksp();
}

std::string CellSolver::preconditioner() const {
  PC pc;
  KSPGetPC(impl_->ksp, &pc);
  PCType t;
  PCGetType(pc, &t);
  return t ? t : "none";
}

SolveReport CellSolver::solve(const GridView& v, const std::vector<int>& cell,
                              const std::vector<double>& diag,
                              const std::array<std::vector<double>, 3>& coef,
                              const std::vector<double>& rhs, std::vector<double>& P, bool closed,
                              double rtol) {
  Mat A = impl_->A;
  check(MatZeroEntries(A), "MatZeroEntries");
  PetscScalar*** b;
  PetscScalar*** x;
  check(DMDAVecGetArray(impl_->da, impl_->b, &b), "DMDAVecGetArray");
  check(DMDAVecGetArray(impl_->da, impl_->x, &x), "DMDAVecGetArray");
  for (int k = v.lo[2]; k < v.hi[2]; ++k)
    for (int j = v.lo[1]; j < v.hi[1]; ++j)
      for (int i = v.lo[0]; i < v.hi[0]; ++i) {
        Index l = v.idx(i, j, k);
        MatStencil row{k, j, i, 0}, cols[7];
        PetscScalar vals[7];
        int n = 0;
        cols[n] = row;
        if (cell[l] != kLiquid) {
          // Not an unknown: an identity row keeps the matrix SPD and its pattern fixed.
          vals[n++] = 1.0;
          b[k][j][i] = 0.0;
          x[k][j][i] = 0.0;
        } else {
          vals[n++] = diag[l];
          const int off[6][3] = {{-1, 0, 0}, {1, 0, 0},  {0, -1, 0},
                                 {0, 1, 0},  {0, 0, -1}, {0, 0, 1}};
          for (int f = 0; f < 6; ++f) {
            const int* o = off[f];
            Index m = v.idx(i + o[0], j + o[1], k + o[2]);
            if (cell[m] != kLiquid) continue;
            int a = f / 2;
            cols[n] = MatStencil{k + o[2], j + o[1], i + o[0], 0};
            vals[n++] = -coef[a][f % 2 == 0 ? l : m];  // the face between l and m
          }
          b[k][j][i] = rhs[l];
          x[k][j][i] = P[l];
        }
        check(MatSetValuesStencil(A, 1, &row, n, cols, vals, INSERT_VALUES), "MatSetValuesStencil");
      }
  check(DMDAVecRestoreArray(impl_->da, impl_->b, &b), "DMDAVecRestoreArray");
  check(DMDAVecRestoreArray(impl_->da, impl_->x, &x), "DMDAVecRestoreArray");
  check(MatAssemblyBegin(A, MAT_FINAL_ASSEMBLY), "MatAssemblyBegin");
  check(MatAssemblyEnd(A, MAT_FINAL_ASSEMBLY), "MatAssemblyEnd");
  impl_->set_null_space(v, cell, closed);

  SolveReport r;
  PetscReal bnorm;
  VecNorm(impl_->b, NORM_2, &bnorm);
  if (bnorm == 0) {
    VecSet(impl_->x, 0.0);
    r.converged = true;
    r.reason = "zero right-hand side";
  } else {
    check(KSPSetOperators(impl_->ksp, A, A), "KSPSetOperators");
    const SolverSettings& s = impl_->settings;
    if (rtol > 0) check(KSPSetTolerances(impl_->ksp, rtol, 1e-30, 1e10, s.max_iterations), "rtol");
    check(KSPSolve(impl_->ksp, impl_->b, impl_->x), "KSPSolve");
    if (rtol > 0) check(KSPSetTolerances(impl_->ksp, s.rtol, 1e-30, 1e10, s.max_iterations), "rtol");
    PetscInt its;
    KSPGetIterationNumber(impl_->ksp, &its);
    KSPConvergedReason why;
    KSPGetConvergedReason(impl_->ksp, &why);
    r.iterations = int(its);
    r.converged = why > 0;
    r.reason = KSPConvergedReasons[why];
    // A reused hierarchy ages as the liquid moves: set it up afresh once it
    // needs twice the iterations it did when new (or it failed).
    if (impl_->fresh_iterations < 0) impl_->fresh_iterations = r.iterations;
    if (!r.converged || r.iterations > 2 * impl_->fresh_iterations + 4) {
      impl_->make_ksp();
      if (!r.converged) {
        check(KSPSetOperators(impl_->ksp, A, A), "KSPSetOperators");
        check(KSPSolve(impl_->ksp, impl_->b, impl_->x), "KSPSolve");
        KSPGetIterationNumber(impl_->ksp, &its);
        KSPGetConvergedReason(impl_->ksp, &why);
        r.iterations += int(its);
        r.converged = why > 0;
        r.reason = KSPConvergedReasons[why];
      }
    }
    // The true relative residual, independent of the test KSP used.
    Vec res;
    VecDuplicate(impl_->b, &res);
    MatMult(A, impl_->x, res);
    VecAYPX(res, -1.0, impl_->b);
    PetscReal rn;
    VecNorm(res, NORM_2, &rn);
    VecDestroy(&res);
    r.residual = rn / bnorm;
  }
  const PetscScalar*** xr;
  check(DMDAVecGetArrayRead(impl_->da, impl_->x, &xr), "DMDAVecGetArrayRead");
  for (int k = v.lo[2]; k < v.hi[2]; ++k)
    for (int j = v.lo[1]; j < v.hi[1]; ++j)
      for (int i = v.lo[0]; i < v.hi[0]; ++i) P[v.idx(i, j, k)] = xr[k][j][i];
  check(DMDAVecRestoreArrayRead(impl_->da, impl_->x, &xr), "DMDAVecRestoreArrayRead");
  return r;
}

}  // namespace floe
