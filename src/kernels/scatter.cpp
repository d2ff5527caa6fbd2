#include "kernels/scatter.hpp"

#include <cmath>

namespace floe {

void counting_sort(const int* key, Index n, Index buckets, std::vector<Index>& start,
                   Index* order) {
  start.assign(buckets + 1, 0);
  for (Index p = 0; p < n; ++p) ++start[key[p] + 1];
  for (Index b = 0; b < buckets; ++b) start[b + 1] += start[b];
  std::vector<Index> fill(start.begin(), start.end() - 1);
  for (Index p = 0; p < n; ++p) order[fill[key[p]]++] = p;
}

SlabOrder slab_order(const GridView& v, const Vec3f* x, Index n) {
  SlabOrder s;
  s.slabs = (v.ex[2] + 1) / 2;
  std::vector<int> slab(n);
  int first = v.lo[2] - kGhost;
#pragma omp parallel for schedule(static)
  for (Index p = 0; p < n; ++p) {
    int k = int(std::floor(x[p].z / v.h)) - first;
    k = k < 0 ? 0 : (k >= v.ex[2] ? v.ex[2] - 1 : k);
    slab[p] = k / 2;
  }
  s.order.resize(n);
  counting_sort(slab.data(), n, s.slabs, s.start, s.order.data());
  return s;
}

}  // namespace floe
