// Particle-to-grid scatter in parallel (p2g, the level set's volume, heat).
//
// cuda: a block of particles adds into shared memory first. Particles are kept
// in cell order (sort_particles), so a block's 256 particles touch a small box
// of grid samples; the block sums its particles there (in fixed point, see
// FixedSums) and adds each sample of the box to the grid once, instead of each
// particle adding to 8 samples with global atomics that queue on the same
// addresses. A block whose box is too large for shared memory (particles far
// from their sorted order) adds to the grid directly.
//
// cpu: atomics cost more than the arithmetic (p2g ran 4x slower with them on 2
// cores), so the particles are bucketed by slabs two cells thick along z: a
// particle in cell layer k writes layers k-1..k+1 only, so slabs s and s+2
// never touch the same sample, and the even slabs, then the odd ones, run in
// parallel with plain adds.
#pragma once
#include <climits>
#include <vector>

#include "backend/array.hpp"
#include "backend/exec.hpp"
#include "model/grid.hpp"
#include "kernels/transfer_k.hpp"

namespace floe {

/// \brief This rank's particles grouped by z slab: slab s holds
/// order[start[s] .. start[s+1]).
struct SlabOrder {
  int slabs = 0;
  std::vector<Index> start, order;
};

/// \brief Buckets particles (host positions) by slabs of two cell layers of the
/// grid's extent.
SlabOrder slab_order(const GridView& v, const Vec3f* x, Index n);

/// \brief Stable counting sort on the host: order lists [0, n) by key (each in
/// [0, buckets)); start[b] is where bucket b begins (buckets + 1 entries).
void counting_sort(const int* key, Index n, Index buckets, std::vector<Index>& start, Index* order);

/// \brief Runs f(p) for every particle p on the host, in z slabs (see above):
/// no two concurrent calls write the same grid sample.
template <class F>
void scatter_in_slabs(const GridView& v, const Array<Vec3f>& x, F f) {
  SlabOrder s = slab_order(v, x.data(), x.size());
  for (int colour = 0; colour < 2; ++colour) {
#pragma omp parallel for schedule(dynamic, 1)
    for (int slab = colour; slab < s.slabs; slab += 2)
      for (Index q = s.start[slab]; q < s.start[slab + 1]; ++q) f(s.order[q]);
  }
}

/// \brief What one particle adds to G grids (the three face grids, or the
/// cell centres): its stencil on each and F values per grid, each added to its
/// field with the stencil's trilinear weights. The first A fields of each grid
/// are affine (APIC, Jiang et al. 2015): at a sample x_i the value is val +
/// slope . (x_i - x_p), slope in units of the value per metre.
template <int G, int F, int A = 0>
struct Splat {
  Stencil st[G];
  double val[G][F];
  double slope[G][A > 0 ? A : 1][3];
};

/// \brief The F fields of each of G grids a splat adds to, passed by value (A:
/// how many of them take an affine value, as Splat).
template <int G, int F, int A = 0>
struct SplatTarget {
  double* c[G][F];
};

/// \brief Calls add(l, f, w * value) for the 8 corners of grid g's stencil and
/// the F fields, on an index space whose lowest corner is `base` (strides sy,
/// sz): value is the field's val, plus for the affine fields slope . (x_i -
/// x_p) = h slope . (d - frac) at the corner of offset d.
template <int G, int F, int A, class Add>
FLOE_HD inline void splat_corners(const Splat<G, F, A>& s, int g, double h, Index base, Index sy,
                                  Index sz, Add add) {
  const Stencil& st = s.st[g];
  double at[F > 0 ? F : 1], step[A > 0 ? A : 1][3];
  for (int f = 0; f < F; ++f) at[f] = s.val[g][f];
  for (int f = 0; f < A; ++f)
    for (int k = 0; k < 3; ++k) {
      step[f][k] = h * s.slope[g][f][k];
      at[f] -= step[f][k] * st.f[k];
    }
  double wx[2] = {1 - st.f[0], st.f[0]}, wy[2] = {1 - st.f[1], st.f[1]},
         wz[2] = {1 - st.f[2], st.f[2]};
  for (int dz = 0; dz < 2; ++dz)
    for (int dy = 0; dy < 2; ++dy)
      for (int dx = 0; dx < 2; ++dx) {
        Index l = base + dx + dy * sy + dz * sz;
        double w = wx[dx] * wy[dy] * wz[dz];
        for (int f = 0; f < F; ++f) {
          double value = at[f];
          if (f < A) value += step[f][0] * dx + step[f][1] * dy + step[f][2] * dz;
          add(l, f, w * value);
        }
      }
}

/// \brief The largest magnitude field f of grid g takes at any corner (for the
/// device's fixed-point sums): |val| plus h |slope|_1 for an affine field.
template <int G, int F, int A>
FLOE_HD inline double splat_bound(const Splat<G, F, A>& s, int g, int f, double h) {
  double b = fabs(s.val[g][f]);
  if (f < A) b += h * (fabs(s.slope[g][f][0]) + fabs(s.slope[g][f][1]) + fabs(s.slope[g][f][2]));
  return b;
}

namespace detail {
/// Adds one particle's splat on grid g to the fields (atomically or not).
template <int G, int F, int A>
FLOE_HD inline void splat_direct(const GridView& v, const Splat<G, F, A>& s, int g,
                                 const SplatTarget<G, F, A>& out, bool atomic) {
  splat_corners(s, g, v.h, s.st[g].base, v.stride(1), v.stride(2), [&](Index l, int f, double x) {
    if (atomic)
      atomic_add(out.c[g][f] + l, x);
    else
      out.c[g][f][l] += x;
  });
}

#if defined(__CUDACC__)
constexpr int kSplatBlock = 256;
/// Grid samples per field a block can sum in shared memory: a sorted block
/// spans about 35 x 3 x 3 samples; the rest is room for particles that moved
/// since the last sort.
constexpr int kSplatBox = 1024;

/// A block's sums of one field in shared memory, in fixed point: shared
/// memory adds 32-bit integers in one instruction, where a double add is a
/// compare-and-swap loop (the splat's bound: p2g of the 256^3 scene 11.8 ->
/// 9.6 ms on an H100, the rest of this kernel the same). With 2^e <= the
/// block's largest |value| of the field < 2^(e+1), a value is y = value /
/// 2^(e-45), |y| < 2^46, held in three words of 23 bits: the integer part of y
/// in a high word (bits 23 and up, signed) and a middle one (bits 0 to 22),
/// its fraction to 2^-23 in a low word. A sample takes at most one add per
/// particle of the block (256 = 2^8), so no word's sum overflows 32 bits, and
/// the sums are exact: a block's total does not depend on the order its
/// particles add in. Each value is rounded to 2^-69 of the block's largest.
/// (With the fraction left out, 2^-46, face velocities where particles barely
/// reach a face, their mass tiny, were off by 6e-10 of the largest velocity:
/// Transfer.BackendP2gEqualsAPlainLoopOverMixedMagnitudes.)
struct FixedSums {
  unsigned hi[kSplatBox], mid[kSplatBox], lo[kSplatBox];
  int e;                                           // the exponent e above
  static constexpr int kBits = 45, kFloor = -960;  // below 2^-960 is 0
  static constexpr int kWord = 23;
  static constexpr unsigned kMask = (1u << kWord) - 1;

