#include "decomposition/decomposition.hpp"

#include "model/scene.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace floe {

int Decomposition::rank_at(const Int3& c) const {
  for (int a = 0; a < 3; ++a)
    if (c[a] < 0 || c[a] >= dims[a]) return MPI_PROC_NULL;
  return c[0] + dims[0] * (c[1] + dims[1] * c[2]);
}

int Decomposition::neighbour(int dx, int dy, int dz) const {
  return rank_at({coords[0] + dx, coords[1] + dy, coords[2] + dz});
}

void box_at(const Cuts& counts, const Int3& c, Int3& lo, Int3& hi) {
  for (int a = 0; a < 3; ++a) {
    lo[a] = 0;
    for (int q = 0; q < c[a]; ++q) lo[a] += counts[a][q];
    hi[a] = lo[a] + counts[a][c[a]];
  }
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

/// Whether some rank grid of n ranks fits the cells.
bool some_grid_fits(const Int3& cells, int n, int min_cells) {
  for (int px = 1; px <= n; ++px)
    for (int py = 1; px * py <= n; ++py)
      if (n % (px * py) == 0 && fits(cells, {px, py, n / (px * py)}, min_cells)) return true;
  return false;
}

/// The rank counts nearest `ranks` that fit, below and above, and the most that can.
std::string counts_that_fit(const Int3& cells, int ranks, int min_cells) {
  long long most = 1;
  for (int a = 0; a < 3; ++a) most *= std::max(1, cells[a] / min_cells);
  int below = ranks - 1, above = ranks + 1;
  while (below > 1 && !some_grid_fits(cells, below, min_cells)) --below;
  while (above <= most && !some_grid_fits(cells, above, min_cells)) ++above;
  std::string t = std::to_string(std::max(below, 1));
  if (above <= most) t += " or " + std::to_string(above);
  return t + " ranks fit (at most " + std::to_string(most) + ")";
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
  std::vector<Int3> grids = grids_by_halo(cells, ranks, min_cells);
  if (grids.empty())
    throw std::invalid_argument(
        "the grid " + grid_text(cells) + " is too small for " + std::to_string(ranks) +
        " ranks (each rank needs " + std::to_string(min_cells) +
        " cells on every axis that is split): " + counts_that_fit(cells, ranks, min_cells));
  return grids.front();
}

double cut_faces(const Int3& cells, const Int3& dims) {
  double cut = 0;
  for (int a = 0; a < 3; ++a) cut += double(dims[a] - 1) * cells[(a + 1) % 3] * cells[(a + 2) % 3];
  return cut;
}

std::vector<Int3> grids_by_halo(const Int3& cells, int ranks, int min_cells) {
  // Among grids of equal halo, the one that cuts the longest axes first.
  std::vector<Int3> grids;
  for (int px = ranks; px >= 1; --px)
    for (int py = ranks / px; py >= 1; --py)
      if (ranks % (px * py) == 0 && fits(cells, {px, py, ranks / (px * py)}, min_cells))
        grids.push_back({px, py, ranks / (px * py)});
  std::stable_sort(grids.begin(), grids.end(), [&](const Int3& a, const Int3& b) {
    return cut_faces(cells, a) < cut_faces(cells, b);
  });
  return grids;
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
  d.coords = d.coords_of(d.rank);
  d.counts = cuts;
  d.box_of(d.rank, d.lo, d.hi);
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
  return decompose(comm, cells, dims, even_cuts(cells, dims));
}

Cuts even_cuts(const Int3& cells, const Int3& dims) {
  Cuts even;
  for (int a = 0; a < 3; ++a)
    for (int r = 0; r < dims[a]; ++r)
      even[a].push_back(cells[a] / dims[a] + (r < cells[a] % dims[a] ? 1 : 0));
  return even;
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

}  // namespace floe
