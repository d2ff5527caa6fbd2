// Array<T>: a flat buffer that lives where the backend computes (device memory
// on cuda, host memory on cpu). Kernels see it through a raw pointer; the host
// reads it only through explicit copies (I/O, PETSc, MPI staging).
#pragma once
#include <cstddef>
#include <utility>
#include <vector>

#include "backend/exec.hpp"

namespace floe {

namespace memory {
void* allocate(Backend where, std::size_t bytes);
void release(Backend where, void* p);
/// Copies bytes between spaces; each side says whether it is device memory.
void copy(void* dst, bool dst_device, const void* src, bool src_device, std::size_t bytes);
/// The same, queued on the launch stream behind the kernels before it where a
/// side is device memory (the host waits at the next synchronize); on the host
/// at once. From pinned host memory the host may reuse the source only after
/// that synchronize.
void copy_async(void* dst, bool dst_device, const void* src, bool src_device, std::size_t bytes);
void zero(Backend where, void* p, std::size_t bytes);
/// Host memory the device copies reach by DMA (page-locked; plain host memory in a
/// build without CUDA or where the driver refuses), for staging buffers.
void* allocate_pinned(std::size_t bytes);
void release_pinned(void* p);
/// Whether p is pinned host memory, which the GPU's kernels can read and write
/// at the same address (unified addressing); false for memory::allocate's fallback.
bool is_pinned(const void* p);
/// Most bytes held at once in a space by floe's arrays on this rank (the
/// pipeline's StageClock says in which stage it was reached).
std::size_t peak_bytes(Backend where);
/// The current device's free memory in bytes (0 without CUDA or a device).
double device_free_bytes();
/// The GPUs this process sees (0 without CUDA).
int device_count();
}  // namespace memory

/// \brief A growable host buffer of pinned memory (memory::allocate_pinned):
/// the halo's staging between device buffers and MPI.
class PinnedBuffer {
 public:
  PinnedBuffer() = default;
  PinnedBuffer(const PinnedBuffer&) = delete;
  PinnedBuffer& operator=(const PinnedBuffer&) = delete;
  PinnedBuffer(PinnedBuffer&& o) noexcept {
    std::swap(data_, o.data_), std::swap(size_, o.size_), std::swap(pinned_, o.pinned_);
  }
  PinnedBuffer& operator=(PinnedBuffer&& o) noexcept {
    std::swap(data_, o.data_), std::swap(size_, o.size_), std::swap(pinned_, o.pinned_);
    return *this;
  }
  ~PinnedBuffer() { memory::release_pinned(data_); }
  /// \brief At least `bytes` (the contents go when it grows).
  char* reserve(std::size_t bytes) {
    if (bytes > size_) {
      memory::release_pinned(data_);
      data_ = static_cast<char*>(memory::allocate_pinned(bytes));
      size_ = bytes;
      pinned_ = memory::is_pinned(data_);
    }
    return data_;
  }
  char* data() { return data_; }
  std::size_t size() const { return size_; }
  /// \brief Kernels may read and write it directly (see memory::is_pinned).
  bool pinned() const { return pinned_; }

 private:
  char* data_ = nullptr;
  std::size_t size_ = 0;
  bool pinned_ = false;
};

template <class T>
class Array {
 public:
  using value_type = T;

  Array() = default;
  Array(const Exec& ex, Index n) : where_(ex.backend) { resize(n); }
  Array(const Array&) = delete;
  Array& operator=(const Array&) = delete;
  Array(Array&& o) noexcept { swap(o); }
  Array& operator=(Array&& o) noexcept {
    swap(o);
    return *this;
  }
  ~Array() { memory::release(where_, data_); }

  void swap(Array& o) noexcept {
    std::swap(data_, o.data_);
    std::swap(size_, o.size_);
    std::swap(capacity_, o.capacity_);
    std::swap(where_, o.where_);
  }
  /// \brief Binds the array to a backend's memory (drops the contents).
  void bind(const Exec& ex) {
    memory::release(where_, data_);
    data_ = nullptr;
    size_ = capacity_ = 0;
    where_ = ex.backend;
  }
  /// \brief Resizes, keeping the first min(old, new) elements. The first
  /// allocation is exact (grid fields never grow); growing an array that has
  /// one leaves a quarter to spare, so appends (seeding, migration) amortise.
  void resize(Index n) {
    if (n > capacity_) {
      Index cap = capacity_ == 0 ? n : n + n / 4 + 16;
      T* p = static_cast<T*>(memory::allocate(where_, sizeof(T) * cap));
      if (size_ > 0) memory::copy(p, on_device(), data_, on_device(), sizeof(T) * size_);
      memory::release(where_, data_);
      data_ = p;
      capacity_ = cap;
    }
    size_ = n;
  }
  void zero() {
    if (size_ > 0) memory::zero(where_, data_, sizeof(T) * size_);
  }
  std::vector<T> to_host() const {
    std::vector<T> h(size_);
    if (size_ > 0) memory::copy(h.data(), false, data_, on_device(), sizeof(T) * size_);
    return h;
  }
  void from_host(const std::vector<T>& h) { from_host(h.data(), Index(h.size())); }
  void from_host(const T* h, Index n) {
    resize(n);
    if (n > 0) memory::copy(data_, on_device(), h, false, sizeof(T) * n);
  }
  /// \brief Copies another array of the same space into this one.
  void assign(const Array& o) {
    resize(o.size_);
    if (size_ > 0) memory::copy(data_, on_device(), o.data_, o.on_device(), sizeof(T) * size_);
  }

  T* data() { return data_; }
  const T* data() const { return data_; }
  Index size() const { return size_; }
  bool on_device() const { return where_ == Backend::cuda; }

 private:
  T* data_ = nullptr;
  Index size_ = 0;
  Index capacity_ = 0;
  Backend where_ = Backend::cpu;
};

/// Three floats; the particle position and velocity element (HDF5 writes N x 3).
struct Vec3f {
  float x, y, z;
};

}  // namespace floe
