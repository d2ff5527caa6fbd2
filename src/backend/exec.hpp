// Backends: kernels are written once as FLOE_HD functions and launched through
// parallel_for, which is a CUDA grid on the cuda backend and an OpenMP loop on
// the cpu backend. A source file that launches kernels is compiled by nvcc when
// the CUDA backend is built, so the same text serves both.
#pragma once
#include <omp.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#if defined(__CUDACC__)
#include <cooperative_groups.h>
#include <cooperative_groups/reduce.h>
#define FLOE_HD __host__ __device__
#else
#define FLOE_HD
#endif
/// A lambda usable as a kernel body on both backends.
#define FLOE_LAMBDA [=] FLOE_HD

namespace floe {

using Index = std::int64_t;

enum class Backend { cpu, cuda };

/// \brief Where kernels run: the backend, and the device of this rank.
struct Exec {
  Backend backend = Backend::cpu;
  int device = 0;
  bool on_device() const { return backend == Backend::cuda; }
};

/// \brief True when this build has the CUDA backend and a GPU is visible.
bool cuda_available();
/// \brief Makes an Exec for a backend name ("cpu", "cuda", "auto"); binds the GPU by local rank.
Exec make_exec(const std::string& name, int local_rank);
/// \brief Waits for all queued device work (no-op on the cpu backend).
void synchronize(const Exec& ex);
/// \brief Throws with the CUDA error text if the last launch failed.
void check_launch(const char* what);

/// Signals between the host and the work queued on the launch stream, through
/// numbers in pinned memory, for a halo round that never synchronizes the
/// device (Halo): the stream tells the host its pack is out, the host tells the
/// stream the received bytes are in, and the unpack queued behind the wait runs
/// without a launch after MPI. The numbers only grow (one per round).
/// \brief Queues a write of `seq` to *flag after the work queued before it.
void signal_host(const Exec& ex, volatile std::uint64_t* flag, std::uint64_t seq);
/// \brief Queues a wait until *flag >= seq: the work queued after it waits too.
void wait_for_host(const Exec& ex, const volatile std::uint64_t* flag, std::uint64_t seq);
/// \brief Waits here until *flag >= seq (signal_host's write), throwing the
/// device's error if its work fails meanwhile.
void wait_for_stream(const Exec& ex, const volatile std::uint64_t* flag, std::uint64_t seq);
/// \brief Writes `seq` to *flag after this thread's earlier writes (what wait_for_host waits on).
void signal_stream(volatile std::uint64_t* flag, std::uint64_t seq);

std::string backend_name(Backend b);

/// \brief The bound GPU's UUID (16 bytes; zeros on the cpu backend): ranks
/// that share a GPU see the same one, whatever each one's device numbering.
std::array<unsigned char, 16> device_uuid(const Exec& ex);

#if defined(__CUDACC__)
namespace detail {
/// The stream kernels are launched on: the default stream, or the stream a
/// Replay is recording.
cudaStream_t launch_stream();
template <class F>
__global__ void for_kernel(Index n, F f) {
  Index i = Index(blockIdx.x) * blockDim.x + threadIdx.x;
  if (i < n) f(i);
}
template <class F>
__global__ void stepped_kernel(Index n, int steps, F f) {
  for (int s = 0; s < steps; ++s) {
    for (Index i = threadIdx.x; i < n; i += blockDim.x) f(s, i);
    __syncthreads();
  }
}
template <class F>
__global__ void reduce_kernel(Index n, F f, int op, double* partial) {
  __shared__ double s[256];
  double v = op == 0 ? 0.0 : -1e300;
  for (Index i = Index(blockIdx.x) * blockDim.x + threadIdx.x; i < n;
       i += Index(gridDim.x) * blockDim.x) {
    double x = f(i);
    v = op == 0 ? v + x : (x > v ? x : v);
  }
  s[threadIdx.x] = v;
  __syncthreads();
  for (int w = blockDim.x / 2; w > 0; w /= 2) {
    if (threadIdx.x < w) {
      double o = s[threadIdx.x + w];
      s[threadIdx.x] = op == 0 ? s[threadIdx.x] + o : (o > s[threadIdx.x] ? o : s[threadIdx.x]);
    }
    __syncthreads();
  }
  if (threadIdx.x == 0) partial[blockIdx.x] = s[0];
}
double finish_reduce(double* partial, int blocks, int op);
double* reduce_scratch();
/// reduce_sums' kernel: K sums at once, each block's K partial sums to
/// partial[k * gridDim.x + block].
template <int K, class F>
__global__ void sums_kernel(Index n, F f, double* partial) {
  __shared__ double s[K][256];
  double v[K];
  for (int k = 0; k < K; ++k) v[k] = 0.0;
  for (Index i = Index(blockIdx.x) * blockDim.x + threadIdx.x; i < n;
       i += Index(gridDim.x) * blockDim.x) {
    double t[K];
    f(i, t);
    for (int k = 0; k < K; ++k) v[k] += t[k];
  }
  for (int k = 0; k < K; ++k) s[k][threadIdx.x] = v[k];
  __syncthreads();
  for (int w = blockDim.x / 2; w > 0; w /= 2) {
    if (threadIdx.x < w)
      for (int k = 0; k < K; ++k) s[k][threadIdx.x] += s[k][threadIdx.x + w];
    __syncthreads();
  }
  if (threadIdx.x == 0)
    for (int k = 0; k < K; ++k) partial[k * gridDim.x + blockIdx.x] = s[k][0];
}
/// Adds each of the k sums' block partials (one copy back for all k).
void finish_sums(double* partial, int blocks, int k, double* out);
/// The most sums one reduce_sums takes (its scratch holds 1024 blocks of each).
constexpr int kMaxSums = 16;
}  // namespace detail
#endif

/// Below this many iterations a cpu loop runs on one thread: waking the team
/// costs more than the work (the coarse multigrid levels, per-body tables).
constexpr Index kParallelFrom = 4096;

/// \brief The CPU backend's loop of parallel_for.
template <class F>
void host_for(Index n, F f) {
#pragma omp parallel for schedule(static) if (n >= kParallelFrom)
  for (Index i = 0; i < n; ++i) f(i);
}

/// \brief The CPU backend's sum of reduce_sum.
template <class F>
double host_sum(Index n, F f) {
  double v = 0;
#pragma omp parallel for reduction(+ : v) schedule(static) if (n >= kParallelFrom)
  for (Index i = 0; i < n; ++i) v += f(i);
  return v;
}

/// \brief The CPU backend's keyed sums (sum_by_key's, and reduce_sums' with one
/// key): out[key(i) * K + k] += the k-th value f(i, v) fills (a negative key
/// skips i), each thread's sums added in thread order (the same result at a
/// given thread count); one thread where `parallel` is off.
template <int K, class Key, class F>
void host_sums_by_key(Index n, int keys, Key key, F f, double* out, bool parallel) {
  Index width = Index(keys) * K;
  std::vector<double> part;
#pragma omp parallel if (parallel)
  {
#pragma omp single
    part.assign(width * omp_get_num_threads(), 0.0);
    double* mine = part.data() + width * omp_get_thread_num();
#pragma omp for schedule(static)
    for (Index i = 0; i < n; ++i) {
      int b = key(i);
      if (b < 0) continue;
      double v[K];
      f(i, v);
      for (int k = 0; k < K; ++k) mine[Index(b) * K + k] += v[k];
    }
  }
  for (Index t = 0; t < Index(part.size()); t += width)
    for (Index j = 0; j < width; ++j) out[j] += part[t + j];
}

/// \brief The CPU backend's sums of reduce_sums.
template <int K, class F>
void host_sums(Index n, F f, double* out) {
  for (int k = 0; k < K; ++k) out[k] = 0.0;
  host_sums_by_key<K>(n, 1, [](Index) { return 0; }, f, out, n >= kParallelFrom);
}

/// \brief The CPU backend's max of reduce_max (-1e300 when n == 0).
template <class F>
double host_max(Index n, F f) {
  double v = -1e300;
#pragma omp parallel for reduction(max : v) schedule(static) if (n >= kParallelFrom)
  for (Index i = 0; i < n; ++i) {
    double x = f(i);
    v = x > v ? x : v;
  }
  return v;
}

/// \brief Runs f(i) for i in [0, n) on the backend of ex.
template <class F>
void parallel_for(const Exec& ex, Index n, F f) {
  if (n <= 0) return;
#if defined(__CUDACC__)
  if (ex.on_device()) {
    const int block = 256;
    unsigned grid = unsigned((n + block - 1) / block);
    detail::for_kernel<<<grid, block, 0, detail::launch_stream()>>>(n, f);
    check_launch("parallel_for");
    return;
  }
#else
  if (ex.on_device()) throw std::logic_error("parallel_for: cuda launch from a host-only file");
#endif
  host_for(n, f);
}

/// \brief Runs f(s, i) for s = 0 .. steps - 1 in order and i in [0, n), every
/// i of step s before any of step s + 1. For small n (the coarse multigrid
/// levels): one block of threads does all steps in one launch on the GPU, one
/// thread on the CPU, where a launch or a parallel region per step would cost
/// more than the work.
template <class F>
void stepped_for(const Exec& ex, Index n, int steps, F f) {
  if (n <= 0 || steps <= 0) return;
#if defined(__CUDACC__)
  if (ex.on_device()) {
    detail::stepped_kernel<<<1, 1024, 0, detail::launch_stream()>>>(n, steps, f);
    check_launch("stepped_for");
    return;
  }
#else
  if (ex.on_device()) throw std::logic_error("stepped_for: cuda launch from a host-only file");
#endif
  for (int s = 0; s < steps; ++s)
    for (Index i = 0; i < n; ++i) f(s, i);
}

/// \brief A fixed sequence of launches (no copies, allocations or MPI in it),
/// made once and run many times. On the GPU it is recorded as a CUDA graph and
/// each run is one launch: a V-cycle's coarse levels are kernels shorter than
/// their launches. On the CPU, or when recording is off or fails, run() calls
/// the work again.
class Replay {
 public:
  Replay(const Exec& ex, std::function<void()> work, bool record);
  ~Replay();
  Replay(const Replay&) = delete;
  Replay& operator=(const Replay&) = delete;
  void run();

