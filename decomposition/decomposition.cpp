#include "decomposition/decomposition.hpp"

#include "floe/scene.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace floe {

int Decomposition::rank_at(const Int3& c) const {
  for (int a = 0; a < 3; ++a)
    if (c[a] < 0 || c[a] >= dims[a]) return MPI_PROC_NULL;
  return c[0] + dims[0] * (c[1] + dims[1] * c[2]);
}

int Decomposition::neighbour(int dx, int dy, int dz) const {
  return rank_at({coords[0] + dx, coords[1] + dy, coords[2] + dz});
}

int Decomposition::owner_coord(int axis, int cell) const {
  int start = 0;
  for (int r = 0; r < dims[axis]; ++r) {
    start += counts[axis][r];
    if (cell < start) return r;
  }
  return dims[axis] - 1;
}

namespace {

bool fits(const Int3& cells, const Int3& dims, int min_cells) {
  for (int a = 0; a < 3; ++a)
    if (dims[a] > 1 && cells[a] / dims[a] < min_cells) return false;
  return true;
}

std::string grid_text(const Int3& d) {
  return std::to_string(d[0]) + " x " + std::to_string(d[1]) + " x " + std::to_string(d[2]);
}

/// The largest rank count up to `ranks` that some rank grid fits.
int most_ranks_that_fit(const Int3& cells, int ranks, int min_cells) {
  int most = 1;
  for (int n = 1; n <= ranks; ++n)
    for (int px = 1; px <= n; ++px)
      for (int py = 1; px * py <= n; ++py)
        if (n % (px * py) == 0 && fits(cells, {px, py, n / (px * py)}, min_cells)) most = n;
  return most;
}

}  // namespace

Int3 rank_grid(const Int3& cells, int ranks, const Int3& want, int min_cells) {
  if (want[0] * want[1] * want[2] != 0) {
    if (want[0] * want[1] * want[2] != ranks)
      throw std::invalid_argument("asks for " + std::to_string(want[0] * want[1] * want[2]) +
                                  " ranks, the run has " + std::to_string(ranks));
    for (int a = 0; a < 3; ++a)
      if (want[a] > 1 && cells[a] / want[a] < min_cells)
        throw std::invalid_argument(
            "axis " + std::string(1, char('x' + a)) + " has " + std::to_string(cells[a]) +
            " cells: split " + std::to_string(want[a]) + " ways it gives a rank fewer than " +
            std::to_string(min_cells) + " (it needs at least " +
            std::to_string(want[a] * min_cells) + " cells, or at most " +
            std::to_string(std::max(1, cells[a] / min_cells)) + " ranks on that axis)");
    return want;
  }
  // Every grid of `ranks` that fits; the one whose cut planes cross the fewest
  // cell faces (the least halo), ties to the one that cuts the longest axes.
  Int3 best{0, 0, 0};
  double best_cut = 1e300;
  for (int px = ranks; px >= 1; --px)
    for (int py = ranks / px; py >= 1; --py) {
      if (ranks % (px * py) != 0) continue;
      Int3 d{px, py, ranks / (px * py)};
      if (!fits(cells, d, min_cells)) continue;
      double cut = 0;
      for (int a = 0; a < 3; ++a)
        cut += double(d[a] - 1) * cells[(a + 1) % 3] * cells[(a + 2) % 3];
      if (cut < best_cut) best_cut = cut, best = d;
    }
  if (best[0] == 0)
    throw std::invalid_argument(
        "the grid " + grid_text(cells) + " is too small for " + std::to_string(ranks) +
        " ranks (each rank needs " + std::to_string(min_cells) +
        " cells on every axis that is split): at most " +
        std::to_string(most_ranks_that_fit(cells, ranks, min_cells)) + " ranks fit");
  return best;
}

void check_rank_grid(const Scene& scene, int ranks, int min_cells) {
  try {
    rank_grid(scene.cells, ranks, scene.ranks, min_cells);
  } catch (const std::invalid_argument& e) {
    bool given = scene.ranks[0] * scene.ranks[1] * scene.ranks[2] != 0;
    throw SceneError(scene.file, given ? scene.ranks_line : scene.domain_line,
                     given ? "domain.ranks" : "domain", e.what());
  }
}

