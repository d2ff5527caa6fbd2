// What the V-cycle does to a level: the levels made, red-black Gauss-Seidel,
// the residual restricted and the correction prolonged, the coarse operator by
// aggregation, the gathered level's system.
#include "solvers/multigrid_levels.hpp"

#include <algorithm>
#include <cmath>

namespace floe::multigrid {

namespace {

/// One colour (`mark`) of red-black Gauss-Seidel over the listed cells.
void half_sweep(const Exec& ex, const LevelSystem& s, double* x, const double* b,
                const int* update, CellList cells, int mark) {
  FLOE_FOR(ex, cells.size(), i, {
    Index l = cells(i);
    if (update[l] == mark) x[l] = relaxed(s, x, b, l);
  });
}

}  // namespace

Level coarse_level(const Exec& ex, const int n[3]) {
  Level L;
  L.lv = LevelView{{n[0], n[1], n[2]}, 1, Index(n[0] + 2), Index(n[0] + 2) * (n[1] + 2)};
  Index size = Index(n[0] + 2) * (n[1] + 2) * (n[2] + 2);
  L.unk = Array<int>(ex, size);
  L.unk.zero();  // ghost cells stay outside
  for (Array<double>* a : {&L.diag, &L.c[0], &L.c[1], &L.c[2], &L.x_store, &L.b_store}) {
    *a = Array<double>(ex, size);
    a->zero();
  }
  L.x = L.x_store.data();
  L.b = L.b_store.data();
  L.sys = LevelSystem{
      L.lv, L.unk.data(), L.diag.data(), {L.c[0].data(), L.c[1].data(), L.c[2].data()}};
  L.relax = L.sys;
  L.update = L.sys.unk;
  return L;
}

void coarsen_down(const Exec& ex, std::vector<Level>& levels) {
  for (;;) {
    const LevelView& f = levels.back().lv;
    if (std::max({f.n[0], f.n[1], f.n[2]}) <= kCoarsestSide) break;
    int n[3] = {(f.n[0] + 1) / 2, (f.n[1] + 1) / 2, (f.n[2] + 1) / 2};
    levels.push_back(coarse_level(ex, n));
  }
}

std::array<std::vector<int>, 3> coarser(const std::array<std::vector<int>, 3>& counts) {
  std::array<std::vector<int>, 3> out = counts;
  for (auto& axis : out)
    for (int& c : axis) c = (c + 1) / 2;
  return out;
}

void smooth(const Exec& ex, Level& L, int first, int halves, bool from_zero) {
  LevelSystem s = L.relax;
  double* x = L.x;
  const double* b = L.b;
  const int* update = L.update;
  CellList cells = L.cells();
  int start = 0;
  if (L.refresh && !from_zero) {
    // The cells inside the box read no ghost: their first half-sweep goes
    // while the round travels.
    L.refresh.start();
    half_sweep(ex, s, x, b, update, L.inner_cells(), 1 + (first & 1));
    L.refresh.finish();
    half_sweep(ex, s, x, b, update, L.edge_cells(), 1 + (first & 1));
    start = 1;
  }
  if (cells.size() <= kOneLaunch) {
    stepped_for(
        ex, cells.size(), halves - start, FLOE_LAMBDA(int step, Index i) {
          Index l = cells(i);
          if (update[l] == 1 + ((first + start + step) & 1)) x[l] = relaxed(s, x, b, l);
        });
    return;
  }
  for (int it = start; it < halves; ++it)
    half_sweep(ex, s, x, b, update, cells, 1 + ((first + it) & 1));
}

void restrict_residual(const Exec& ex, Level& fine, Level& coarse) {
  LevelView f = fine.lv, cv = coarse.lv;
  LevelSystem s = fine.relax;
  const int* update = fine.update;
  const double* x = fine.x;
  const double* r = fine.b;
  double* b = coarse.b_store.data();
  CellList cells = coarse.cells();
  if (fine.refresh) fine.refresh();
  FLOE_FOR(ex, cells.size(), c, {
        Index L = cells(c);
        int I, J, K;
        cv.coords(L, I, J, K);
        double sum = 0;
        for (int d = 0; d < 8; ++d) {
          Index l = child(f, I, J, K, d & 1, (d >> 1) & 1, d >> 2);
          if (l >= 0 && update[l]) sum += r[l] - apply_row(s, x, l);
        }
        b[L] = sum;
      });
}

void prolong_add(const Exec& ex, const Level& coarse, Level& fine) {
  LevelView f = fine.lv, cv = coarse.lv;
  CellList cells = fine.cells();
  const double* xc = coarse.x;
  double* x = fine.x;
  FLOE_FOR(ex, cells.size(), c, {
        Index l = cells(c);
        int i, j, k;
        f.coords(l, i, j, k);
        x[l] += xc[cv.idx(i / 2, j / 2, k / 2)];
      });
}

void coarsen(const Exec& ex, const Level& fine, Level& coarse) {
  LevelSystem f = fine.relax;
  int parity = coarse.parity;
  LevelView cv = coarse.lv;
  int* unk = coarse.unk.data();
  double* diag = coarse.diag.data();
  double* c0 = coarse.c[0].data();
  double* c1 = coarse.c[1].data();
  double* c2 = coarse.c[2].data();
  FLOE_FOR(ex, cv.cells(), c, {
        int I, J, K;
        Index L = cv.at(c, I, J, K);
        double cc[3];
        coarse_row(f, I, J, K, kCoarseScale, parity, unk[L], diag[L], cc);
        c0[L] = cc[0], c1[L] = cc[1], c2[L] = cc[2];
      });
}

void gather_system(const Exec& ex, Gathered& g, const Level& mine, Level& whole,
                   const Decomposition& dec) {
  const int* unk = mine.unk.data();
  const double* diag = mine.diag.data();
  const double *c0 = mine.c[0].data(), *c1 = mine.c[1].data(), *c2 = mine.c[2].data();
  int* wu = whole.unk.data();
  double* wd = whole.diag.data();
  double *w0 = whole.c[0].data(), *w1 = whole.c[1].data(), *w2 = whole.c[2].data();
  allgather_level<5>(
      ex, g, mine, whole, dec,
      FLOE_LAMBDA(Index l, double* o) {
        o[0] = unk[l] ? 1.0 : 0.0, o[1] = diag[l], o[2] = c0[l], o[3] = c1[l], o[4] = c2[l];
      },
      FLOE_LAMBDA(Index l, int ijk, const double* v) {
        wu[l] = v[0] != 0 ? 1 + (ijk & 1) : 0;
        wd[l] = v[1], w0[l] = v[2], w1[l] = v[3], w2[l] = v[4];
      });
}

}  // namespace floe::multigrid
