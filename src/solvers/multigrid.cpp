#include "solvers/multigrid.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include "decomposition/halo.hpp"
#include "decomposition/comm_clock.hpp"
#include "backend/for_each.hpp"
#include "backend/scan.hpp"
#include "kernels/multigrid_k.hpp"

namespace floe {

namespace {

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

}  // namespace

/// x's ghost layer from the neighbours' boxes: one face round, whole or in two
/// halves around the work that reads no ghost cell; of one colour where asked.
struct Refresh {
  Halo* halo = nullptr;
  Array<double>* x = nullptr;
  explicit operator bool() const { return halo != nullptr; }
  void operator()(int colour = -1) const { halo->gather_faces({*x}, colour); }
  void start(int colour) const { halo->start_faces({*x}, colour); }
  void finish() const { halo->finish(); }
};

struct Level {
  LevelView lv;
  Array<int> unk;
  Array<double> diag, c[3];  // coarse levels only: level 0 reads the grid's
  Array<double> x_store, b_store;
  LevelSystem sys{};  // the level's own block: what the coarser level is built from
  // What the smoother and the residual read (`relax`) and which cells they
  // update, with their colour (`update`): the level's own block, except on
  // level 0 across ranks, where they read the neighbours' unknowns too and
  // `refresh` fills x's ghost cells before each half-sweep, so the sweeps are
  // one red-black Gauss-Seidel over all ranks.
  LevelSystem relax{};
  const int* update = nullptr;
  // The `update` cells in storage order; a half-sweep runs over all of them and
  // skips the other colour (one list to build per solve and level, each line
  // read once per loop).
  Array<int> all;
  // Across ranks, the same cells apart: those on the box's outer layer, which
  // read ghost cells, and the rest, swept while the refresh travels.
  Array<int> inner, edge;
  Refresh refresh;
  // Coarse levels spread over ranks: the unknowns with the neighbours' ghost
  // layer (what relax reads), the exchange of that layer, and the parity of
  // the box's global origin (the colours alternate across ranks).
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

namespace {

/// Level 0 as the CG vectors see it: the storage, the owned unknowns, how many
/// unknowns all ranks hold, the ranks.
struct Fine {
  Exec ex;
  CellList own;
  double unknowns;
  const Decomposition* dec;
  CellList inner, edge;  // across ranks, own apart by whether a row reads ghost cells
};

}  // namespace

struct MultigridSolver::Impl {
  Exec ex;
  GridView v;
  SolverSettings settings;
  MPI_Comm comm;
  Decomposition dec;
  // levels[0 .. gather]: this rank's boxes; across ranks levels[gather] is the
  // gathered level as this rank holds it and `whole` its hierarchy over the
  // whole domain, on every rank (empty on one rank).
  std::vector<Level> levels, whole;
  size_t gather = 0;
  Gathered g;
  Array<int> unk;  // the unknowns, ghost cells included
  Array<double> r, z, p, q;

