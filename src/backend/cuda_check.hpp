// The CUDA runtime's error as an exception, for the backend's sources.
#pragma once
#if defined(FLOE_HAVE_CUDA)
#include <cuda_runtime.h>

#include <stdexcept>
#include <string>

namespace floe {
inline void check(cudaError_t e, const char* what) {
  if (e != cudaSuccess) throw std::runtime_error(std::string(what) + ": " + cudaGetErrorString(e));
}
}  // namespace floe
#endif
