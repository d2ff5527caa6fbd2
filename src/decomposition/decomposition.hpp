// The Cartesian rank grid: which box of cells each rank owns, and who its 26
// neighbours are. Ranks are numbered x-fastest, as PETSc's DMDA numbers them,
// so the pressure DMDA built from the same ranges needs no redistribution.
#pragma once
#include <mpi.h>

#include <array>
#include <memory>
#include <vector>

#include "decomposition/comm_clock.hpp"

namespace floe {

struct Scene;
using Int3 = std::array<int, 3>;

/// \brief Cells per rank coordinate on each axis: where the cut planes are.
using Cuts = std::array<std::vector<int>, 3>;

/// \brief The cells [lo, hi) of the box at rank-grid coordinates `c` of the
/// planes `counts` (the ranks' boxes, or a coarse level's).
void box_at(const Cuts& counts, const Int3& c, Int3& lo, Int3& hi);

struct Decomposition {
  MPI_Comm comm = MPI_COMM_NULL;
  int rank = 0, size = 1;
  Int3 dims{1, 1, 1};                      // ranks per axis
  Int3 coords{0, 0, 0};                    // this rank's place in the rank grid
  Int3 cells{0, 0, 0};                     // global cells per axis
  std::array<std::vector<int>, 3> counts;  // cells owned per rank coordinate, per axis
  Int3 lo{0, 0, 0}, hi{0, 0, 0};           // owned cells [lo, hi)
  // The time this rank spends communicating over comm; kept through a re-cut.
  std::shared_ptr<comm::Clock> clock = std::make_shared<comm::Clock>();

  /// \brief MPI_Allreduce of doubles over comm, timed on clock.
  void allreduce(const double* in, double* out, int n, MPI_Op op) const {
    comm::allreduce(in, out, n, op, comm, clock.get());
  }

  /// \brief The rank at rank-grid coordinates c, or MPI_PROC_NULL outside the grid.
  int rank_at(const Int3& c) const;
  /// \brief The neighbour at offset (dx, dy, dz) in {-1, 0, 1}^3, or MPI_PROC_NULL.
  int neighbour(int dx, int dy, int dz) const;
  /// \brief The rank-grid coordinates of rank r (x fastest).
  Int3 coords_of(int r) const {
    return {r % dims[0], (r / dims[0]) % dims[1], r / (dims[0] * dims[1])};
  }
  /// \brief The cells rank r owns: [lo, hi).
  void box_of(int r, Int3& lo, Int3& hi) const { box_at(counts, coords_of(r), lo, hi); }
  /// \brief Rank-grid coordinate along `axis` of the rank owning global cell `cell`.
  int owner_coord(int axis, int cell) const;
};

/// \brief The rank grid for `ranks` ranks: `want` where it is given (non-zero),
/// else the one with the smallest cut faces. Each rank must own at least
/// `min_cells` cells on every axis the grid cuts (an axis not cut may be one
/// cell thick); throws std::invalid_argument saying what would work.
Int3 rank_grid(const Int3& cells, int ranks, const Int3& want, int min_cells);

/// \brief The cell faces the cut planes of the rank grid `dims` cross: its halo.
double cut_faces(const Int3& cells, const Int3& dims);

/// \brief Every rank grid of `ranks` that fits, by the cell faces its cut
/// planes cross (the least halo first; among equals the one that cuts the
/// longest axes first): rank_grid's choice first; empty when none fits.
std::vector<Int3> grids_by_halo(const Int3& cells, int ranks, int min_cells);

/// \brief rank_grid for the scene on `ranks` ranks, its error a SceneError
/// naming domain.ranks (or domain, where the grid is chosen).
void check_rank_grid(const Scene& scene, int ranks, int min_cells);

/// \brief Splits `cells` over the ranks of comm on rank_grid's grid, evenly.
Decomposition decompose(MPI_Comm comm, const Int3& cells, const Int3& want, int min_cells);
/// \brief The same rank grid `dims` with the cut planes at `cuts`.
Decomposition decompose(MPI_Comm comm, const Int3& cells, const Int3& dims, const Cuts& cuts);

/// \brief The even cuts of the rank grid dims: cells per rank along each axis, the
/// first cells[a] % dims[a] ranks one more (before any cut follows the work).
Cuts even_cuts(const Int3& cells, const Int3& dims);

/// \brief Cut planes along each axis that split `work[a]` (the work of each
/// plane of cells across axis a) into dims[a] parts as evenly as planes allow,
/// each part at least `min_cells` planes thick.
Cuts cuts_by_work(const std::array<std::vector<double>, 3>& work, const Int3& dims, int min_cells);

}  // namespace floe
