#include "solvers/multigrid.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include "solvers/multigrid_levels.hpp"

namespace floe {

using namespace multigrid;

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

MultigridSolver::Impl::Impl(const Exec& e, const GridView& view, const SolverSettings& s,
                            const Decomposition& d)
    : ex(e), v(view), settings(s), comm(d.comm), dec(d) {
  Index count = v.count();
  for (Array<double>* a : {&r, &z, &p, &q, &ap}) {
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
    L.halo = Halo::faces(ex, d, lv, 1);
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

namespace {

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

/// y = A x on the owned unknowns, x's face layer of ghost cells filled first.
/// Across ranks the rows inside the box go while the face round travels; with
/// `floats` it carries x as floats (x's owned values are floats already).
void apply(const Fine& f, const LevelSystem& all, Array<double>& xa, double* y, Halo& halo,
           bool floats = false) {
  const double* x = xa.data();
  if (f.dec->size > 1) {
    if (floats)
      halo.start_faces({HaloField::single(xa)});
    else
      halo.start_faces({xa});
    apply_rows(f.ex, all, x, y, f.inner);
    halo.finish();
    apply_rows(f.ex, all, x, y, f.edge);
    return;
  }
  halo.gather_faces({xa});
  apply_rows(f.ex, all, x, y, f.own);
}

/// r = b - A x on the owned unknowns (q is scratch), without the null space
/// of the closed box (A's columns sum to zero there, so this projects b).
void true_residual(const Fine& f, const LevelSystem& all, const double* b, Array<double>& x,
                   double* q, double* r, bool closed, Halo& halo) {
  apply(f, all, x, q, halo);
  CellList own = f.own;
  FLOE_FOR(f.ex, own.size(), i, {
        Index l = own(i);
        r[l] = b[l] - q[l];
      });
  if (closed) remove_mean(f, r);
}

}  // namespace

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
    L.halo.gather_faces({HaloField::marks(L.unk_all), L.c[0], L.c[1], L.c[2]});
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
///
/// One allreduce an iteration (Chronopoulos & Gear 1989): the product is taken
/// of the preconditioned residual z (w = A z) instead of the direction p, and
/// A p = s follows by the recurrence s = w + beta s, so that every dot product
/// an iteration needs is of vectors known before it, summed in one pass and one
/// allreduce: (r, z) for beta, (p, A p) = (z, w) + 2 beta (z, s) + beta^2
/// (p, A p)_old (A symmetric), and the new residual's norm
/// |r - alpha s|^2 = (r, r) - 2 alpha (r, s) + alpha^2 (s, s), so that the
/// test needs no second sum. Textbook CG takes three (runs/bench/NOTES.md,
/// 2026-12-25). Across ranks z goes rounded to floats, so that the product's
/// round carries floats and every rank's A z is of the same z.
int iterate(MultigridSolver::Impl& m, const Fine& f, const LevelSystem& all, Array<double>& P,
            Halo& halo, bool closed, double goal, double& rnorm) {
  const Exec& ex = m.ex;
  Level& L0 = m.levels[0];
  double *x = P.data(), *rp = m.r.data(), *zp = m.z.data(), *pp = m.p.data(), *wp = m.q.data(),
         *sp = m.ap.data();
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
  bool floats = f.dec->size > 1;
  CellList cells = f.own;
  double rz_old = 0, pAp_old = 0;
  int it = 0;
  for (; rnorm > goal && it < m.settings.max_iterations; ++it) {
    precondition.run();
    if (closed) remove_mean(f, zp);
    if (floats) FLOE_FOR(ex, cells.size(), i, {
        Index l = cells(i);
        zp[l] = double(float(zp[l]));
      });
    apply(f, all, m.z, wp, halo, floats);
    bool first = it == 0;  // p and s hold nothing yet (0 * garbage may be NaN)
    enum { kRZ, kZW, kZS, kRR, kRW, kRS, kWW, kWS, kSS, kDots };
    double local[kDots], d[kDots];
    FLOE_SUMS(ex, cells.size(), kDots, local, i, v, {
      Index l = cells(i);
      double r = rp[l], z = zp[l], w = wp[l], s = first ? 0.0 : sp[l];
      v[kRZ] = r * z, v[kZW] = z * w, v[kZS] = z * s;
      v[kRR] = r * r, v[kRW] = r * w, v[kRS] = r * s;
      v[kWW] = w * w, v[kWS] = w * s, v[kSS] = s * s;
    });
    m.dec.allreduce(local, d, kDots, MPI_SUM);
    double beta = first ? 0.0 : d[kRZ] / rz_old;
    double pAp = d[kZW] + beta * (2 * d[kZS] + beta * pAp_old);
    double alpha = d[kRZ] / pAp;
    double rs = d[kRW] + beta * d[kRS];
    double ss = d[kWW] + beta * (2 * d[kWS] + beta * d[kSS]);
    rz_old = d[kRZ], pAp_old = pAp;
    FLOE_FOR(ex, cells.size(), i, {
      Index l = cells(i);
      pp[l] = first ? zp[l] : zp[l] + beta * pp[l];
      sp[l] = first ? wp[l] : wp[l] + beta * sp[l];
      x[l] += alpha * pp[l];
      rp[l] -= alpha * sp[l];
    });
    // The recurrence's norm, not a sum of the new r: on the order of round-off
    // of (r, r) apart from it, far below any tolerance the test is put to.
    rnorm = std::sqrt(std::max(0.0, d[kRR] - alpha * (2 * rs - alpha * ss)));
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
  CellList cells = f.own;
  if (sys.zero_start) {
    FLOE_FOR(ex, cells.size(), i, { r[cells(i)] = b[cells(i)]; });
    if (closed) remove_mean(f, r);
  } else {
    true_residual(f, all, b, P, q, r, closed, halo);
  }
  FLOE_FOR(ex, v.count(), l, { z[l] = own[l] ? b[l] : 0.0; });
  if (closed) remove_mean(f, z);
  // |b| (projected) and |r| in one allreduce.
  double norms[2], local[2];
  FLOE_SUMS(ex, cells.size(), 2, local, i, n, {
    Index l = cells(i);
    n[0] = z[l] * z[l], n[1] = r[l] * r[l];
  });
  m.dec.allreduce(local, norms, 2, MPI_SUM);
  double bnorm = std::sqrt(norms[0]);
  SolveReport rep;
  if (bnorm == 0) {
    FLOE_FOR(ex, v.count(), l, { x[l] = own[l] ? 0.0 : x[l]; });
    fill_solution_ghosts(sys, P, halo);
    rep.converged = true;
    rep.reason = "zero right-hand side";
    return rep;
  }
  double goal = (sys.rtol > 0 ? sys.rtol : m.settings.rtol) * bnorm, rnorm = std::sqrt(norms[1]);
  rep.iterations = iterate(m, f, all, P, halo, closed, goal, rnorm);
  if (closed) remove_mean(f, x);
  fill_solution_ghosts(sys, P, halo);
  // CG's own residual (its recurrence's, as PETSc's KSP tests it): a true
  // residual would want P's ghosts in doubles, a round of twice the bytes.
  rep.residual = rnorm / bnorm;
  rep.converged = rnorm <= goal;
  rep.reason = rep.converged ? "CONVERGED_RTOL" : "DIVERGED_ITS";
  return rep;
}

}  // namespace floe
