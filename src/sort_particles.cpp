// Particles in cell order, every few steps: neighbours in memory are
// neighbours on the grid, so the transfers read and write the same cache lines
// (and on the GPU the same sectors, with fewer colliding atomics).
#include <vector>

#if defined(__CUDACC__)
#include <cub/device/device_radix_sort.cuh>
#endif

#include "floe/scatter.hpp"
#include "floe/stages.hpp"
#include "kernels/transfer_k.hpp"

namespace floe {

namespace {

// Particles move at most a cell or so per step (CFL 1): every 8 steps keeps
// them close to order for a sort's cost spread over 8 steps.
constexpr int kSortEvery = 8;

/// The permutation that sorts `key` (stable): a radix sort on the GPU, a
/// counting sort over the cells on the host.
void sort_by_key(const Exec& ex, Array<int>& key, Index cells, Array<Index>& order) {
  Index n = key.size();
  order = Array<Index>(ex, n);
  Index* o = order.data();
#if defined(__CUDACC__)
  if (ex.on_device()) {
    Array<Index> iota(ex, n);
    Index* io = iota.data();
    parallel_for(
        ex, n, FLOE_LAMBDA(Index i) { io[i] = i; });
    Array<int> sorted(ex, n);
    int bits = 1;
    while ((Index(1) << bits) < cells) ++bits;
    size_t bytes = 0;
    cub::DeviceRadixSort::SortPairs(nullptr, bytes, key.data(), sorted.data(), io, o, n, 0, bits);
    Array<char> scratch(ex, Index(bytes));
    cub::DeviceRadixSort::SortPairs(scratch.data(), bytes, key.data(), sorted.data(), io, o, n, 0,
                                    bits);
    check_launch("sort_particles");
    return;
  }
#endif
  std::vector<Index> start;
  counting_sort(key.data(), n, cells, start, o);
}

}  // namespace

void sort_particles(Simulation& sim, double) {
  if (sim.step % kSortEvery != 0) return;
  GridView v = sim.grid.view;
  Index n = sim.particles.size();
  Array<int> key(sim.exec, n);
  int* k = key.data();
  const Vec3f* x = sim.particles.x.data();
  parallel_for(
      sim.exec, n, FLOE_LAMBDA(Index p) {
        Stencil s = stencil(v, x[p].x, x[p].y, x[p].z, 0.0, 0.0, 0.0);
        k[p] = int(s.base);
      });
  Array<Index> order;
  sort_by_key(sim.exec, key, v.count(), order);
  key = Array<int>();  // freed before the columns are permuted
  select_particles(sim.exec, sim.particles, order);
}

}  // namespace floe
