// Allocation, copies and the memory ledger for both backends (the backend
// selection and launch checks of exec.hpp are in exec.cpp).
#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <new>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "backend/array.hpp"
#include "backend/exec.hpp"

#include "backend/cuda_check.hpp"

namespace floe {

namespace memory {

namespace {
// Bytes floe holds in each space, now and at most, for the run summary and
// the benchmarks (allocation happens on the host, between kernels).
struct Ledger {
  std::mutex lock;
  std::unordered_map<void*, std::size_t> size;
  std::size_t now[2] = {0, 0}, peak[2] = {0, 0};
};
Ledger& ledger() {
  static Ledger l;
  return l;
}
void note(Backend where, void* p, std::size_t bytes) {
  Ledger& l = ledger();
  std::lock_guard<std::mutex> g(l.lock);
  int s = where == Backend::cuda;
  l.size[p] = bytes;
  l.now[s] += bytes;
  l.peak[s] = std::max(l.peak[s], l.now[s]);
}
void forget(Backend where, void* p) {
  Ledger& l = ledger();
  std::lock_guard<std::mutex> g(l.lock);
  auto it = l.size.find(p);
  if (it == l.size.end()) return;
  l.now[where == Backend::cuda] -= it->second;
  l.size.erase(it);
}
}  // namespace

std::size_t peak_bytes(Backend where) {
  Ledger& l = ledger();
  std::lock_guard<std::mutex> g(l.lock);
  return l.peak[where == Backend::cuda];
}

double device_free_bytes() {
#if defined(FLOE_HAVE_CUDA)
  std::size_t free = 0, total = 0;
  if (cudaMemGetInfo(&free, &total) != cudaSuccess) return 0;
  return double(free);
#else
  return 0;
#endif
}

int device_count() {
#if defined(FLOE_HAVE_CUDA)
  int n = 0;
  if (cudaGetDeviceCount(&n) != cudaSuccess) return 0;
  return n;
#else
  return 0;
#endif
}

#if defined(FLOE_HAVE_CUDA)
namespace {
// Device arrays come from the stream-ordered pool and go back to it: a step
// makes and drops dozens of temporaries, and cudaFree waits for the whole
// device each time (on a launch-bound step that wait was most of the step).
// The pool keeps what it was given (no release threshold), so after the first
// step no allocation reaches the driver.
void keep_pool_memory() {
  static bool done = false;
  if (done) return;
  int dev = 0;
  check(cudaGetDevice(&dev), "cudaGetDevice");
  cudaMemPool_t pool;
  check(cudaDeviceGetDefaultMemPool(&pool, dev), "cudaDeviceGetDefaultMemPool");
  std::uint64_t keep = ~std::uint64_t(0);
  check(cudaMemPoolSetAttribute(pool, cudaMemPoolAttrReleaseThreshold, &keep),
        "cudaMemPoolSetAttribute");
  done = true;
}
}  // namespace
#endif

namespace {
/// A large host memset or memcpy split over the OpenMP threads, which would
/// otherwise wait at the next parallel loop while one of them clears the step's
/// face fields (p2g 31.5 -> 30.5 ms on 2 cores, the 64^3 dam break).
template <class F>
void in_parts(std::size_t bytes, F f) {
  constexpr std::size_t kPart = std::size_t(1) << 20;
  if (bytes < 2 * kPart || omp_in_parallel()) return f(std::size_t(0), bytes);
  std::int64_t parts = std::int64_t((bytes + kPart - 1) / kPart);
#pragma omp parallel for schedule(static)
  for (std::int64_t i = 0; i < parts; ++i) {
    std::size_t at = std::size_t(i) * kPart;
    f(at, std::min(kPart, bytes - at));
  }
}
}  // namespace

void* allocate(Backend where, std::size_t bytes) {
  if (bytes == 0) return nullptr;
#if defined(FLOE_HAVE_CUDA)
  if (where == Backend::cuda) {
    keep_pool_memory();
    void* p = nullptr;
    check(cudaMallocAsync(&p, bytes, 0), "cudaMallocAsync");
    note(where, p, bytes);
    return p;
  }
#endif
  if (where == Backend::cuda) throw std::logic_error("device allocation in a build without CUDA");
  void* p = std::malloc(bytes);
  if (!p) throw std::bad_alloc();
  note(where, p, bytes);
  return p;
}

void release(Backend where, void* p) {
  if (!p) return;
  forget(where, p);
#if defined(FLOE_HAVE_CUDA)
  if (where == Backend::cuda) {
    cudaFreeAsync(p, 0);  // ordered after the kernels queued before it
    return;
  }
#endif
  std::free(p);
}

void copy(void* dst, bool dst_device, const void* src, bool src_device, std::size_t bytes) {
  if (bytes == 0) return;
#if defined(FLOE_HAVE_CUDA)
  if (dst_device || src_device) {
    check(cudaMemcpy(dst, src, bytes, cudaMemcpyDefault), "cudaMemcpy");
    return;
  }
#endif
  char* d = static_cast<char*>(dst);
  const char* from = static_cast<const char*>(src);
  in_parts(bytes, [&](std::size_t at, std::size_t part) { std::memcpy(d + at, from + at, part); });
}

void copy_async(void* dst, bool dst_device, const void* src, bool src_device, std::size_t bytes) {
#if defined(FLOE_HAVE_CUDA)
  if (bytes > 0 && (dst_device || src_device)) {
    check(cudaMemcpyAsync(dst, src, bytes, cudaMemcpyDefault, detail::launch_stream()),
          "cudaMemcpyAsync");
    return;
  }
#endif
  copy(dst, dst_device, src, src_device, bytes);
}

void* allocate_pinned(std::size_t bytes) {
#if defined(FLOE_HAVE_CUDA)
  void* p = nullptr;
  if (bytes > 0 && cudaMallocHost(&p, bytes) == cudaSuccess) {
    note(Backend::cpu, p, bytes);
    return p;
  }
  cudaGetLastError();  // no device here: plain host memory does
#endif
  return allocate(Backend::cpu, bytes);
}

bool is_pinned(const void* p) {
#if defined(FLOE_HAVE_CUDA)
  cudaPointerAttributes a{};
  if (p && cudaPointerGetAttributes(&a, p) == cudaSuccess && a.type == cudaMemoryTypeHost)
    return true;
  cudaGetLastError();
#endif
  (void)p;
  return false;
}

void release_pinned(void* p) {
#if defined(FLOE_HAVE_CUDA)
  if (is_pinned(p)) {
    forget(Backend::cpu, p);
    cudaFreeHost(p);
    return;
  }
#endif
  release(Backend::cpu, p);
}

void zero(Backend where, void* p, std::size_t bytes) {
#if defined(FLOE_HAVE_CUDA)
  if (where == Backend::cuda) {
    check(cudaMemsetAsync(p, 0, bytes, detail::launch_stream()), "cudaMemsetAsync");
    return;
  }
#endif
  char* c = static_cast<char*>(p);
  in_parts(bytes, [&](std::size_t at, std::size_t part) { std::memset(c + at, 0, part); });
}

}  // namespace memory
}  // namespace floe
