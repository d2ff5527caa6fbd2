// Why the CPU backend of the CUDA build is slower (runs/bench/NOTES.md, 2026-12-15):
// the same stencil loop run through an extended __host__ __device__ lambda and a
// plain one, on the host. Build and run:
//   nvcc -O3 --extended-lambda -Xcompiler=-fopenmp,-march=x86-64-v3 runs/bench/host_lambda.cu -o /tmp/host_lambda && /tmp/host_lambda
#include <chrono>
#include <cstdio>
#include <vector>
template <class F> void pfor(long n, F f) {
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) f(i);
}
int main() {
  long n = 1 << 24;
  std::vector<double> a(n + 2, 1.0), b(n + 2, 0.0);
  double* x = a.data(); double* y = b.data();
  for (int rep = 0; rep < 3; ++rep) {
    auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < 10; ++k) pfor(n, [=] __host__ __device__ (long i) { y[i + 1] = 0.5 * x[i + 1] + 0.25 * (x[i] + x[i + 2]); });
    auto t1 = std::chrono::steady_clock::now();
    for (int k = 0; k < 10; ++k) pfor(n, [=] (long i) { y[i + 1] = 0.5 * x[i + 1] + 0.25 * (x[i] + x[i + 2]); });
    auto t2 = std::chrono::steady_clock::now();
    std::printf("hd lambda %.1f ms, host lambda %.1f ms\n", std::chrono::duration<double, std::milli>(t1 - t0).count() / 10, std::chrono::duration<double, std::milli>(t2 - t1).count() / 10);
  }
}