 private:
  std::function<void()> work_;
  void* graph_ = nullptr;  // the instantiated cudaGraphExec_t
};

namespace detail {
template <class F>
double reduce(const Exec& ex, Index n, F f, int op) {
  if (n <= 0) return op == 0 ? 0.0 : -1e300;
#if defined(__CUDACC__)
  if (ex.on_device()) {
    const int block = 256;
    Index want = (n + block - 1) / block;
    int blocks = int(want < 1024 ? want : 1024);
    double* partial = reduce_scratch();
    reduce_kernel<<<blocks, block>>>(n, f, op, partial);
    check_launch("reduce");
    return finish_reduce(partial, blocks, op);
  }
#else
  if (ex.on_device()) throw std::logic_error("reduce: cuda launch from a host-only file");
#endif
  return op == 0 ? host_sum(n, f) : host_max(n, f);
}
}  // namespace detail

/// \brief Sum of f(i) over [0, n), in double, on this rank only.
template <class F>
double reduce_sum(const Exec& ex, Index n, F f) {
  return detail::reduce(ex, n, f, 0);
}
/// \brief out[k] = the sum over [0, n) of the k-th of the K values f(i, v)
/// writes to v, on this rank only: several sums in one pass over the data and,
/// on the GPU, one launch and one copy back (CG's dot products of an iteration,
/// which one allreduce then sums across the ranks).
template <int K, class F>
void reduce_sums(const Exec& ex, Index n, F f, double* out) {
#if defined(__CUDACC__)
  static_assert(K >= 1 && K <= detail::kMaxSums, "reduce_sums: 1 to kMaxSums sums");
  if (ex.on_device()) {
    if (n <= 0) {
      for (int k = 0; k < K; ++k) out[k] = 0.0;
      return;
    }
    const int block = 256;
    Index want = (n + block - 1) / block;
    int blocks = int(want < 1024 ? want : 1024);
    double* partial = detail::reduce_scratch();
    detail::sums_kernel<K><<<blocks, block>>>(n, f, partial);
    check_launch("reduce_sums");
    detail::finish_sums(partial, blocks, K, out);
    return;
  }
#else
  if (ex.on_device()) throw std::logic_error("reduce_sums: cuda launch from a host-only file");
#endif
  host_sums<K>(n, f, out);
}
/// \brief Max of f(i) over [0, n) (-1e300 when n == 0), on this rank only.
template <class F>
double reduce_max(const Exec& ex, Index n, F f) {
  return detail::reduce(ex, n, f, 1);
}

/// \brief Atomic a += v on either backend.
FLOE_HD inline void atomic_add(double* a, double v) {
#if defined(__CUDA_ARCH__)
  atomicAdd(a, v);
#else
#pragma omp atomic
  *a += v;
#endif
}
FLOE_HD inline void atomic_add(int* a, int v) {
#if defined(__CUDA_ARCH__)
  atomicAdd(a, v);
#else
#pragma omp atomic
  *a += v;
#endif
}

/// \brief *a = max(*a, v) atomically, for a and v not negative: such doubles
/// order as their bit patterns do, so an integer max serves (and the result
/// does not depend on the order the threads come in).
FLOE_HD inline void atomic_max_nonneg(double* a, double v) {
  static_assert(sizeof(double) == sizeof(unsigned long long), "64-bit doubles");
#if defined(__CUDA_ARCH__)
  atomicMax(reinterpret_cast<unsigned long long*>(a),
            static_cast<unsigned long long>(__double_as_longlong(v)));
#else
  unsigned long long bits, seen;
  std::memcpy(&bits, &v, sizeof bits);
  auto* word = reinterpret_cast<unsigned long long*>(a);
  seen = __atomic_load_n(word, __ATOMIC_RELAXED);
  while (bits > seen && !__atomic_compare_exchange_n(word, &seen, bits, true, __ATOMIC_RELAXED,
                                                     __ATOMIC_RELAXED)) {
  }
#endif
}

/// \brief a[k] += v[k] for k < K, atomically. On the GPU the lanes of a warp
/// that share `key` are summed first and one of them adds: per-body sums have
/// thousands of particles adding to the same few addresses, and plain atomics
/// queue on an address one at a time.
template <int K>
FLOE_HD inline void atomic_add_keyed(double* a, int key, const double* v) {
#if defined(__CUDA_ARCH__)
  namespace cg = cooperative_groups;
  cg::coalesced_group g = cg::labeled_partition(cg::coalesced_threads(), key);
  for (int k = 0; k < K; ++k) {
    double s = cg::reduce(g, v[k], cg::plus<double>());
    if (g.thread_rank() == 0) atomicAdd(a + k, s);
  }
#else
  for (int k = 0; k < K; ++k) atomic_add(a + k, v[k]);
#endif
}

/// \brief out[key * K + k] += the k-th value f(i, v) fills, over i in [0, n)
/// with key(i) in [0, keys) (a negative key skips i). out is backend memory.
/// The cpu backend sums per thread and adds the threads' sums in thread order
/// (no atomics, the same result at a given thread count).
template <int K, class Key, class F>
void sum_by_key(const Exec& ex, Index n, int keys, Key key, F f, double* out) {
  if (n <= 0 || keys <= 0) return;
  if (ex.on_device()) {
    parallel_for(
        ex, n, FLOE_LAMBDA(Index i) {
          int b = key(i);
          if (b < 0) return;
          double v[K];
          f(i, v);
          atomic_add_keyed<K>(out + Index(b) * K, b, v);
        });
    return;
  }
  host_sums_by_key<K>(n, keys, key, f, out, true);
}

}  // namespace floe
