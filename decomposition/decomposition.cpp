#include "decomposition/decomposition.hpp"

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

int Decomposition::owner_coord(int axis, int cell) const {
  int start = 0;
  for (int r = 0; r < dims[axis]; ++r) {
    start += counts[axis][r];
    if (cell < start) return r;
  }
  return dims[axis] - 1;
}

Decomposition decompose(MPI_Comm comm, const Int3& cells, const Int3& want, int min_cells) {
  Decomposition d;
  d.comm = comm;
  MPI_Comm_rank(comm, &d.rank);
  MPI_Comm_size(comm, &d.size);
  d.cells = cells;
  int dims[3] = {want[0], want[1], want[2]};
  if (want[0] * want[1] * want[2] != 0 && want[0] * want[1] * want[2] != d.size)
    throw std::runtime_error("domain.ranks asks for " +
                             std::to_string(want[0] * want[1] * want[2]) + " ranks, the run has " +
                             std::to_string(d.size));
  // MPI_Dims_create fills the largest extent first; give it to the longest axis.
  if (dims[0] * dims[1] * dims[2] == 0) {
    int order[3] = {0, 1, 2};
    for (int i = 0; i < 3; ++i)
      for (int j = i + 1; j < 3; ++j)
        if (cells[order[j]] > cells[order[i]]) std::swap(order[i], order[j]);
    int sorted[3] = {0, 0, 0};
    MPI_Dims_create(d.size, 3, sorted);
    for (int i = 0; i < 3; ++i) dims[order[i]] = sorted[i];
  }
  for (int a = 0; a < 3; ++a) d.dims[a] = dims[a];
  d.coords = {d.rank % d.dims[0], (d.rank / d.dims[0]) % d.dims[1],
              d.rank / (d.dims[0] * d.dims[1])};
  for (int a = 0; a < 3; ++a) {
    d.counts[a].resize(d.dims[a]);
    for (int r = 0; r < d.dims[a]; ++r) {
      d.counts[a][r] = cells[a] / d.dims[a] + (r < cells[a] % d.dims[a] ? 1 : 0);
      if (d.counts[a][r] < min_cells)
        throw std::runtime_error("the grid is too small for " + std::to_string(d.size) +
                                 " ranks: axis " + std::string(1, char('x' + a)) +
                                 " gives a rank " + std::to_string(d.counts[a][r]) +
                                 " cells, at least " + std::to_string(min_cells) + " are needed");
    }
    d.lo[a] = 0;
    for (int r = 0; r < d.coords[a]; ++r) d.lo[a] += d.counts[a][r];
    d.hi[a] = d.lo[a] + d.counts[a][d.coords[a]];
  }
  return d;
}

}  // namespace floe
