// The point functions of kernels/multigrid_k.hpp (the V-cycle's rows, sweeps
// and aggregation) and kernels/sample_k.hpp (probes and the frames' cell
// fields), called in plain loops against hand-worked cases.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "kernels/multigrid_k.hpp"
#include "kernels/sample_k.hpp"

namespace {

/// The 7-point Poisson rows of an n^3 box of unknowns, one ghost layer around
/// it (no unknowns there): diagonal 6, every coefficient 1, colours 1 + parity.
struct PoissonLevel {
  floe::LevelView lv{};
  std::vector<int> unk;
  std::vector<double> diag, c[3];
  explicit PoissonLevel(int n) {
    lv = floe::LevelView{{n, n, n}, 1, floe::Index(n + 2), floe::Index(n + 2) * (n + 2)};
    floe::Index size = floe::Index(n + 2) * (n + 2) * (n + 2);
    unk.assign(size, 0);
    diag.assign(size, 0.0);
    for (auto& a : c) a.assign(size, 1.0);
    for (floe::Index c0 = 0; c0 < lv.cells(); ++c0) {
      int i, j, k;
      floe::Index l = lv.at(c0, i, j, k);
      unk[l] = 1 + ((i + j + k) & 1);
      diag[l] = 6.0;
    }
  }
  floe::LevelSystem sys() const {
    return floe::LevelSystem{lv, unk.data(), diag.data(), {c[0].data(), c[1].data(), c[2].data()}};
  }
};

}  // namespace

TEST(MultigridKernels, LevelViewIndexesAndCoordinatesAgree) {
  PoissonLevel L(3);
  for (floe::Index c = 0; c < L.lv.cells(); ++c) {
    int i, j, k, i2, j2, k2;
    floe::Index l = L.lv.at(c, i, j, k);
    EXPECT_EQ(l, L.lv.idx(i, j, k));
    L.lv.coords(l, i2, j2, k2);
    EXPECT_EQ(i, i2);
    EXPECT_EQ(j, j2);
    EXPECT_EQ(k, k2);
    // Only the middle cell of a 3^3 box reads no ghost cell.
    EXPECT_EQ(floe::on_box_face(L.lv, l), !(i == 1 && j == 1 && k == 1)) << c;
  }
}

TEST(MultigridKernels, ApplyRowIsTheLaplacianAndRelaxedSolvesItsRow) {
  PoissonLevel L(3);
  floe::LevelSystem s = L.sys();
  std::vector<double> x(L.unk.size(), 0.0), b(L.unk.size(), 0.0);
  // x = i + 2 j + 3 k is harmonic: in the middle cell (all six neighbours
  // unknowns) A x = 6 x - sum of neighbours = 0.
  for (floe::Index c = 0; c < L.lv.cells(); ++c) {
    int i, j, k;
    floe::Index l = L.lv.at(c, i, j, k);
    x[l] = i + 2.0 * j + 3.0 * k;
  }
  floe::Index mid = L.lv.idx(1, 1, 1), corner = L.lv.idx(0, 0, 0);
  EXPECT_DOUBLE_EQ(floe::apply_row(s, x.data(), mid), 0.0);
  // The corner's three neighbours inside are 1, 2 and 3; the ghosts count 0.
  EXPECT_DOUBLE_EQ(floe::apply_row(s, x.data(), corner), 6.0 * 0 - (1 + 2 + 3));
  // A Gauss-Seidel update leaves its row satisfied: (A x)[l] = b[l] after it.
  b[mid] = 4.5;
  x[mid] = floe::relaxed(s, x.data(), b.data(), mid);
  EXPECT_NEAR(floe::apply_row(s, x.data(), mid), b[mid], 1e-12);
  // A cell without a diagonal (no unknown) relaxes to 0.
  L.diag[mid] = 0;
  EXPECT_EQ(floe::relaxed(L.sys(), x.data(), b.data(), mid), 0.0);
}

TEST(SampleKernels, SampleCellIsExactForALinearFlow) {
  floe::GridView v{};
  for (int a = 0; a < 3; ++a)
    v.lo[a] = 0, v.hi[a] = 4, v.n[a] = 4, v.ex[a] = 4 + 2 * floe::kGhost + 1;
  v.h = 0.25;
  std::vector<double> p(v.count(), 0.0), f(v.count(), 0.0), u[3];
  // u_a = 2 + 3 x_a on the faces of axis a (face i of axis a at x_a = i h).
  for (int a = 0; a < 3; ++a) u[a].assign(v.count(), 0.0);
  for (int k = -1; k <= 4; ++k)
    for (int j = -1; j <= 4; ++j)
      for (int i = -1; i <= 4; ++i) {
        floe::Index l = v.idx(i, j, k);
        int c[3] = {i, j, k};
        for (int a = 0; a < 3; ++a) u[a][l] = 2 + 3 * c[a] * v.h;
        p[l] = 10.0 * i, f[l] = 0.5;
      }
  floe::SampleFields s{p.data(), {u[0].data(), u[1].data(), u[2].data()}, f.data(), nullptr, 3.0};
  double at[3] = {0.3, 0.5, 0.9}, out[floe::kSampleValues];
  floe::sample_cell(v, s, 2, 1, 3, at, out);
  EXPECT_DOUBLE_EQ(out[0], 10.0 * 2 * 3.0);  // P to Pa: the cell's, times to_pa
  EXPECT_NEAR(out[1], 2 + 3 * (2 + 0.3) * v.h, 1e-12);
  EXPECT_NEAR(out[2], 2 + 3 * (1 + 0.5) * v.h, 1e-12);
  EXPECT_NEAR(out[3], 2 + 3 * (3 + 0.9) * v.h, 1e-12);
  EXPECT_EQ(out[4], 0.5);
  EXPECT_EQ(out[5], 0.0);  // no heat: temperature 0
}

TEST(SampleKernels, CellOfKeepsThePointOnTheGrid) {
  floe::GridView v{};
  v.n[0] = 4, v.h = 0.25;
  double at = -1;
  EXPECT_EQ(floe::cell_of(v, 0, 0.6, at), 2);
  EXPECT_NEAR(at, 0.4, 1e-12);
  EXPECT_EQ(floe::cell_of(v, 0, -1.0, at), 0);  // before the grid: its first cell
  EXPECT_EQ(at, 0.0);
  EXPECT_EQ(floe::cell_of(v, 0, 2.0, at), 3);  // past it: its last, at its far side
  EXPECT_EQ(at, 1.0);
}
