// Particles in cell order, every few steps: neighbours in memory are
// neighbours on the grid, so the transfers read and write the same cache lines,
// and on the GPU a block's particles splat into a small box of the grid
// (src/kernels/scatter.hpp). The cells are ordered by bricks of 4^3, so that a
// block's 256 particles (about 32 cells) make a box about 6 x 6 x 4 samples
// instead of a 35 x 3 x 3 run along a row that breaks at each row's end.
#include <vector>

#if defined(__CUDACC__)
#include <cub/device/device_radix_sort.cuh>
#endif

#include "kernels/scatter.hpp"
#include "backend/for_each.hpp"
#include "stages/stages.hpp"
#include "kernels/transfer_k.hpp"

namespace floe {

namespace {

// Particles move at most a cell or so per step (CFL 1): every 8 steps keeps
// them close to order for a sort's cost spread over 8 steps.
constexpr int kSortEvery = 8;
constexpr int kBrick = 4;
constexpr int kBrickCells = kBrick * kBrick * kBrick;

/// Bricks of the extent along each axis.
FLOE_HD inline int bricks(const GridView& v, int a) {
  return (v.ex[a] + kBrick - 1) / kBrick;
}

/// The sort key of a cell (global indices): its brick, then its place in it.
FLOE_HD inline int brick_key(const GridView& v, const int c[3]) {
  int l[3] = {v.local(0, c[0]), v.local(1, c[1]), v.local(2, c[2])};
  int brick = ((l[2] / kBrick) * bricks(v, 1) + l[1] / kBrick) * bricks(v, 0) + l[0] / kBrick;
  int in = ((l[2] % kBrick) * kBrick + l[1] % kBrick) * kBrick + l[0] % kBrick;
  return brick * kBrickCells + in;
}

/// The permutation that sorts `key` (stable, keys in [0, keys_end)): a radix sort
/// on the GPU, a counting sort on the host.
void sort_by_key(const Exec& ex, Array<int>& key, Index keys_end, Array<Index>& order) {
  Index n = key.size();
  order = Array<Index>(ex, n);
  Index* o = order.data();
#if defined(__CUDACC__)
  if (ex.on_device()) {
    // Double-buffered: CUB sorts back and forth between the two buffers of
    // keys and of values, and needs only its histograms as scratch (the
    // copying variant wants another set of keys and values, 12 bytes per
    // particle at the step's memory peak).
    Array<Index> iota(ex, n);
    Index* io = iota.data();
    FLOE_FOR(ex, n, i, { io[i] = i; });
    Array<int> spare(ex, n);
    cub::DoubleBuffer<int> keys(key.data(), spare.data());
    cub::DoubleBuffer<Index> values(io, o);
    int bits = 1;
    while ((Index(1) << bits) < keys_end) ++bits;
    size_t bytes = 0;
    cub::DeviceRadixSort::SortPairs(nullptr, bytes, keys, values, n, 0, bits);
    Array<char> scratch(ex, Index(bytes));
    cub::DeviceRadixSort::SortPairs(scratch.data(), bytes, keys, values, n, 0, bits);
    check_launch("sort_particles");
    if (values.Current() != o) order.swap(iota);
    return;
  }
#endif
  std::vector<Index> start;
  counting_sort(key.data(), n, keys_end, start, o);
}

}  // namespace

void sort_particles(Simulation& sim, double) {
  if (sim.step % kSortEvery != 0) return;
  GridView v = sim.grid.view;
  Index n = sim.particles.size();
  Array<int> key(sim.exec, n);
  int* k = key.data();
  const ParticleView P = sim.particles.view();
  FLOE_FOR(sim.exec, n, p, {
    Stencil s = stencil(v, P.x[p].x, P.x[p].y, P.x[p].z, 0.0, 0.0, 0.0);
    k[p] = brick_key(v, s.b);
  });
  Array<Index> order;
  Index keys = Index(bricks(v, 0)) * bricks(v, 1) * bricks(v, 2) * kBrickCells;
  sort_by_key(sim.exec, key, keys, order);
  key = Array<int>();  // freed before the columns are permuted
  select_particles(sim.exec, sim.particles, order);
}

}  // namespace floe
