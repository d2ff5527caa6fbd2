// FLOE_FOR(ex, n, i, { body }), FLOE_SUM(ex, n, i, { return term; }), FLOE_MAX and
// FLOE_SUMS(ex, n, K, out, i, v, { v[0] = ...; }): parallel_for, reduce_sum, reduce_max
// and reduce_sums with the body compiled twice (FLOE_KERNEL gives
// the pair to the APIs that take one, splat_particles), as a
// device lambda for the GPU and as a plain lambda for the CPU threads. nvcc
// calls the host side of an extended __host__ __device__ lambda (FLOE_LAMBDA)
// through a wrapper that the loop can neither inline nor vectorise: the same
// stencil loop runs 5x slower so (runs/bench/host_lambda.cu), and the CPU
// backend of a CUDA build with it. Use it for the hot loops of files nvcc
// compiles; the body is written once, and in a build without CUDA it is one
// plain loop.
#pragma once
#include <stdexcept>

#include "backend/exec.hpp"

// The CPU loops (host_for, host_sum, host_max) are exec.hpp's.
#if defined(__CUDACC__)
/// Two arguments: the body as a device lambda, then as a plain one.
#define FLOE_KERNEL(params, ...) [=] __device__ params __VA_ARGS__, [=] params __VA_ARGS__
#define FLOE_SUM(ex, n, i, ...)                                                                  \
  ((ex).on_device() ? ::floe::reduce_sum((ex), (n), [=] __device__(::floe::Index i) __VA_ARGS__) \
                    : ::floe::host_sum((n), [=](::floe::Index i) __VA_ARGS__))
#define FLOE_MAX(ex, n, i, ...)                                                                  \
  ((ex).on_device() ? ::floe::reduce_max((ex), (n), [=] __device__(::floe::Index i) __VA_ARGS__) \
                    : ::floe::host_max((n), [=](::floe::Index i) __VA_ARGS__))
#define FLOE_SUMS(ex, n, K, out, i, v, ...)                                                    \
  do {                                                                                         \
    if ((ex).on_device())                                                                      \
      ::floe::reduce_sums<K>((ex), (n), [=] __device__(::floe::Index i, double* v) __VA_ARGS__, \
                             (out));                                                           \
    else                                                                                       \
      ::floe::host_sums<K>((n), [=](::floe::Index i, double* v) __VA_ARGS__, (out));            \
  } while (0)
#define FLOE_FOR(ex, n, i, ...)                                                     \
  do {                                                                              \
    if ((ex).on_device())                                                           \
      ::floe::parallel_for((ex), (n), [=] __device__(::floe::Index i) __VA_ARGS__); \
    else                                                                            \
      ::floe::host_for((n), [=](::floe::Index i) __VA_ARGS__);                      \
  } while (0)
#else
#define FLOE_KERNEL(params, ...) [=] params __VA_ARGS__, [=] params __VA_ARGS__
#define FLOE_SUM(ex, n, i, ...) ::floe::reduce_sum((ex), (n), [=](::floe::Index i) __VA_ARGS__)
#define FLOE_MAX(ex, n, i, ...) ::floe::reduce_max((ex), (n), [=](::floe::Index i) __VA_ARGS__)
#define FLOE_SUMS(ex, n, K, out, i, v, ...) \
  ::floe::reduce_sums<K>((ex), (n), [=](::floe::Index i, double* v) __VA_ARGS__, (out))
#define FLOE_FOR(ex, n, i, ...)                                                      \
  do {                                                                               \
    if ((ex).on_device())                                                            \
      throw std::logic_error("FLOE_FOR: a cuda loop in a file nvcc does not build"); \
    ::floe::host_for((n), [=](::floe::Index i) __VA_ARGS__);                         \
  } while (0)
#endif
