#include "floe/scatter.hpp"

#include <cmath>

namespace floe {

SlabOrder slab_order(const GridView& v, const Vec3f* x, Index n) {
  SlabOrder s;
  s.slabs = (v.ex[2] + 1) / 2;
  std::vector<int> slab(n);
  s.start.assign(s.slabs + 1, 0);
  int first = v.lo[2] - kGhost;
#pragma omp parallel for schedule(static)
  for (Index p = 0; p < n; ++p) {
    int k = int(std::floor(x[p].z / v.h)) - first;
    k = k < 0 ? 0 : (k >= v.ex[2] ? v.ex[2] - 1 : k);
    slab[p] = k / 2;
  }
  for (Index p = 0; p < n; ++p) ++s.start[slab[p] + 1];
  for (int b = 0; b < s.slabs; ++b) s.start[b + 1] += s.start[b];
  std::vector<Index> fill(s.start.begin(), s.start.end() - 1);
  s.order.resize(n);
  for (Index p = 0; p < n; ++p) s.order[fill[slab[p]]++] = p;
  return s;
}

}  // namespace floe
