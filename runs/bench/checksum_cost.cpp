// The cost of the checksums frames and checkpoints carry (h5::row_checksum): the
// columns of a 10M-particle frame (position, velocity, material, id: 36 bytes a
// particle) hashed on one core, best of 5. Built and run by checksum_cost.sh.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "io/hdf5_io.hpp"

int main(int argc, char** argv) {
  long long n = argc > 1 ? std::atoll(argv[1]) : 10000000;
  std::vector<float> x(3 * n), v(3 * n);
  std::vector<std::int32_t> m(n);
  std::vector<std::int64_t> id(n);
  for (long long i = 0; i < 3 * n; ++i) x[i] = float(i) * 1e-7f, v[i] = float(i % 977) * 1e-3f;
  for (long long i = 0; i < n; ++i) m[i] = int(i % 3), id[i] = i;
  double best = 1e30;
  std::uint64_t sum = 0;
  for (int r = 0; r < 5; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    sum += floe::h5::row_checksum(x.data(), 0, n, 12) + floe::h5::row_checksum(v.data(), 0, n, 12) +
           floe::h5::row_checksum(m.data(), 0, n, 4) + floe::h5::row_checksum(id.data(), 0, n, 8);
    double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    best = s < best ? s : best;
  }
  std::printf("| %lld | %.1f | %.3f | %.2f | %016llx |\n", n, 36e-6 * n, best, 36e-9 * n / best,
              (unsigned long long)sum);
  return 0;
}
