// The multigrid preconditioner's parts (multigrid.hpp says what it is), for
// the solver's files alone: the levels and the gathered coarse level (here),
// what is done to a level (multigrid_levels.cpp), the V-cycle down and up the
// levels (multigrid_cycle.cpp), and CG with the cycle as preconditioner
// (multigrid.cpp).
#pragma once
#include <mpi.h>

#include <array>
#include <vector>

#include "backend/array.hpp"
#include "backend/for_each.hpp"
#include "backend/scan.hpp"
#include "decomposition/comm_clock.hpp"
#include "decomposition/halo.hpp"
#include "kernels/multigrid_k.hpp"
#include "solvers/multigrid.hpp"

namespace floe {

namespace multigrid {

// Piecewise-constant aggregation makes a coarse operator twice as stiff as the
// rediscretised one in 3-D, so its correction comes out half as large; halving
// the coarse operator restores it (Vanek's over-correction; any factor in (0, 2]
// keeps the V-cycle symmetric positive definite). Measured on the dam break at
// 64^3: 1/2 takes the fewest CG iterations.
constexpr double kCoarseScale = 0.5;
// Red-black sweeps before and after the coarse correction, and on the coarsest
// level (a few hundred cells), symmetric pairs of sweeps.
constexpr int kSmooth = 2;
constexpr int kCoarsest = 16;
// A level with at most this many unknowns is smoothed in one launch (one block
// of threads on the GPU: a launch per half-sweep would cost more than the work).
constexpr Index kOneLaunch = 2048;
// Coarsen while a level has more than this many cells along some axis.
constexpr int kCoarsestSide = 4;

/// x's ghost layer from the neighbours' boxes: one face round, whole or in two
/// halves around the work that reads no ghost cell.
/// The V-cycle is a preconditioner: its ghosts travel as floats (half the
/// bytes). On the 64^3 dam break on 2 x 2 x 2 ranks, 10 steps, CG took the same
/// iterations as with doubles and the kinetic energy agreed to 9 digits
/// (runs/bench/NOTES.md, 2026-12-24); the CG product's round stays double.
struct Refresh {
  Halo* halo = nullptr;
  Array<double>* x = nullptr;
  explicit operator bool() const { return halo != nullptr; }
  void operator()() const { halo->gather_faces({HaloField::single(*x)}); }
  void start() const { halo->start_faces({HaloField::single(*x)}); }
  void finish() const { halo->finish(); }
};

struct Level {
  LevelView lv;
  Array<int> unk;
  Array<double> diag, c[3];  // coarse levels only: level 0 reads the grid's
  Array<double> x_store, b_store;
  LevelSystem sys{};  // the level's own block: what the coarser level is built from
  // What the smoother and the residual read (`relax`) and which cells they
  // update, with their colour (`update`): the level's own block, except across
  // ranks, where they read the neighbours' unknowns too and `refresh` fills x's
  // ghost cells before a smoothing and before the restriction (smooth).
  LevelSystem relax{};
  const int* update = nullptr;
  // The `update` cells in storage order; a half-sweep runs over all of them and
  // skips the other colour (one list to build per solve and level, each line
  // read once per loop).
  Array<int> all;
  // Across ranks, the same cells apart: those on the box's outer layer, which
  // read ghost cells, and the rest, whose first half-sweep goes while the
  // refresh travels.
  Array<int> inner, edge;
  Refresh refresh;
  // Coarse levels spread over ranks: the unknowns with the neighbours' ghost
  // layer (what relax reads), the exchange of that layer, and the parity of
  // the box's global origin (the colours are the global cells', as on one rank).
  Array<int> unk_all;
  Halo halo;
  int parity = 0;
  double* x = nullptr;
  const double* b = nullptr;

