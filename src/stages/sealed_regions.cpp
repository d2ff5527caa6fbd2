// Liquid sealed in by walls and obstacles (a full tank inside the box, water
// in a closed tube), where air lies elsewhere: the density solve's system has
// no value fixed in such a region (no air beside it, no open face), so it is
// singular there, and the region's excess (its particles' volume over its
// cells') cannot leave it: the right-hand side does not sum to 0 over it.
// Unbalanced, the solve diverged or returned shifts of up to 225 cells that
// flung the water through a tube's wall (runs/bench/NOTES.md, 2026-12-24).
// Each such region's mean is taken out of its right-hand side, as the closed
// box's is: what stays is solvable, its solution fixed up to a constant per
// region, which shifts nothing.
//
// Regions are found on the host: a union-find of each rank's liquid cells
// joined across faces no mesh shuts, each root labelled by the least global
// index of its cells, or -1 once any cell of it has air beside it; the labels
// then cross the ranks' boundaries through the halo until no rank's change
// (least wins, so -1 spreads to every part of a region that reaches air).
#include <algorithm>
#include <cstdlib>
#include <limits>
#include <map>
#include <numeric>
#include <vector>

#include "backend/for_each.hpp"
#include "stages/projection.hpp"
#include "state/simulation.hpp"

namespace floe {

namespace {

constexpr long long kSearchEvery = 8;

struct Roots {
  std::vector<Index> up;
  explicit Roots(Index n) : up(n) { std::iota(up.begin(), up.end(), Index(0)); }
  Index find(Index a) {
    while (up[a] != a) a = up[a] = up[up[a]];
    return a;
  }
  void unite(Index a, Index b) {
    a = find(a), b = find(b);
    if (a != b) up[std::max(a, b)] = std::min(a, b);
  }
};

}  // namespace

bool may_seal(const Scene& scene) {
  // The box's walls alone seal only a box the liquid fills (the closed solve).
  return !scene.obstacles.empty() || !scene.colliders.empty();
}

void balance_sealed_regions(Simulation& sim) {
  MacGrid& g = sim.grid;
  const Decomposition& dec = sim.dec;
  const GridView v = g.view;
  const Index n = v.count();
  // Where none was found, the search waits kSearchEvery steps: a region seals
  // rarely (a lid that closes), and the search is host work (every step,
  // +0.4-0.6 ms of the tap's 20 ms a step on 2 CPU cores; on an H200, a cell
  // byte across PCIe and the host's loop, +0.3-0.6 ms of flow.sh's 2.3-4.6 ms
  // steps, every 8 steps within the noise of once:
  // runs/bench/results/seal_search_NVIDIA_H200_cuda.md). Where one was, every
  // step balances it. A new grid (a re-cut, a restart) searches at once.
  // FLOE_SEAL_EVERY sets the wait (for measuring it), read once.
  static const long long every = [] {
    const char* e = std::getenv("FLOE_SEAL_EVERY");
    return e ? std::atoll(e) : kSearchEvery;
  }();
  if (!g.sealed && sim.step - g.seal_searched < every) return;
  g.seal_searched = sim.step;
  g.sealed = false;
  // One byte a cell, all the host reads: 1 liquid, 2 air, and bit 2 + a where
  // a mesh shuts the face to the low neighbour along a.
  if (g.seal_marks.size() != n) g.seal_marks = Array<char>(sim.exec, n);
  {
    char* out = g.seal_marks.data();
    const int* cell = g.cell.data();
    const double* o0 = g.open[0].size() > 0 ? g.open[0].data() : nullptr;
    const double* o1 = o0 ? g.open[1].data() : nullptr;
    const double* o2 = o0 ? g.open[2].data() : nullptr;
    FLOE_FOR(sim.exec, n, l, {
      int m = cell[l] == kLiquid ? 1 : cell[l] == kAir ? 2 : 0;
      if (o0) m |= (o0[l] == 0 ? 4 : 0) | (o1[l] == 0 ? 8 : 0) | (o2[l] == 0 ? 16 : 0);
      out[l] = char(m);
    });
  }
  std::vector<char> mark = g.seal_marks.to_host();
  auto liquid = [&](Index l) { return (mark[l] & 3) == 1; };
  auto air = [&](Index l) { return (mark[l] & 3) == 2; };
  // The face between cell l and l - stride(a) lets the liquid through.
  auto through = [&](int a, Index l) { return (mark[l] & (4 << a)) == 0; };
  // The owned cells, in order.
  std::vector<Index> own;
  own.reserve(size_t(v.owned_count()));
  for (int k = v.lo[2]; k < v.hi[2]; ++k)
    for (int j = v.lo[1]; j < v.hi[1]; ++j)
      for (Index l = v.idx(v.lo[0], j, k), e = l + (v.hi[0] - v.lo[0]); l < e; ++l)
        if (liquid(l)) own.push_back(l);
  double some = own.empty() ? 0.0 : 1.0, any_liquid = 0;  // every rank, or none, goes on
  dec.allreduce(&some, &any_liquid, 1, MPI_MAX);
  if (any_liquid == 0) return;
  // The union-find runs over the owned liquid cells' places in `own`.
  const Index N = Index(own.size());
  std::vector<int> at(n, -1);
  for (Index q = 0; q < N; ++q) at[own[q]] = int(q);
  Roots roots(N);
  for (Index q = 0; q < N; ++q)
    for (int a = 0; a < 3; ++a) {
      Index l = own[q], m = l - v.stride(a);
      if (at[m] >= 0 && through(a, l)) roots.unite(q, at[m]);
    }
  // label: the least global index, or -1 where air is beside the region.
  const double kNone = std::numeric_limits<double>::max();
  std::vector<double> label(N, kNone);
  for (Index q = 0; q < N; ++q) {
    Index l = own[q];
    int i, j, k;
    v.ijk(l, i, j, k);
    double id = double(i) + double(v.n[0]) * (double(j) + double(v.n[1]) * double(k));
    bool open = false;
    for (int a = 0; a < 3 && !open; ++a) {
      Index lo = l - v.stride(a), hi = l + v.stride(a);
      open = (air(lo) && through(a, l)) || (air(hi) && through(a, hi));
    }
    Index r = roots.find(q);
    label[r] = std::min(label[r], open ? -1.0 : id);
  }
  // Across the ranks: each owned cell's root label to the neighbours' ghosts,
  // through the density solve's potential (zeroed after this, before its solve).
  if (dec.size > 1) {
    Array<double>& field = g.potential;
    for (int round = 0; round < 64; ++round) {
      std::vector<double> out(n, kNone);
      for (Index q = 0; q < N; ++q) out[own[q]] = label[roots.find(q)];
      field.from_host(out);
      sim.halo.gather({HaloField::at_centres(field)});
      std::vector<double> in = field.to_host();
      double changed = 0;
      for (Index q = 0; q < N; ++q) {
        Index l = own[q], r = roots.find(q);
        for (int a = 0; a < 3; ++a)
          for (Index m : {l - v.stride(a), l + v.stride(a)}) {
            if (at[m] >= 0 || !liquid(m) || !through(a, std::max(l, m))) continue;
            if (in[m] < label[r]) label[r] = in[m], changed = 1;
          }
      }
      double any = 0;
      dec.allreduce(&changed, &any, 1, MPI_MAX);
      if (any == 0) break;
    }
  }
  // Each sealed region's sum and cell count over all ranks.
  double sealed_mine = 0, sealed = 0;
  for (Index q = 0; q < N; ++q)
    if (label[roots.find(q)] >= 0) sealed_mine = 1;
  dec.allreduce(&sealed_mine, &sealed, 1, MPI_MAX);
  if (sealed == 0) return;  // the usual case: every region reaches air
  g.sealed = true;
  std::vector<double> rhs = g.rhs.to_host();
  std::map<double, std::pair<double, double>> local;
  for (Index q = 0; q < N; ++q) {
    double lab = label[roots.find(q)];
    if (lab < 0) continue;
    auto& s = local[lab];
    s.first += rhs[own[q]], s.second += 1;
  }
  double k_mine = double(local.size()), k = 0;
  dec.allreduce(&k_mine, &k, 1, MPI_MAX);
  int K = int(k);
  std::vector<double> table(size_t(dec.size) * K * 3, 0.0), all(table.size(), 0.0);
  int e = 0;
  for (const auto& [lab, s] : local) {
    double* row = &table[(size_t(dec.rank) * K + e++) * 3];
    row[0] = lab + 1, row[1] = s.first, row[2] = s.second;  // 0: an empty row
  }
  dec.allreduce(table.data(), all.data(), int(all.size()), MPI_SUM);
  std::map<double, std::pair<double, double>> total;
  for (size_t r = 0; r < all.size(); r += 3)
    if (all[r] > 0) {
      auto& s = total[all[r] - 1];
      s.first += all[r + 1], s.second += all[r + 2];
    }
  for (Index q = 0; q < N; ++q) {
    double lab = label[roots.find(q)];
    if (lab >= 0) rhs[own[q]] -= total[lab].first / total[lab].second;
  }
  g.rhs.from_host(rhs);
}

}  // namespace floe
