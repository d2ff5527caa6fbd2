// Particle-to-grid scatter in parallel. On the cuda backend every particle is a
// thread and adds to the grid with atomics. On the cpu backend atomics cost
// more than the arithmetic (p2g ran 4x slower with them on 2 cores), so the
// particles are bucketed by slabs two cells thick along z: a particle in cell
// layer k writes layers k-1..k+1 only, so slabs s and s+2 never touch the same
// face, and the even slabs, then the odd ones, run in parallel with plain adds.
#pragma once
#include <vector>

#include "floe/array.hpp"
#include "floe/exec.hpp"
#include "floe/grid.hpp"

namespace floe {

/// \brief This rank's particles grouped by z slab: slab s holds
/// order[start[s] .. start[s+1]).
struct SlabOrder {
  int slabs = 0;
  std::vector<Index> start, order;
};

/// \brief Buckets particles (host positions) by slabs of two cell layers of the
/// grid's extent.
SlabOrder slab_order(const GridView& v, const Vec3f* x, Index n);

/// \brief Stable counting sort on the host: order lists [0, n) by key (each in
/// [0, buckets)); start[b] is where bucket b begins (buckets + 1 entries).
void counting_sort(const int* key, Index n, Index buckets, std::vector<Index>& start, Index* order);

/// \brief True where a scatter kernel must add with atomics (see scatter_particles).
inline bool scatter_needs_atomics(const Exec& ex) {
  return ex.on_device();
}

/// \brief Runs f(p) for every particle p so that no two concurrent calls write
/// the same grid sample when scatter_needs_atomics(ex) is false.
template <class F>
void scatter_particles(const Exec& ex, const GridView& v, const Array<Vec3f>& x, F f) {
  if (scatter_needs_atomics(ex)) {
    parallel_for(ex, x.size(), f);
    return;
  }
  SlabOrder s = slab_order(v, x.data(), x.size());
  for (int colour = 0; colour < 2; ++colour) {
#pragma omp parallel for schedule(dynamic, 1)
    for (int slab = colour; slab < s.slabs; slab += 2)
      for (Index q = s.start[slab]; q < s.start[slab + 1]; ++q) f(s.order[q]);
  }
}

}  // namespace floe
