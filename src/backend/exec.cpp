// The backend selection, synchronisation, launch checks and reduction
// scratch declared in src/backend/exec.hpp.
#include <atomic>
#include <cstring>
#include <stdexcept>
#include <string>

#include "backend/exec.hpp"

#include "backend/cuda_check.hpp"

namespace floe {

bool cuda_available() {
#if defined(FLOE_HAVE_CUDA)
  int n = 0;
  if (cudaGetDeviceCount(&n) != cudaSuccess) {
    cudaGetLastError();
    return false;
  }
  return n > 0;
#else
  return false;
#endif
}

Exec make_exec(const std::string& name, int local_rank) {
  Exec ex;
  if (name == "cpu") return ex;
  if (name != "cuda" && name != "auto")
    throw std::invalid_argument("unknown backend '" + name + "' (expected cpu, cuda or auto)");
  if (!cuda_available()) {
    if (name == "cuda")
      throw std::runtime_error(
          "--backend cuda: this build has no CUDA backend or no GPU is visible");
    return ex;
  }
#if defined(FLOE_HAVE_CUDA)
  int n = 0;
  check(cudaGetDeviceCount(&n), "cudaGetDeviceCount");
  ex.backend = Backend::cuda;
  ex.device = local_rank % n;  // one GPU per rank on a node
  check(cudaSetDevice(ex.device), "cudaSetDevice");
#endif
  return ex;
}

std::array<unsigned char, 16> device_uuid(const Exec& ex) {
  std::array<unsigned char, 16> id{};
#if defined(FLOE_HAVE_CUDA)
  if (ex.on_device()) {
    cudaDeviceProp p;
    check(cudaGetDeviceProperties(&p, ex.device), "cudaGetDeviceProperties");
    std::memcpy(id.data(), p.uuid.bytes, id.size());
  }
#else
  (void)ex;
#endif
  return id;
}

std::string backend_name(Backend b) {
  return b == Backend::cuda ? "cuda" : "cpu";
}

void synchronize(const Exec& ex) {
#if defined(FLOE_HAVE_CUDA)
  if (ex.on_device()) check(cudaDeviceSynchronize(), "cudaDeviceSynchronize");
#endif
}

void check_launch(const char* what) {
#if defined(FLOE_HAVE_CUDA)
  check(cudaGetLastError(), what);
#endif
}

#if defined(__CUDACC__)
namespace {
__global__ void write_flag(volatile std::uint64_t* flag, std::uint64_t seq) {
  __threadfence_system();  // the work before it reaches the host first
  *flag = seq;
}
__global__ void await_flag(const volatile std::uint64_t* flag, std::uint64_t seq) {
  while (*flag < seq) {
  }
  __threadfence_system();
}
}  // namespace

void signal_host(const Exec&, volatile std::uint64_t* flag, std::uint64_t seq) {
  write_flag<<<1, 1, 0, detail::launch_stream()>>>(flag, seq);
  check_launch("signal_host");
}

void wait_for_host(const Exec&, const volatile std::uint64_t* flag, std::uint64_t seq) {
  await_flag<<<1, 1, 0, detail::launch_stream()>>>(flag, seq);
  check_launch("wait_for_host");
}

void wait_for_stream(const Exec&, const volatile std::uint64_t* flag, std::uint64_t seq) {
  // Spin: the round's latency is what this saves. Now and then ask the stream
  // whether its work failed, so that a fault ends the run instead of the wait.
  for (unsigned spins = 1; *flag < seq; ++spins)
    if (spins % 4096 == 0) {
      cudaError_t e = cudaStreamQuery(detail::launch_stream());
      if (e != cudaSuccess && e != cudaErrorNotReady) check(e, "wait_for_stream");
    }
  std::atomic_thread_fence(std::memory_order_acquire);
}
#else
void signal_host(const Exec&, volatile std::uint64_t*, std::uint64_t) {
  throw std::logic_error("signal_host: a device signal in a build without CUDA");
}
void wait_for_host(const Exec&, const volatile std::uint64_t*, std::uint64_t) {
  throw std::logic_error("wait_for_host: a device signal in a build without CUDA");
}
void wait_for_stream(const Exec&, const volatile std::uint64_t*, std::uint64_t) {
  throw std::logic_error("wait_for_stream: a device signal in a build without CUDA");
}
#endif

void signal_stream(volatile std::uint64_t* flag, std::uint64_t seq) {
  std::atomic_thread_fence(std::memory_order_release);  // MPI's writes before the number
  *flag = seq;
}

#if defined(__CUDACC__)
namespace detail {
double* reduce_scratch() {
  static double* p = nullptr;
  if (!p) check(cudaMalloc(&p, 1024 * kMaxSums * sizeof(double)), "cudaMalloc(reduce)");
  return p;
}
void finish_sums(double* partial, int blocks, int k, double* out) {
  std::vector<double> h(size_t(blocks) * k);
  check(cudaMemcpy(h.data(), partial, h.size() * sizeof(double), cudaMemcpyDeviceToHost),
        "reduce_sums copy");
  for (int j = 0; j < k; ++j) {
    out[j] = 0.0;
    for (int b = 0; b < blocks; ++b) out[j] += h[size_t(j) * blocks + b];
  }
}
double finish_reduce(double* partial, int blocks, int op) {
  double h[1024];
  check(cudaMemcpy(h, partial, blocks * sizeof(double), cudaMemcpyDeviceToHost), "reduce copy");
  double v = op == 0 ? 0.0 : -1e300;
  for (int b = 0; b < blocks; ++b) v = op == 0 ? v + h[b] : (h[b] > v ? h[b] : v);
  return v;
}
}  // namespace detail
#endif

}  // namespace floe
