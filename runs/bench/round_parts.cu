// What one halo round costs through the host, part by part, on the GPU (issue 44;
// docs/scaling.md's model estimated 30 us a staged round). Two ranks swap a buffer
// of B bytes gathered from a strided field, as Halo::round does, four ways:
//   sync     an empty kernel and cudaDeviceSynchronize: the floor of any round
//   mpi      MPI_Irecv / MPI_Isend / MPI_Waitall between pinned host buffers alone
//   copy     the pack kernel into device memory, cudaMemcpyAsync to pinned host
//            memory, synchronize, MPI, cudaMemcpyAsync back, the unpack kernel
//            (floe's staged round)
//   mapped   the pack kernel writing straight into the pinned host buffer (mapped:
//            one address space), synchronize, MPI, the unpack kernel reading the
//            pinned receive buffer: no copies queued
//   triggered the mapped round without a synchronize: the pack kernel, then a
//            one-thread kernel that writes the round's number into pinned memory,
//            then one that waits until the host has written it back and the
//            unpack kernel, all queued before MPI; the host waits on the first
//            number, exchanges, and writes the second (floe's FLOE_HALO_TRIGGERED)
// Each is the mean over 300 rounds after 30 of warm-up, the slower rank's; the
// round's end is the next round's synchronize, so the unpack is counted.
// Build here and ship in the pack (runs/bench/gpu_round_parts.sh does both):
//   nvcc -O3 -std=c++17 runs/bench/round_parts.cu -o build/round_parts \
//     -I/usr/lib/x86_64-linux-gnu/openmpi/include -L/usr/lib/x86_64-linux-gnu/openmpi/lib -lmpi
//   mpirun -n 2 round_parts
#include <cuda_runtime.h>
#include <mpi.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace {

void check(cudaError_t e, const char* what) {
  if (e == cudaSuccess) return;
  std::fprintf(stderr, "round_parts: %s: %s\n", what, cudaGetErrorString(e));
  MPI_Abort(MPI_COMM_WORLD, 1);
}

// Every 3rd float of the field goes to the buffer: a face layer's gather is strided.
__global__ void pack(const float* field, float* buf, long n) {
  long i = blockIdx.x * long(blockDim.x) + threadIdx.x;
  if (i < n) buf[i] = field[3 * i];
}
__global__ void unpack(float* field, const float* buf, long n) {
  long i = blockIdx.x * long(blockDim.x) + threadIdx.x;
  if (i < n) field[3 * i + 1] = buf[i];
}
__global__ void nothing() {}
// The triggered round's two signals: the GPU tells the host the pack is out,
// the host tells the GPU the receive buffer is in.
__global__ void tell_host(volatile unsigned long long* flag, unsigned long long seq) {
  __threadfence_system();
  *flag = seq;
}
__global__ void wait_for_host(volatile unsigned long long* flag, unsigned long long seq) {
  while (*flag < seq) {
  }
  __threadfence_system();
}

int blocks(long n) { return int((n + 255) / 256); }

struct Buffers {
  long n = 0;  // floats a round moves each way
  float* field = nullptr;
  float* dev_send = nullptr;
  float* dev_recv = nullptr;
  float* host_send = nullptr;
  float* host_recv = nullptr;
  volatile unsigned long long* flags = nullptr;  // pinned: packed, received
  unsigned long long seq = 0;
  explicit Buffers(long floats) : n(floats) {
    unsigned long long* f = nullptr;
    check(cudaMallocHost(&f, 2 * sizeof(unsigned long long)), "cudaMallocHost flags");
    f[0] = f[1] = 0;
    flags = f;
    check(cudaMalloc(&field, 3 * n * sizeof(float)), "cudaMalloc field");
    check(cudaMemset(field, 0, 3 * n * sizeof(float)), "cudaMemset");
    check(cudaMalloc(&dev_send, n * sizeof(float)), "cudaMalloc send");
    check(cudaMalloc(&dev_recv, n * sizeof(float)), "cudaMalloc recv");
    check(cudaMallocHost(&host_send, n * sizeof(float)), "cudaMallocHost send");
    check(cudaMallocHost(&host_recv, n * sizeof(float)), "cudaMallocHost recv");
  }
  ~Buffers() {
    cudaFree(field), cudaFree(dev_send), cudaFree(dev_recv);
    cudaFreeHost(host_send), cudaFreeHost(host_recv);
    cudaFreeHost(const_cast<unsigned long long*>(flags));
  }
};