Decomposition decompose(MPI_Comm comm, const Int3& cells, const Int3& dims, const Cuts& cuts) {
  Decomposition d;
  d.comm = comm;
  MPI_Comm_rank(comm, &d.rank);
  MPI_Comm_size(comm, &d.size);
  d.cells = cells;
  d.dims = dims;
  d.coords = {d.rank % d.dims[0], (d.rank / d.dims[0]) % d.dims[1],
              d.rank / (d.dims[0] * d.dims[1])};
  d.counts = cuts;
  for (int a = 0; a < 3; ++a) {
    d.lo[a] = 0;
    for (int r = 0; r < d.coords[a]; ++r) d.lo[a] += d.counts[a][r];
    d.hi[a] = d.lo[a] + d.counts[a][d.coords[a]];
  }
  return d;
}

Decomposition decompose(MPI_Comm comm, const Int3& cells, const Int3& want, int min_cells) {
  int size = 1;
  MPI_Comm_size(comm, &size);
  Int3 dims;
  try {
    dims = rank_grid(cells, size, want, min_cells);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string("domain.ranks: ") + e.what());
  }
  Cuts even;
  for (int a = 0; a < 3; ++a)
    for (int r = 0; r < dims[a]; ++r)
      even[a].push_back(cells[a] / dims[a] + (r < cells[a] % dims[a] ? 1 : 0));
  return decompose(comm, cells, dims, even);
}

Cuts cuts_by_work(const std::array<std::vector<double>, 3>& work, const Int3& dims, int min_cells) {
  Cuts cuts;
  for (int a = 0; a < 3; ++a) {
    int n = int(work[a].size()), parts = dims[a];
    std::vector<double> before(n + 1, 0.0);  // work of the planes below each cut position
    for (int i = 0; i < n; ++i) before[i + 1] = before[i] + work[a][i];
    int at = 0;
    for (int k = 1; k < parts; ++k) {
      // The plane nearest the k-th share of the work, leaving room on both sides.
      double target = before[n] * k / parts;
      int lo = at + min_cells, hi = n - (parts - k) * min_cells, best = lo;
      for (int c = lo; c <= hi; ++c)
        if (std::abs(before[c] - target) < std::abs(before[best] - target)) best = c;
      cuts[a].push_back(best - at);
      at = best;
    }
    cuts[a].push_back(n - at);
  }
  return cuts;
}

namespace {

/// Box sums of a WorkGrid in O(1): prefix sums over (bins + 1)^3.
struct BoxSums {
  Int3 m;
  std::vector<double> s;
  explicit BoxSums(const WorkGrid& g) : m{g.bins[0] + 1, g.bins[1] + 1, g.bins[2] + 1} {
    s.assign(size_t(m[0]) * m[1] * m[2], 0.0);
    for (int k = 1; k < m[2]; ++k)
      for (int j = 1; j < m[1]; ++j)
        for (int i = 1; i < m[0]; ++i)
          at(i, j, k) = g.work[(size_t(k - 1) * g.bins[1] + (j - 1)) * g.bins[0] + (i - 1)] +
                        at(i - 1, j, k) + at(i, j - 1, k) + at(i, j, k - 1) -
                        at(i - 1, j - 1, k) - at(i - 1, j, k - 1) - at(i, j - 1, k - 1) +
                        at(i - 1, j - 1, k - 1);
  }
  double& at(int i, int j, int k) { return s[(size_t(k) * m[1] + j) * m[0] + i]; }
  double at(int i, int j, int k) const { return s[(size_t(k) * m[1] + j) * m[0] + i]; }
  /// Work of the bins [lo, hi) on every axis.
  double box(const int lo[3], const int hi[3]) const {
    return at(hi[0], hi[1], hi[2]) - at(lo[0], hi[1], hi[2]) - at(hi[0], lo[1], hi[2]) -
           at(hi[0], hi[1], lo[2]) + at(lo[0], lo[1], hi[2]) + at(lo[0], hi[1], lo[2]) +
           at(hi[0], lo[1], lo[2]) - at(lo[0], lo[1], lo[2]);
  }
};

/// The busiest box's work and the sum of the squares of all boxes' work, for
/// planes at bin boundaries `t` (per axis: 0, the planes, bins).
std::pair<double, double> box_score(const BoxSums& b, const std::array<std::vector<int>, 3>& t) {
  double most = 0, squares = 0;
  int lo[3], hi[3];
  for (size_t z = 0; z + 1 < t[2].size(); ++z)
    for (size_t y = 0; y + 1 < t[1].size(); ++y)
      for (size_t x = 0; x + 1 < t[0].size(); ++x) {
        lo[0] = t[0][x], hi[0] = t[0][x + 1], lo[1] = t[1][y], hi[1] = t[1][y + 1];
        lo[2] = t[2][z], hi[2] = t[2][z + 1];
        double w = b.box(lo, hi);
        most = std::max(most, w), squares += w * w;
      }
  return {most, squares};
}

/// Whether score a is better than b by more than rounding (the busiest box
/// first, then the spread), so the descent cannot cycle.
bool better(const std::pair<double, double>& a, const std::pair<double, double>& b) {
  double tol = 1e-12 * std::max(1.0, b.first);
  if (a.first < b.first - tol) return true;
  return a.first <= b.first + tol && a.second < b.second * (1 - 1e-12);
}

}  // namespace