  CellList cells() const { return CellList{all.data(), all.size()}; }
  CellList inner_cells() const { return CellList{inner.data(), inner.size()}; }
  CellList edge_cells() const { return CellList{edge.data(), edge.size()}; }
  /// Lists the update cells.
  void list_cells(const Exec& ex) {
    const int* u = update;
    all = indices_where(
        ex, unk.size(), FLOE_LAMBDA(Index l) { return u[l] != 0; });
  }
  /// Lists them apart by whether they read ghost cells (a level with a refresh),
  /// from the update cells' list (list_cells first), not the whole storage.
  void split_cells(const Exec& ex) {
    LevelView v = lv;
    inner = entries_where(
        ex, all, FLOE_LAMBDA(Index l) { return !on_box_face(v, l); });
    edge = entries_where(
        ex, all, FLOE_LAMBDA(Index l) { return on_box_face(v, l); });
  }
};

/// Where each rank's box of the gathered level lies in the whole domain's, and
/// where its cells come in the gathered buffer.
struct Gathered {
  std::vector<int> counts, displs;  // cells per rank, first cell in the buffer
  Array<int> table;                 // per rank: displ, origin (3), n (3)
  int origin[3] = {0, 0, 0};        // this rank's box in the whole domain's level
  Array<double> mine, all;          // this rank's cells packed, everyone's
  std::vector<double> host_mine, host_all;
};

/// A coarse level of n cells per axis, one ghost layer around them.
Level coarse_level(const Exec& ex, const int n[3]);

/// Coarser levels below the last of `levels` (one box), while it has more than
/// kCoarsestSide cells on an axis.
void coarsen_down(const Exec& ex, std::vector<Level>& levels);

/// Cells per rank coordinate on each axis, one level coarser (aggregation is
/// per rank: an odd box ends in a coarse cell of one fine layer).
std::array<std::vector<int>, 3> coarser(const std::array<std::vector<int>, 3>& counts);

/// Red-black Gauss-Seidel: `halves` half-sweeps, the colours alternating from
/// `first`; on a small level all of them in one launch. Across ranks each box
/// sweeps its own cells with its ghost cells held (block Jacobi between the
/// boxes, Gauss-Seidel inside them), brought once before the first half-sweep,
/// or not at all from x = 0 everywhere, ghost cells too (`from_zero`): one
/// round a smoothing instead of one a half-sweep. The way up mirrors the way
/// down box by box, so the V-cycle stays symmetric.
void smooth(const Exec& ex, Level& L, int first, int halves, bool from_zero = false);

/// b of the coarse level = P^T (b - A x) of the fine: each coarse unknown sums
/// the residuals of its unknown children, computed there (the fine residual is
/// never stored). A coarse cell without unknown children is no unknown, and
/// nothing reads b there. Across ranks x's ghost layer comes first (one round).
void restrict_residual(const Exec& ex, Level& fine, Level& coarse);

/// x of the fine level += P x of the coarse.
void prolong_add(const Exec& ex, const Level& coarse, Level& fine);

/// The coarse level's system from the fine's. Across ranks the fine level's
/// relax system reads the neighbours' unknowns, so the coarse faces on the
/// box's low sides couple to the neighbours' coarse cells.
void coarsen(const Exec& ex, const Level& fine, Level& coarse);

/// The rank in the gather table holding element e of the gathered buffer.
FLOE_HD inline int holder(const int* table, int ranks, Index e) {
  int lo = 0, hi = ranks - 1;
  while (lo < hi) {
    int mid = (lo + hi + 1) / 2;
    if (table[7 * mid] <= e) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}

/// Every rank's `width` values per cell of the gathered level (this rank's in
/// `pack(cell index, storage index, out)`) to all ranks, each cell then given to
/// `put(storage index in the whole domain's level, global i + j + k, values)`.
template <int width, class Pack, class Put>
void allgather_level(const Exec& ex, Gathered& g, const Level& mine, const Level& whole,
                     const Decomposition& dec, Pack pack, Put put) {
  LevelView lv = mine.lv, wv = whole.lv;
  int ranks = int(g.counts.size());
  Index total = g.displs.back() + g.counts.back();
  g.mine.resize(lv.cells() * width);
  g.all.resize(total * width);
  double* m = g.mine.data();
  FLOE_FOR(ex, lv.cells(), c, {
        int i, j, k;
        Index l = lv.at(c, i, j, k);
        pack(l, m + width * c);
      });
  std::vector<int> counts(ranks), displs(ranks);
  for (int r = 0; r < ranks; ++r) counts[r] = width * g.counts[r], displs[r] = width * g.displs[r];
  {
    comm::Timed t(dec.clock.get(), comm::kAllreduce);  // the collectives of the step
    g.host_mine = g.mine.to_host();
    g.host_all.resize(total * width);
    MPI_Allgatherv(g.host_mine.data(), int(g.host_mine.size()), MPI_DOUBLE, g.host_all.data(),
                   counts.data(), displs.data(), MPI_DOUBLE, dec.comm);
    g.all.from_host(g.host_all);
  }
  const int* tab = g.table.data();
  const double* all = g.all.data();
  FLOE_FOR(ex, total, e, {
        const int* t = tab + 7 * holder(tab, ranks, e);
        unsigned c = unsigned(e - t[0]), nx = unsigned(t[4]), row = c / nx;
        int i = t[1] + int(c - row * nx), j = t[2] + int(row % unsigned(t[5])),
            k = t[3] + int(row / unsigned(t[5]));
        put(wv.idx(i, j, k), i + j + k, all + width * e);
      });
}

/// The gathered level's system (marks, diagonal, low-face coefficients) onto
/// every rank's level over the whole domain, coloured by its global cells.
void gather_system(const Exec& ex, Gathered& g, const Level& mine, Level& whole,
                   const Decomposition& dec);

/// One symmetric V-cycle from x = 0: z = M^-1 r on the finest level.
void vcycle(const Exec& ex, std::vector<Level>& levels);

/// The V-cycle across ranks: the rank's boxes down to the gathered level, whose
/// right-hand side every rank gathers; the whole domain's hierarchy below it on
/// every rank alike; back up through the rank's boxes. Symmetric like vcycle.
void vcycle_across(const Exec& ex, std::vector<Level>& levels, size_t gather,
                   std::vector<Level>& whole, Gathered& g, const Decomposition& dec);

}  // namespace multigrid

struct MultigridSolver::Impl {
  Exec ex;
  GridView v;
  SolverSettings settings;
  MPI_Comm comm;
  Decomposition dec;
  // levels[0 .. gather]: this rank's boxes; across ranks levels[gather] is the
  // gathered level as this rank holds it and `whole` its hierarchy over the
  // whole domain, on every rank (empty on one rank).
  std::vector<multigrid::Level> levels, whole;
  size_t gather = 0;
  multigrid::Gathered g;
  Array<int> unk;  // the unknowns, ghost cells included
  Array<double> r, z, p, q, ap;  // CG: residual, preconditioned, direction, A z, A p

  Impl(const Exec& e, const GridView& view, const SolverSettings& s, const Decomposition& d);
};

}  // namespace floe
