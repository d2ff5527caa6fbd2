#include "floe/scan.hpp"

#include <vector>

#if defined(__CUDACC__)
#include <cub/device/device_scan.cuh>
#endif

namespace floe {

Index exclusive_scan(const Exec& ex, Array<int>& a) {
  Index n = a.size();
  if (n == 0) return 0;
#if defined(__CUDACC__)
  if (ex.on_device()) {
    int last = 0;
    memory::copy(&last, false, a.data() + n - 1, true, sizeof(int));
    Array<int> out(ex, n);
    size_t bytes = 0;
    cub::DeviceScan::ExclusiveSum(nullptr, bytes, a.data(), out.data(), int(n));
    Array<char> scratch(ex, Index(bytes));
    cub::DeviceScan::ExclusiveSum(scratch.data(), bytes, a.data(), out.data(), int(n));
    check_launch("exclusive_scan");
    a.swap(out);
    int before_last = 0;
    memory::copy(&before_last, false, a.data() + n - 1, true, sizeof(int));
    return Index(before_last) + last;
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
