// Replay: a fixed sequence of launches recorded once as a CUDA graph.
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "backend/exec.hpp"

#if defined(__CUDACC__)
#include <cuda_runtime.h>
#endif

namespace floe {

#if defined(__CUDACC__)
namespace detail {
namespace {
/// The stream this thread launches on: the default stream, or the capture
/// stream while record() runs. Per thread, as the capture is
/// (cudaStreamCaptureModeThreadLocal): the background frame writer's copies
/// stay on the default stream while the step thread records. Not an Exec
/// member, because Array::zero and the memory copies have no Exec.
cudaStream_t& current_stream() {
  thread_local cudaStream_t s = 0;
  return s;
}

/// The stream launches are recorded on (made once; the default stream cannot be captured).
cudaStream_t capture_stream() {
  static cudaStream_t s = nullptr;
  if (!s && cudaStreamCreateWithFlags(&s, cudaStreamNonBlocking) != cudaSuccess) s = nullptr;
  return s;
}

/// Records work() into an instantiated graph, or returns nullptr (and the
/// work did not run) when the device refuses or the work throws (run() then
/// calls it directly, and it throws there).
cudaGraphExec_t record(const std::function<void()>& work) {
  cudaStream_t s = capture_stream();
  if (!s || cudaStreamBeginCapture(s, cudaStreamCaptureModeThreadLocal) != cudaSuccess) {
    cudaGetLastError();
    return nullptr;
  }
  current_stream() = s;
  bool threw = false;
  try {
    work();
  } catch (...) {
    threw = true;
  }
  current_stream() = 0;
  cudaGraph_t g = nullptr;
  cudaGraphExec_t exec = nullptr;
  bool ok = cudaStreamEndCapture(s, &g) == cudaSuccess && g && !threw &&
            cudaGraphInstantiate(&exec, g, 0) == cudaSuccess;
  if (g) cudaGraphDestroy(g);
  if (!ok) {
    cudaGetLastError();
    if (exec) cudaGraphExecDestroy(exec);
    return nullptr;
  }
  return exec;
}
}  // namespace

cudaStream_t launch_stream() {
  return current_stream();
}
}  // namespace detail
#endif

#if defined(__CUDACC__)
namespace {
/// FLOE_CUDA_GRAPHS=0 turns recording off (to compare, or to profile each launch).
bool graphs_wanted() {
  const char* e = std::getenv("FLOE_CUDA_GRAPHS");
  return !e || std::strcmp(e, "0") != 0;
}
}  // namespace
#endif

Replay::Replay(const Exec& ex, std::function<void()> work, bool record) : work_(std::move(work)) {
#if defined(__CUDACC__)
  if (record && ex.on_device() && graphs_wanted()) {
    graph_ = detail::record(work_);
    if (!graph_) {
      static bool told = false;
      if (!told) std::fprintf(stderr, "floe: CUDA graph capture failed; launching directly\n");
      told = true;
    }
  }
#endif
}

Replay::~Replay() {
#if defined(__CUDACC__)
  if (graph_) cudaGraphExecDestroy(static_cast<cudaGraphExec_t>(graph_));
#endif
}

void Replay::run() {
#if defined(__CUDACC__)
  if (graph_) {
    cudaError_t e = cudaGraphLaunch(static_cast<cudaGraphExec_t>(graph_), 0);
    if (e != cudaSuccess)
      throw std::runtime_error(std::string("cudaGraphLaunch: ") + cudaGetErrorString(e));
    return;
  }
#endif
  work_();
}

}  // namespace floe
