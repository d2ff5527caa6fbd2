// The V-cycle: down the levels, pre-smoothed and restricted, the coarsest
// smoothed, and up again, prolonged and post-smoothed; across ranks through
// the gathered level, which every rank cycles alike.
#include "solvers/multigrid_levels.hpp"

namespace floe::multigrid {

namespace {

/// The V-cycle's way down through levels [0, to): each level's x from 0,
/// pre-smoothed, its residual restricted to the next.
void descend(const Exec& ex, std::vector<Level>& levels, size_t to) {
  double* x0 = levels[0].x;
  for (size_t l = 0; l < to; ++l) {
    Level& L = levels[l];
    if (l == 0) {
      // z, ghost cells too: the neighbours' start at 0 as well, so the way
      // down's sweeps hold the right ghosts (zero) without an exchange.
      FLOE_FOR(ex, L.unk.size(), i, { x0[i] = 0; });
    } else {
      L.x_store.zero();
    }
    smooth(ex, L, 0, 2 * kSmooth, true);
    restrict_residual(ex, L, levels[l + 1]);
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

}  // namespace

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

}  // namespace floe::multigrid