  Impl(const Exec& e, const GridView& view, const SolverSettings& s, const Decomposition& d);
};

namespace {

/// A coarse level of n cells per axis, one ghost layer around them.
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

/// Coarser levels below the last of `levels` (one box), while it has more than
/// kCoarsestSide cells on an axis.
void coarsen_down(const Exec& ex, std::vector<Level>& levels) {
  for (;;) {
    const LevelView& f = levels.back().lv;
    if (std::max({f.n[0], f.n[1], f.n[2]}) <= kCoarsestSide) break;
    int n[3] = {(f.n[0] + 1) / 2, (f.n[1] + 1) / 2, (f.n[2] + 1) / 2};
    levels.push_back(coarse_level(ex, n));
  }
}

/// Cells per rank coordinate on each axis, one level coarser (aggregation is
/// per rank: an odd box ends in a coarse cell of one fine layer).
std::array<std::vector<int>, 3> coarser(const std::array<std::vector<int>, 3>& counts) {
  std::array<std::vector<int>, 3> out = counts;
  for (auto& axis : out)
    for (int& c : axis) c = (c + 1) / 2;
  return out;
}

}  // namespace

MultigridSolver::Impl::Impl(const Exec& e, const GridView& view, const SolverSettings& s,
                            const Decomposition& d)
    : ex(e), v(view), settings(s), comm(d.comm), dec(d) {
  Index count = v.count();
  for (Array<double>* a : {&r, &z, &p, &q}) {
    *a = Array<double>(ex, count);
    a->zero();
  }
  unk = Array<int>(ex, count);
  Level L0;
  L0.lv = LevelView{{v.hi[0] - v.lo[0], v.hi[1] - v.lo[1], v.hi[2] - v.lo[2]},
                    kGhost,
                    Index(v.ex[0]),
                    Index(v.ex[0]) * v.ex[1]};
  L0.unk = Array<int>(ex, count);
  levels.push_back(std::move(L0));
  if (d.size == 1) {
    coarsen_down(ex, levels);
    return;
  }
  // Across ranks: coarse levels on the ranks' boxes, exchanging their ghost
  // layer, down to the first that is small enough to gather: of at most
  // settings.gather_cells cells over all ranks (8192 unless the scene says), it
  // is gathered onto every rank, which then runs the rest of the V-cycle on it
  // alone and all alike. The coarse correction is the one of the whole domain
  // whatever the rank count, for one allgather per cycle where the exchanges of
  // every smaller level would be many rounds each.
  std::array<std::vector<int>, 3> counts = d.counts;
  int whole_n[3];  // the last level's cells over all ranks: the gathered level's
  for (;;) {
    counts = coarser(counts);
    Int3 origin, end;
    box_at(counts, d.coords, origin, end);
    int n[3];
    Index total = 1;
    int widest = 0;
    for (int a = 0; a < 3; ++a) {
      n[a] = end[a] - origin[a];
      whole_n[a] = 0;
      for (int c : counts[a]) whole_n[a] += c;
      total *= whole_n[a];
      widest = std::max(widest, whole_n[a]);
    }
    Level L = coarse_level(ex, n);
    L.unk_all = Array<int>(ex, L.unk.size());
    L.unk_all.zero();
    GridView lv{};
    for (int a = 0; a < 3; ++a) lv.lo[a] = 0, lv.hi[a] = n[a], lv.ex[a] = n[a] + 2;
    L.parity = (origin[0] + origin[1] + origin[2]) & 1;
    L.halo = Halo::faces(ex, d, lv, 1, L.parity);
    levels.push_back(std::move(L));
    if (total <= settings.gather_cells || widest <= kCoarsestSide) break;
  }
  gather = levels.size() - 1;
  // The gathered level over the whole domain, and its hierarchy.
  std::vector<int> table;
  for (int r = 0; r < d.size; ++r) {
    Int3 o, end;
    box_at(counts, d.coords_of(r), o, end);
    int n[3], cells = 1;
    for (int a = 0; a < 3; ++a) n[a] = end[a] - o[a], cells *= n[a];
    if (r == d.rank)
      for (int a = 0; a < 3; ++a) g.origin[a] = o[a];
    g.displs.push_back(r == 0 ? 0 : g.displs.back() + g.counts.back());
    g.counts.push_back(cells);
    table.insert(table.end(), {g.displs.back(), o[0], o[1], o[2], n[0], n[1], n[2]});
  }
  g.table = Array<int>(ex, 0);
  g.table.from_host(table);
  // The packed buffers live where the kernels that fill and read them run.
  g.mine.bind(ex), g.all.bind(ex);
  whole.push_back(coarse_level(ex, whole_n));
  coarsen_down(ex, whole);
}

/// One colour (`mark`) of red-black Gauss-Seidel over the listed cells.
void half_sweep(const Exec& ex, const LevelSystem& s, double* x, const double* b,
                const int* update, CellList cells, int mark) {
  FLOE_FOR(ex, cells.size(), i, {
    Index l = cells(i);
    if (update[l] == mark) x[l] = relaxed(s, x, b, l);
  });
}

/// Red-black Gauss-Seidel: `halves` half-sweeps, the colours alternating from
/// `first`; on a small level that needs no exchange between them, all of them
/// in one launch. From x = 0 everywhere, ghost cells too (`from_zero`), the
/// first half-sweep needs no exchange: across ranks a round fewer per level.
/// Returns the colour ((i + j + k) & 1) the last half-sweep updated: the other
/// colour's ghost cells are current after it (brought before it, or zero).
int smooth(const Exec& ex, Level& L, int first, int halves, bool from_zero = false) {
  const int last = (first + halves - 1) & 1;
  LevelSystem s = L.relax;
  double* x = L.x;
  const double* b = L.b;
  const int* update = L.update;
  CellList cells = L.cells();
  if (!L.refresh && cells.size() <= kOneLaunch) {
    stepped_for(
        ex, cells.size(), halves, FLOE_LAMBDA(int step, Index i) {
          Index l = cells(i);
          if (update[l] == 1 + ((first + step) & 1)) x[l] = relaxed(s, x, b, l);
        });
    return last;
  }
  for (int it = 0; it < halves; ++it) {
    int mark = 1 + ((first + it) & 1);
    if (!L.refresh || (it == 0 && from_zero)) {
      half_sweep(ex, s, x, b, update, cells, mark);
      continue;
    }
    // The cells inside the box read no ghost: swept while the round travels.
    // A cell of colour mark - 1 reads only the other colour's neighbours, all
    // the round needs to bring (of x updated by the last half-sweep, or by the
    // prolongation).
    L.refresh.start(2 - mark);
    half_sweep(ex, s, x, b, update, L.inner_cells(), mark);
    L.refresh.finish();
    half_sweep(ex, s, x, b, update, L.edge_cells(), mark);
  }
  return last;
}

/// b of the coarse level = P^T (b - A x) of the fine: each coarse unknown sums
/// the residuals of its unknown children, computed there (the fine residual is
/// never stored). A coarse cell without unknown children is no unknown, and
/// nothing reads b there. Across ranks only the `changed` colour's ghost cells
/// are stale (the smoothing's last half-sweep): the round brings that one.
void restrict_residual(const Exec& ex, Level& fine, Level& coarse, int changed) {
  LevelView f = fine.lv, cv = coarse.lv;
  LevelSystem s = fine.relax;
  const int* update = fine.update;
  const double* x = fine.x;
  const double* r = fine.b;
  double* b = coarse.b_store.data();
  CellList cells = coarse.cells();
  if (fine.refresh) fine.refresh(changed);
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

/// x of the fine level += P x of the coarse.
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

/// The coarse level's system from the fine's. Across ranks the fine level's
/// relax system reads the neighbours' unknowns, so the coarse faces on the
/// box's low sides couple to the neighbours' coarse cells.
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

/// The V-cycle's way down through levels [0, to): each level's x from 0,
/// pre-smoothed, its residual restricted to the next.
void descend(const Exec& ex, std::vector<Level>& levels, size_t to) {
  double* x0 = levels[0].x;
  for (size_t l = 0; l < to; ++l) {
    Level& L = levels[l];
    if (l == 0) {
      // z, ghost cells too: the neighbours' start at 0 as well, so the
      // first half-sweep reads the right ghosts without an exchange.
      FLOE_FOR(ex, L.unk.size(), i, { x0[i] = 0; });
    } else {
      L.x_store.zero();
    }
    int changed = smooth(ex, L, 0, 2 * kSmooth, true);
    restrict_residual(ex, L, levels[l + 1], changed);
  }
}

/// The way back up from level `from`: each coarser correction added to the
/// finer level, then the pre-smoothing's mirror (M stays symmetric).
void ascend(const Exec& ex, std::vector<Level>& levels, size_t from) {
  for (size_t l = from; l-- > 0;) {
    prolong_add(ex, levels[l + 1], levels[l]);
    smooth(ex, levels[l], 1, 2 * kSmooth);
  }
}

/// One symmetric V-cycle from x = 0: z = M^-1 r on the finest level.
void vcycle(const Exec& ex, std::vector<Level>& levels) {
  size_t n = levels.size();
  descend(ex, levels, n - 1);
  Level& C = levels.back();
  C.x_store.zero();
  // kCoarsest symmetric pairs of sweeps (colours 1 2 2 1, repeated) are the
  // alternating half-sweeps 1 2 1 ... 1, 2 kCoarsest + 1 of them: a colour
  // relaxed twice in a row changes nothing the second time.
  smooth(ex, C, 0, 2 * kCoarsest + 1);
  ascend(ex, levels, n - 1);
}

/// The V-cycle across ranks: the rank's boxes down to the gathered level, whose
/// right-hand side every rank gathers; the whole domain's hierarchy below it on
/// every rank alike; back up through the rank's boxes. Symmetric like vcycle.
void vcycle_across(const Exec& ex, std::vector<Level>& levels, size_t gather,
                   std::vector<Level>& whole, Gathered& g, const Decomposition& dec) {
  descend(ex, levels, gather);
  Level &mine = levels[gather], &top = whole[0];
  const double* b = mine.b;
  double* wb = top.b_store.data();
  allgather_level<1>(
      ex, g, mine, top, dec, FLOE_LAMBDA(Index l, double* o) { o[0] = b[l]; },
      FLOE_LAMBDA(Index l, int, const double* v) { wb[l] = v[0]; });
  vcycle(ex, whole);
  // This rank's box of the whole domain's correction.
  LevelView lv = mine.lv, wv = top.lv;
  int o[3] = {g.origin[0], g.origin[1], g.origin[2]};
  const double* wx = top.x;
  double* x = mine.x_store.data();
  FLOE_FOR(ex, lv.cells(), c, {
        int i, j, k;
        Index l = lv.at(c, i, j, k);
        x[l] = wx[wv.idx(o[0] + i, o[1] + j, o[2] + k)];
      });
  ascend(ex, levels, gather);
}

double dot(const Fine& f, const double* a, const double* b) {
  CellList own = f.own;
  double local = FLOE_SUM(f.ex, own.size(), i, {
        Index l = own(i);
        return a[l] * b[l];
      });
  double global = 0;
  f.dec->allreduce(&local, &global, 1, MPI_SUM);
  return global;
}

/// Takes the mean over the unknowns out of x (the closed system's null space).
void remove_mean(const Fine& f, double* x) {
  CellList own = f.own;
  double local = FLOE_SUM(f.ex, own.size(), i, { return x[own(i)]; });
  double sum = 0;
  f.dec->allreduce(&local, &sum, 1, MPI_SUM);
  double mean = f.unknowns > 0 ? sum / f.unknowns : 0.0;
  FLOE_FOR(f.ex, own.size(), i, { x[own(i)] -= mean; });
}

/// y = A x on the listed rows.
void apply_rows(const Exec& ex, const LevelSystem& all, const double* x, double* y,
                CellList cells) {
  FLOE_FOR(ex, cells.size(), i, {
    Index l = cells(i);
    y[l] = apply_row(all, x, l);
  });
}

/// y = A x on the owned unknowns; the one ghost layer of x it reads is filled
/// first (all kGhost layers where `deep`: the pressure as the stages read it).
/// Across ranks the rows inside the box go while the face round travels.
void apply(const Fine& f, const LevelSystem& all, Array<double>& xa, double* y, Halo& halo,
           bool deep = false) {
  const double* x = xa.data();
  if (!deep && f.dec->size > 1) {
    halo.start_faces({xa});
    apply_rows(f.ex, all, x, y, f.inner);
    halo.finish();
    apply_rows(f.ex, all, x, y, f.edge);
    return;
  }
  if (deep)
    halo.gather({xa});
  else
    halo.gather_faces({xa});
  apply_rows(f.ex, all, x, y, f.own);
}

/// r = b - A x on the owned unknowns (q is scratch), without the null space
/// of the closed box (A's columns sum to zero there, so this projects b).
void true_residual(const Fine& f, const LevelSystem& all, const double* b, Array<double>& x,
                   double* q, double* r, bool closed, Halo& halo) {
  apply(f, all, x, q, halo, true);
  CellList own = f.own;
  FLOE_FOR(f.ex, own.size(), i, {
        Index l = own(i);
        r[l] = b[l] - q[l];
      });
  if (closed) remove_mean(f, r);
}

/// The coarse levels' systems for this solve. Across ranks each level of the
/// ranks' boxes takes its neighbours' marks and coefficients into its ghost
/// layer (one round) and its sweeps exchange x there; the gathered level's
/// system goes to every rank, whose whole-domain levels are then built alike.
void build_coarse_levels(MultigridSolver::Impl& m) {
  const Exec& ex = m.ex;
  for (size_t l = 1; l < m.levels.size(); ++l) {
    Level& L = m.levels[l];
    coarsen(ex, m.levels[l - 1], L);
    L.list_cells(ex);
    if (m.whole.empty()) continue;
    L.unk_all.assign(L.unk);
    L.halo.gather_faces({L.unk_all, L.c[0], L.c[1], L.c[2]});
    L.relax = LevelSystem{L.lv, L.unk_all.data(), L.diag.data(),
                          {L.c[0].data(), L.c[1].data(), L.c[2].data()}};
    if (l < m.gather) {
      L.refresh = Refresh{&L.halo, &L.x_store};
      L.split_cells(ex);
    }
  }
  if (m.whole.empty()) return;
  gather_system(ex, m.g, m.levels[m.gather], m.whole[0], m.dec);
  m.whole[0].list_cells(ex);
  for (size_t l = 1; l < m.whole.size(); ++l) {
    coarsen(ex, m.whole[l - 1], m.whole[l]);
    m.whole[l].list_cells(ex);
  }
}

MultigridSolver::MultigridSolver(const Exec& ex, const GridView& v, const SolverSettings& s,
                                 const Decomposition& dec)
    : impl_(std::make_unique<Impl>(ex, v, s, dec)) {}

MultigridSolver::~MultigridSolver() = default;

namespace {

// (Free functions, not members of Impl: nvcc takes no device lambda inside a
// member of a class nested in another's private part.)

/// Marks the unknowns of this solve (sys), sets level 0 up to smooth them and
/// builds the coarse levels below it; returns level 0's system over all ranks'
/// unknowns (what the matrix-vector product reads).
LevelSystem set_up(MultigridSolver::Impl& m, const CellSystem& sys, Array<double>& P, Halo& halo) {
  const Exec& ex = m.ex;
  Level& L0 = m.levels[0];
  GridView view = m.v;
  // The matrix-vector product sees the neighbours' unknowns (unk_all); the
  // V-cycle's level 0 updates the owned ones (own, with their colour).
  const int* cell = sys.cell->data();
  int* unk_all = m.unk.data();
  int* own = L0.unk.data();
  double* x = P.data();
  bool closed = sys.closed;
  FLOE_FOR(ex, view.count(), l, {
        int i, j, k;
        view.ijk(l, i, j, k);
        unk_all[l] = closed ? cell[l] != kSolid : cell[l] == kLiquid;
        own[l] = view.owned(i, j, k) && unk_all[l] ? 1 + ((i + j + k) & 1) : 0;
        if (!own[l] && view.owned(i, j, k)) x[l] = 0;
      });
  const double* c[3] = {(*sys.coef)[0].data(), (*sys.coef)[1].data(), (*sys.coef)[2].data()};
  L0.sys = LevelSystem{L0.lv, own, sys.diag->data(), {c[0], c[1], c[2]}};
  LevelSystem all{L0.lv, unk_all, sys.diag->data(), {c[0], c[1], c[2]}};
  int ranks = 1;
  MPI_Comm_size(m.comm, &ranks);
  L0.relax = ranks > 1 ? all : L0.sys;
  L0.update = own;
  L0.list_cells(ex);
  L0.refresh = Refresh{};
  if (ranks > 1) {
    L0.refresh = Refresh{&halo, &m.z};
    L0.split_cells(ex);
  }
  build_coarse_levels(m);
  return all;
}

/// CG preconditioned by the V-cycle from residual r (norm rnorm) until rnorm
/// <= goal or max_iterations; returns the iterations taken.
int iterate(MultigridSolver::Impl& m, const Fine& f, const LevelSystem& all, Array<double>& P,
            Halo& halo, bool closed, double goal, double& rnorm) {
  const Exec& ex = m.ex;
  Level& L0 = m.levels[0];
  double *x = P.data(), *rp = m.r.data(), *zp = m.z.data(), *pp = m.p.data(), *qp = m.q.data();
  L0.x = zp;
  L0.b = rp;
  // The V-cycle's launches are the same every iteration of this solve: on the
  // GPU they are recorded once and replayed as one graph (on one rank: across
  // ranks the smoother exchanges halos between its launches).
  auto cycle = [&] {
    if (m.whole.empty())
      vcycle(ex, m.levels);
    else
      vcycle_across(ex, m.levels, m.gather, m.whole, m.g, m.dec);
  };
  Replay precondition(ex, cycle, !L0.refresh);
  double rz = 0;
  int it = 0;
  for (; rnorm > goal && it < m.settings.max_iterations; ++it) {
    precondition.run();
    if (closed) remove_mean(f, zp);
    double rz_new = dot(f, rp, zp);
    double beta = it == 0 ? 0.0 : rz_new / rz;
    rz = rz_new;
    bool first = it == 0;  // p holds nothing yet (0 * garbage may be NaN)
    CellList cells = f.own;
    FLOE_FOR(ex, cells.size(), i, {
          Index l = cells(i);
          pp[l] = first ? zp[l] : zp[l] + beta * pp[l];
        });
    apply(f, all, m.p, qp, halo);
    double alpha = rz / dot(f, pp, qp);
    double local = FLOE_SUM(ex, cells.size(), i, {
          Index l = cells(i);
          x[l] += alpha * pp[l];
          rp[l] -= alpha * qp[l];
          return rp[l] * rp[l];
        });
    double global = 0;
    m.dec.allreduce(&local, &global, 1, MPI_SUM);
    rnorm = std::sqrt(global);
  }
  return it;
}

}  // namespace

SolveReport MultigridSolver::solve(const CellSystem& sys, const Array<double>& rhs,
                                   Array<double>& P, Halo& halo) {
  Impl& m = *impl_;
  const Exec& ex = m.ex;
  GridView v = m.v;
  bool closed = sys.closed;
  LevelSystem all = set_up(m, sys, P, halo);
  const int* own = m.levels[0].unk.data();
  double unknowns = 0;  // what remove_mean divides by (the closed box only)
  if (closed) {
    double owned = double(m.levels[0].cells().size());
    m.dec.allreduce(&owned, &unknowns, 1, MPI_SUM);
  }
  Fine f{ex, m.levels[0].cells(), unknowns, &m.dec, m.levels[0].inner_cells(),
         m.levels[0].edge_cells()};
  double *x = P.data(), *r = m.r.data(), *z = m.z.data(), *q = m.q.data();
  const double* b = rhs.data();
  true_residual(f, all, b, P, q, r, closed, halo);
  FLOE_FOR(ex, v.count(), l, { z[l] = own[l] ? b[l] : 0.0; });
  if (closed) remove_mean(f, z);
  double bnorm = std::sqrt(dot(f, z, z));
  SolveReport rep;
  if (bnorm == 0) {
    FLOE_FOR(ex, v.count(), l, { x[l] = own[l] ? 0.0 : x[l]; });
    halo.gather({P});
    rep.converged = true;
    rep.reason = "zero right-hand side";
    return rep;
  }
  double goal = m.settings.rtol * bnorm, rnorm = std::sqrt(dot(f, r, r));
  rep.iterations = iterate(m, f, all, P, halo, closed, goal, rnorm);
  if (closed) remove_mean(f, x);
  true_residual(f, all, b, P, q, r, closed, halo);  // as the PETSc path reports it
  rep.residual = std::sqrt(dot(f, r, r)) / bnorm;
  rep.converged = rnorm <= goal;
  rep.reason = rep.converged ? "CONVERGED_RTOL" : "DIVERGED_ITS";
  return rep;  // apply() left P's ghost cells filled
}

}  // namespace floe
