// Point functions of the multigrid-preconditioned CG pressure solver
// (McAdams, Sifakis & Teran 2010). Every level holds the same 7-point system
// as the finest: a mask of unknown cells, their diagonal, and the coefficient
// of each cell's low face on each axis (the off-diagonal is -coef between two
// unknowns). Coarse levels are the Galerkin product P^T A P of 2x2x2
// aggregation (P copies a coarse value to its unknown children), which keeps
// that shape, so one set of kernels serves every level.
#pragma once
#include "backend/exec.hpp"

namespace floe {

/// \brief The cells of one level on this rank and their storage: n cells per
/// axis, `off` ghost layers before the first, row strides s1 (j) and s2 (k).
struct LevelView {
  int n[3];
  int off;
  Index s1, s2;

  FLOE_HD Index idx(int i, int j, int k) const {
    return Index(k + off) * s2 + Index(j + off) * s1 + (i + off);
  }
  FLOE_HD Index cells() const { return Index(n[0]) * n[1] * n[2]; }
  /// Storage index of the c-th cell in i-fastest order.
  FLOE_HD Index at(Index c, int& i, int& j, int& k) const {
    unsigned u = unsigned(c), x = unsigned(n[0]), row = u / x;  // 32-bit: the grid's limit
    i = int(u - row * x);
    j = int(row % unsigned(n[1]));
    k = int(row / unsigned(n[1]));
    return idx(i, j, k);
  }
  /// Local cell coordinates of storage index l.
  FLOE_HD void coords(Index l, int& i, int& j, int& k) const {
    unsigned u = unsigned(l), x = unsigned(s1), y = unsigned(s2 / s1), row = u / x;
    i = int(u - row * x) - off;
    j = int(row % y) - off;
    k = int(row / y) - off;
  }
  FLOE_HD Index stride(int a) const { return a == 0 ? 1 : (a == 1 ? s1 : s2); }
};

/// \brief One level's system as kernels read it. `unk` is 0 off the unknowns
/// and 1 + the red-black colour (i + j + k) mod 2 on them.
struct LevelSystem {
  LevelView lv;
  const int* unk;
  const double* diag;
  const double* c[3];
};

/// \brief The storage indices of a level's updated cells, in storage order: the
/// loops that touch only unknowns run over these, not over the whole box (the
/// liquid often fills a fraction of it).
struct CellList {
  const int* at;
  Index n;
  FLOE_HD Index operator()(Index i) const { return at[i]; }
  FLOE_HD Index size() const { return n; }
};

/// \brief Whether storage index l is in the outer layer of the level's box
/// (where a 7-point stencil reads a ghost cell).
FLOE_HD inline bool on_box_face(const LevelView& lv, Index l) {
  int i, j, k;
  lv.coords(l, i, j, k);
  return i == 0 || j == 0 || k == 0 || i == lv.n[0] - 1 || j == lv.n[1] - 1 || k == lv.n[2] - 1;
}

/// \brief Sum over the unknown neighbours m of cell l of coef(l, m) x[m].
FLOE_HD inline double neighbour_sum(const LevelSystem& s, const double* x, Index l) {
  double sum = 0;
  for (int a = 0; a < 3; ++a) {
    Index st = s.lv.stride(a);
    if (s.unk[l - st]) sum += s.c[a][l] * x[l - st];
    if (s.unk[l + st]) sum += s.c[a][l + st] * x[l + st];
  }
  return sum;
}

/// \brief (A x)[l] for an unknown cell l.
FLOE_HD inline double apply_row(const LevelSystem& s, const double* x, Index l) {
  return s.diag[l] * x[l] - neighbour_sum(s, x, l);
}

/// \brief Gauss-Seidel update of unknown cell l: its row solved for x[l].
FLOE_HD inline double relaxed(const LevelSystem& s, const double* x, const double* b, Index l) {
  double d = s.diag[l];
  return d > 0 ? (b[l] + neighbour_sum(s, x, l)) / d : 0.0;
}

/// \brief Storage index of child (di, dj, dk) of coarse cell (I, J, K) on the
/// fine level, or -1 where the fine box ends (odd extents).
FLOE_HD inline Index child(const LevelView& fine, int I, int J, int K, int di, int dj, int dk) {
  int i = 2 * I + di, j = 2 * J + dj, k = 2 * K + dk;
  if (i >= fine.n[0] || j >= fine.n[1] || k >= fine.n[2]) return -1;
  return fine.idx(i, j, k);
}

/// \brief The Galerkin row of coarse cell (I, J, K): diagonal and low-face
/// coefficients, scaled by `scale`. P^T A P sums the children's diagonals less
/// twice each face between two of them, and couples two coarse cells by the
/// sum of the fine faces between their children (a neighbour rank's too, where
/// f reads its unknowns). `parity`: of the box's global origin, so the colours
/// alternate across ranks.
FLOE_HD inline void coarse_row(const LevelSystem& f, int I, int J, int K, double scale, int parity,
                               int& unk, double& diag, double c[3]) {
  unk = 0, diag = 0, c[0] = c[1] = c[2] = 0;
  for (int dk = 0; dk < 2; ++dk)
    for (int dj = 0; dj < 2; ++dj)
      for (int di = 0; di < 2; ++di) {
        Index l = child(f.lv, I, J, K, di, dj, dk);
        if (l < 0 || !f.unk[l]) continue;
        unk = 1 + ((I + J + K + parity) & 1);
        diag += f.diag[l];
        const int d[3] = {di, dj, dk};
        for (int a = 0; a < 3; ++a) {
          Index m = l - f.lv.stride(a);
          if (!f.unk[m]) continue;
          if (d[a] == 1)
            diag -= 2 * f.c[a][l];  // a face inside the coarse cell
          else
            c[a] += f.c[a][l];  // a face of the coarse cell's low side
        }
      }
  diag *= scale;
  for (int a = 0; a < 3; ++a) c[a] *= scale;
}

}  // namespace floe