void exchange(const Buffers& b, int peer) {
  MPI_Request r[2];
  MPI_Irecv(b.host_recv, int(b.n * sizeof(float)), MPI_BYTE, peer, 0, MPI_COMM_WORLD, &r[0]);
  MPI_Isend(b.host_send, int(b.n * sizeof(float)), MPI_BYTE, peer, 0, MPI_COMM_WORLD, &r[1]);
  MPI_Waitall(2, r, MPI_STATUSES_IGNORE);
}

void round(Buffers& b, int peer, int way) {
  const size_t bytes = b.n * sizeof(float);
  switch (way) {
    case 0:  // sync
      nothing<<<1, 32>>>();
      check(cudaDeviceSynchronize(), "sync");
      break;
    case 1:  // mpi
      exchange(b, peer);
      break;
    case 2:  // copy
      check(cudaDeviceSynchronize(), "sync");  // the last round's unpack
      pack<<<blocks(b.n), 256>>>(b.field, b.dev_send, b.n);
      check(cudaMemcpyAsync(b.host_send, b.dev_send, bytes, cudaMemcpyDeviceToHost), "D2H");
      check(cudaDeviceSynchronize(), "sync");
      exchange(b, peer);
      check(cudaMemcpyAsync(b.dev_recv, b.host_recv, bytes, cudaMemcpyHostToDevice), "H2D");
      unpack<<<blocks(b.n), 256>>>(b.field, b.dev_recv, b.n);
      break;
    case 3:  // mapped: pinned memory is addressable from kernels (unified addressing)
      check(cudaDeviceSynchronize(), "sync");
      pack<<<blocks(b.n), 256>>>(b.field, b.host_send, b.n);
      check(cudaDeviceSynchronize(), "sync");
      exchange(b, peer);
      unpack<<<blocks(b.n), 256>>>(b.field, b.host_recv, b.n);
      break;
    case 4: {  // triggered: the host never synchronizes the device
      const unsigned long long seq = ++b.seq;
      pack<<<blocks(b.n), 256>>>(b.field, b.host_send, b.n);
      tell_host<<<1, 1>>>(b.flags, seq);
      wait_for_host<<<1, 1>>>(b.flags + 1, seq);
      unpack<<<blocks(b.n), 256>>>(b.field, b.host_recv, b.n);
      while (b.flags[0] < seq) {
      }
      exchange(b, peer);
      std::atomic_thread_fence(std::memory_order_release);
      b.flags[1] = seq;
      break;
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  int devices = 0;
  check(cudaGetDeviceCount(&devices), "cudaGetDeviceCount");
  check(cudaSetDevice(rank % devices), "cudaSetDevice");
  cudaDeviceProp prop{};
  check(cudaGetDeviceProperties(&prop, rank % devices), "cudaGetDeviceProperties");
  const int peer = size > 1 ? (rank ^ 1) % size : rank;
  if (rank == 0) {
    std::printf("%d ranks on %d GPU(s), %s\n\n", size, devices, prop.name);
    std::printf("| bytes a round | sync us | mpi us | copy us | mapped us | triggered us | copy GB/s | mapped GB/s |\n");
    std::printf("|---|---|---|---|---|---|---|---|\n");
  }
  const long sizes[] = {1024, 16384, 131072, 524288, 2097152, 8388608};
  for (long bytes : sizes) {
    Buffers b(bytes / long(sizeof(float)));
    double us[5];
    for (int way = 0; way < 5; ++way) {
      const int warm = 30, count = 300;
      for (int k = 0; k < warm; ++k) round(b, peer, way);
      check(cudaDeviceSynchronize(), "sync");
      MPI_Barrier(MPI_COMM_WORLD);
      auto t0 = std::chrono::steady_clock::now();
      for (int k = 0; k < count; ++k) round(b, peer, way);
      check(cudaDeviceSynchronize(), "sync");
      double mine = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0)
                        .count() / count;
      MPI_Allreduce(&mine, &us[way], 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    }
    if (rank == 0)
      std::printf("| %ld | %.1f | %.1f | %.1f | %.1f | %.1f | %.2f | %.2f |\n", bytes, us[0], us[1],
                  us[2], us[3], us[4], bytes / (us[2] * 1e3), bytes / (us[3] * 1e3));
  }
  MPI_Finalize();
  return 0;
}
