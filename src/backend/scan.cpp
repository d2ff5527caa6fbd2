#include "backend/scan.hpp"

#if defined(__CUDACC__)
#include <cub/device/device_scan.cuh>
#endif

namespace floe {

Index exclusive_scan(const Exec& ex, Array<int>& a) {
  Index n = a.size();
  if (n == 0) return 0;
#if defined(__CUDACC__)
  if (ex.on_device()) {
    Array<int> out(ex, n + 1);  // out[n]: the total, read back in one copy
    size_t bytes = 0;
    cub::DeviceScan::ExclusiveSum(nullptr, bytes, a.data(), out.data(), int(n));
    Array<char> scratch(ex, Index(bytes));
    cub::DeviceScan::ExclusiveSum(scratch.data(), bytes, a.data(), out.data(), int(n));
    check_launch("exclusive_scan");
    const int* in = a.data();
    int* o = out.data();
    parallel_for(
        ex, 1, FLOE_LAMBDA(Index) { o[n] = o[n - 1] + in[n - 1]; });
    int total = 0;
    memory::copy(&total, false, o + n, true, sizeof(int));
    out.resize(n);
    a.swap(out);
    return total;
  }
#endif
  int* p = a.data();
  int run = 0;
  for (Index i = 0; i < n; ++i) {
    int k = p[i];
    p[i] = run;
    run += k;
  }
  return run;
}

}  // namespace floe