Cuts refine_cuts(const Cuts& start, const WorkGrid& work, const Int3& cells, int min_cells) {
  const int block = work.block;
  auto cell_of = [&](int a, int t) { return std::min(t * block, cells[a]); };
  // The start's planes at the nearest block boundary (the cells themselves when
  // block is 1), or the start as it is where rounding leaves a part too thin.
  std::array<std::vector<int>, 3> t;
  for (int a = 0; a < 3; ++a) {
    int at = 0;
    t[a].push_back(0);
    for (size_t k = 0; k + 1 < start[a].size(); ++k) {
      at += start[a][k];
      t[a].push_back(std::min(work.bins[a], (at + block / 2) / block));
    }
    t[a].push_back(work.bins[a]);
    for (size_t k = 0; k + 1 < t[a].size(); ++k)
      if (cell_of(a, t[a][k + 1]) - cell_of(a, t[a][k]) < min_cells) return start;
  }
  // Plane k of axis a may sit at c (its parts on both sides thick enough).
  auto fits = [&](int a, size_t k, int c) {
    return c > t[a][k - 1] && c < t[a][k + 1] &&
           cell_of(a, c) - cell_of(a, t[a][k - 1]) >= min_cells &&
           cell_of(a, t[a][k + 1]) - cell_of(a, c) >= min_cells;
  };
  std::vector<std::pair<int, size_t>> planes;
  for (int a = 0; a < 3; ++a)
    for (size_t k = 1; k + 1 < t[a].size(); ++k) planes.emplace_back(a, k);
  BoxSums sums(work);
  std::pair<double, double> now = box_score(sums, t);
  // One plane at a time, each tried everywhere between its neighbours.
  auto descend = [&] {
    for (int sweep = 0; sweep < 32; ++sweep) {
      bool moved = false;
      for (auto [a, k] : planes) {
        int keep = t[a][k], best = keep;
        for (int c = t[a][k - 1] + 1; c < t[a][k + 1]; ++c) {
          if (c == keep || !fits(a, k, c)) continue;
          t[a][k] = c;
          std::pair<double, double> score = box_score(sums, t);
          if (better(score, now)) now = score, best = c;
        }
        t[a][k] = best;
        moved = moved || best != keep;
      }
      if (!moved) return;
    }
  };
  // Two planes of different axes at once, each within `reach` blocks: where
  // two boxes are the busiest alike (a corner's two arms), no single plane
  // can lower the one without raising the other.
  const int reach = planes.size() > 8 ? 3 : 8;
  for (int round = 0; round < 8; ++round) {
    descend();
    bool moved = false;
    for (size_t p = 0; p < planes.size(); ++p)
      for (size_t q = p + 1; q < planes.size(); ++q) {
        auto [a, k] = planes[p];
        auto [b, l] = planes[q];
        if (a == b) continue;
        int ka = t[a][k], lb = t[b][l], best_a = ka, best_b = lb;
        for (int da = -reach; da <= reach; ++da)
          for (int db = -reach; db <= reach; ++db) {
            if (da == 0 || db == 0) continue;
            t[a][k] = ka, t[b][l] = lb;
            if (!fits(a, k, ka + da) || !fits(b, l, lb + db)) continue;
            t[a][k] = ka + da, t[b][l] = lb + db;
            std::pair<double, double> score = box_score(sums, t);
            if (better(score, now)) now = score, best_a = ka + da, best_b = lb + db;
          }
        t[a][k] = best_a, t[b][l] = best_b;
        moved = moved || best_a != ka || best_b != lb;
      }
    if (!moved) break;
  }
  Cuts out;
  for (int a = 0; a < 3; ++a)
    for (size_t k = 0; k + 1 < t[a].size(); ++k)
      out[a].push_back(cell_of(a, t[a][k + 1]) - cell_of(a, t[a][k]));
  return out;
}

}  // namespace floe