  __device__ double unit() const { return ldexp(1.0, e - kBits); }
  __device__ double inv_unit() const { return ldexp(1.0, kBits - e); }
  __device__ void zero(Index t) { hi[t] = 0, mid[t] = 0, lo[t] = 0; }
  __device__ void add(Index l, double x, double inv_unit) {
    double y = x * inv_unit, top = floor(y);  // both exact: a power-of-two scale, an integer part
    long long q = (long long)top;
    atomicAdd(hi + l, unsigned(int(q >> kWord)));
    atomicAdd(mid + l, unsigned(q & kMask));
    atomicAdd(lo + l, __double2uint_rn(ldexp(y - top, kWord)));  // y - top in [0, 1), exact
  }
  __device__ bool nonzero(Index t) const { return hi[t] != 0 || mid[t] != 0 || lo[t] != 0; }
  __device__ double sum(Index t, double unit) const {
    double whole = double(int(hi[t])) * (1 << kWord) + double(mid[t]);
    return (whole + ldexp(double(lo[t]), -kWord)) * unit;
  }
};

/// The smallest box of global sample indices holding every corner of the
/// block's stencils on grid g ([box[a], box[3 + a]] per axis; empty when no
/// particle of the block takes part), and each field's exponent into acc[f].e.
/// Begins with a barrier: the box and the sums of the last grid are free once
/// every thread is here.
template <int G, int F, int A>
__device__ void block_box(const Splat<G, F, A>& s, int g, double h, bool on, int* box,
                          FixedSums* acc) {
  __syncthreads();
  if (threadIdx.x == 0)
    for (int a = 0; a < 3; ++a) box[a] = INT_MAX, box[3 + a] = INT_MIN;
  if (threadIdx.x < F) acc[threadIdx.x].e = FixedSums::kFloor;
  __syncthreads();
  for (int a = 0; a < 3; ++a) {
    int lo = __reduce_min_sync(0xffffffffu, on ? s.st[g].b[a] : INT_MAX);
    int hi = __reduce_max_sync(0xffffffffu, on ? s.st[g].b[a] + 1 : INT_MIN);
    if (threadIdx.x % 32 == 0) atomicMin(box + a, lo), atomicMax(box + 3 + a, hi);
  }
  for (int f = 0; f < F; ++f) {
    double x = on ? splat_bound(s, g, f, h) : 0.0;
    int e = __reduce_max_sync(0xffffffffu,
                              x > 0 ? max(ilogb(x), FixedSums::kFloor) : FixedSums::kFloor);
    if (threadIdx.x % 32 == 0) atomicMax(&acc[f].e, e);
  }
  __syncthreads();
}

template <int G, int F, int A, class P>
__global__ void splat_kernel(GridView v, Index n, P part, SplatTarget<G, F, A> out) {
  __shared__ FixedSums acc[F];
  __shared__ int box[6];
  // The lanes of a warp take particles kSplatBlock / 32 apart: sorted, those
  // are in different cells, so a warp's shared-memory atomics rarely meet on
  // one sample (8 particles of a cell in one warp would queue 8 deep).
  int lane = threadIdx.x % 32, warp = threadIdx.x / 32;
  Index p = Index(blockIdx.x) * kSplatBlock + lane * (kSplatBlock / 32) + warp;
  Splat<G, F, A> s;
  bool on = p < n && part(p, s);
  // Unrolled, s stays in registers (indexed by a loop counter, it went to
  // local memory, whose traffic competes with the shared memory's).
#pragma unroll
  for (int g = 0; g < G; ++g) {
    block_box(s, g, v.h, on, box, acc);
    if (box[3] < box[0]) continue;  // no particle of this block (the same for every thread)
    int d0 = box[3] - box[0] + 1, d1 = box[4] - box[1] + 1, d2 = box[5] - box[2] + 1;
    Index vol = Index(d0) * d1 * d2;
    if (vol > kSplatBox) {
      if (on) splat_direct(v, s, g, out, true);
      continue;
    }
    for (int t = threadIdx.x; t < vol; t += blockDim.x)
      for (int f = 0; f < F; ++f) acc[f].zero(t);
    __syncthreads();
    double unit[F], inv[F];
    for (int f = 0; f < F; ++f) unit[f] = acc[f].unit(), inv[f] = acc[f].inv_unit();
    if (on) {
      const Stencil& st = s.st[g];
      Index local = (st.b[0] - box[0]) + d0 * ((st.b[1] - box[1]) + d1 * (st.b[2] - box[2]));
      splat_corners(s, g, v.h, local, d0, Index(d0) * d1,
                    [&](Index l, int f, double x) { acc[f].add(l, x, inv[f]); });
    }
    __syncthreads();
    for (int t = threadIdx.x; t < vol; t += blockDim.x) {
      bool any = false;
      for (int f = 0; f < F; ++f) any = any || acc[f].nonzero(t);
      if (!any) continue;
      int row = t / d0;
      Index l = v.idx(box[0] + t - row * d0, box[1] + row % d1, box[2] + row / d1);
      for (int f = 0; f < F; ++f) atomicAdd(out.c[g][f] + l, acc[f].sum(t, unit[f]));
    }
  }
}
#endif
}  // namespace detail

namespace detail {
#if defined(__CUDACC__)
template <int G, int F, int A, class P>
void splat_on_device(const GridView& v, const Array<Vec3f>& x, P part, SplatTarget<G, F, A> out) {
  Index n = x.size();
  if (n == 0) return;
  const int block = kSplatBlock;
  unsigned grid = unsigned((n + block - 1) / block);
  splat_kernel<G, F, A><<<grid, block, 0, launch_stream()>>>(v, n, part, out);
  check_launch("splat_particles");
}
#endif
template <int G, int F, int A, class P>
void splat_on_host(const GridView& v, const Array<Vec3f>& x, P part, SplatTarget<G, F, A> out) {
  scatter_in_slabs(v, x, [=](Index p) {
    Splat<G, F, A> s;
    if (!part(p, s)) return;
    for (int g = 0; g < G; ++g) splat_direct(v, s, g, out, false);
  });
}
}  // namespace detail

/// \brief splat_particles with the particle's part written once as
/// FLOE_KERNEL((Index p, Splat<G, F>& s), { ... }): the GPU runs the device
/// lambda, the CPU threads the plain one (for_each.hpp says why).
template <int G, int F, int A, class PD, class PH>
void splat_particles(const Exec& ex, const GridView& v, const Array<Vec3f>& x, PD part_device,
                     PH part_host, SplatTarget<G, F, A> out) {
#if defined(__CUDACC__)
  if (ex.on_device()) return detail::splat_on_device(v, x, part_device, out);
#else
  if (ex.on_device()) throw std::logic_error("splat_particles: cuda launch from a host-only file");
#endif
  detail::splat_on_host(v, x, part_host, out);
}

/// \brief For every particle p of x for which part(p, s) fills s and returns
/// true, adds s.val[g][f] times the weights of stencil s.st[g] to out.c[g][f].
template <int G, int F, int A, class P>
void splat_particles(const Exec& ex, const GridView& v, const Array<Vec3f>& x, P part,
                     SplatTarget<G, F, A> out) {
  splat_particles(ex, v, x, part, part, out);
}

}  // namespace floe
