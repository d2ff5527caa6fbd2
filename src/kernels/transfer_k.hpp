// Trilinear transfer between particles and the MAC grid (the FLIP/PIC kernel).
// Point functions only: no MPI, no allocation, no I/O.
#pragma once
#include <math.h>

#include "backend/array.hpp"
#include "backend/exec.hpp"
#include "model/grid.hpp"

namespace floe {

/// The 2x2x2 trilinear stencil of one sample point.
struct Stencil {
  Index base;   // linear index of the lowest corner
  int b[3];     // its global (i, j, k)
  double f[3];  // fractional offsets in [0, 1] along x, y, z
};

/// \brief Stencil of the point at grid coordinates (gx, gy, gz): its position
/// over h, less the offset of the samples (see stencil).
FLOE_HD inline Stencil stencil_at(const GridView& v, double gx, double gy, double gz) {
  double g[3] = {gx, gy, gz};
  Stencil s;
  for (int a = 0; a < 3; ++a) {
    int lo = v.lo[a] - kGhost, hi = v.lo[a] - kGhost + v.ex[a] - 2;  // keep base+1 in the extent
    double fl = floor(g[a]);
    int bi = int(fl);
    double f = g[a] - fl;
    if (bi < lo) bi = lo, f = 0;
    if (bi > hi) bi = hi, f = 1;
    s.b[a] = bi;
    s.f[a] = f;
  }
  s.base = v.idx(s.b[0], s.b[1], s.b[2]);
  return s;
}

/// \brief Stencil of position (x, y, z) [m] on the grid whose samples sit at
/// (i + off) h per axis: off = 0 on the normal axis of a face grid, 1/2 elsewhere.
FLOE_HD inline Stencil stencil(const GridView& v, double x, double y, double z, double ox,
                               double oy, double oz) {
  return stencil_at(v, x / v.h - ox, y / v.h - oy, z / v.h - oz);
}

/// \brief Offsets of the sample points of face grid `axis` (or cell centres for axis < 0).
FLOE_HD inline void sample_offset(int axis, double& ox, double& oy, double& oz) {
  ox = axis == 0 ? 0.0 : 0.5;
  oy = axis == 1 ? 0.0 : 0.5;
  oz = axis == 2 ? 0.0 : 0.5;
}

/// \brief The stencils of one position on the three face grids (the position
/// divided by h once for all three).
FLOE_HD inline void face_stencils(const GridView& v, double x, double y, double z, Stencil s[3]) {
  double g[3] = {x / v.h, y / v.h, z / v.h};
  for (int a = 0; a < 3; ++a) {
    double ox, oy, oz;
    sample_offset(a, ox, oy, oz);
    s[a] = stencil_at(v, g[0] - ox, g[1] - oy, g[2] - oz);
  }
}

/// \brief Calls f(index, weight) for the 8 corners of s on an index space
/// whose lowest corner is `base` and whose y and z strides are sy and sz (a
/// block's tile of the grid, or the grid itself: for_corners). The axis
/// weights are computed once.
template <class F>
FLOE_HD inline void for_corners_at(const Stencil& s, Index base, Index sy, Index sz, F f) {
  double wx[2] = {1 - s.f[0], s.f[0]}, wy[2] = {1 - s.f[1], s.f[1]}, wz[2] = {1 - s.f[2], s.f[2]};
  for (int dz = 0; dz < 2; ++dz)
    for (int dy = 0; dy < 2; ++dy) {
      Index row = base + dy * sy + dz * sz;
      f(row, wx[0] * wy[dy] * wz[dz]);
      f(row + 1, wx[1] * wy[dy] * wz[dz]);
    }
}

/// \brief Calls f(index, weight) for the 8 corners of s on the grid.
template <class F>
FLOE_HD inline void for_corners(const GridView& v, const Stencil& s, F f) {
  for_corners_at(s, s.base, v.stride(1), v.stride(2), f);
}

/// \brief Trilinear interpolation of two fields at the same stencil (g2p's
/// new and old velocity).
FLOE_HD inline void interpolate_pair(const GridView& v, const Stencil& s, const double* f1,
                                     const double* f2, double& r1, double& r2) {
  double a = 0, b = 0;
  for_corners(v, s, [&](Index l, double w) {
    a += w * f1[l];
    b += w * f2[l];
  });
  r1 = a, r2 = b;
}

/// \brief Trilinear interpolation of field at s (g2p gather).
FLOE_HD inline double interpolate(const GridView& v, const Stencil& s, const double* field) {
  double r = 0;
  for_corners(v, s, [&](Index l, double w) { r += w * field[l]; });
  return r;
}

/// \brief Three read-only face fields, passed to kernels by value.
struct ConstFaceFields {
  const double* c[3];
};

/// \brief Two face velocity fields at a point (g2p: after and before the step's grid update).
FLOE_HD inline void sample_velocity_pair(const GridView& v, ConstFaceFields u, ConstFaceFields u0,
                                         double x, double y, double z, double out[3],
                                         double out0[3]) {
  Stencil s[3];
  face_stencils(v, x, y, z, s);
  for (int a = 0; a < 3; ++a) interpolate_pair(v, s[a], u.c[a], u0.c[a], out[a], out0[a]);
}

/// \brief The grid velocity at a point: each component from its own face grid.
FLOE_HD inline void sample_velocity(const GridView& v, ConstFaceFields u, double x, double y,
                                    double z, double out[3]) {
  Stencil s[3];
  face_stencils(v, x, y, z, s);
  for (int a = 0; a < 3; ++a) out[a] = interpolate(v, s[a], u.c[a]);
}

/// \brief Trilinear interpolation of field at s and its gradient there: the sum
/// of the samples times grad w_i. For multilinear weights grad w_i = D_p^-1 w_i
/// (x_i - x_p), so this is APIC's B_p D_p^-1 (Jiang et al. 2015, Sec. 5.3), the
/// affine part that p2g's splat takes back (`Splat` with an affine field).
FLOE_HD inline double interpolate_with_gradient(const GridView& v, const Stencil& s,
                                                const double* field, double grad[3]) {
  double wx[2] = {1 - s.f[0], s.f[0]}, wy[2] = {1 - s.f[1], s.f[1]}, wz[2] = {1 - s.f[2], s.f[2]};
  const double dw[2] = {-1.0 / v.h, 1.0 / v.h};
  double r = 0, g[3] = {0, 0, 0};
  for (int dz = 0; dz < 2; ++dz)
    for (int dy = 0; dy < 2; ++dy)
      for (int dx = 0; dx < 2; ++dx) {
        double u = field[s.base + dx + dy * v.stride(1) + dz * v.stride(2)];
        r += wx[dx] * wy[dy] * wz[dz] * u;
        g[0] += dw[dx] * wy[dy] * wz[dz] * u;
        g[1] += wx[dx] * dw[dy] * wz[dz] * u;
        g[2] += wx[dx] * wy[dy] * dw[dz] * u;
      }
  for (int k = 0; k < 3; ++k) grad[k] = g[k];
  return r;
}

/// \brief The grid velocity at a point and its gradient, a row per component
/// (APIC's g2p: the particle takes both).
FLOE_HD inline void sample_velocity_affine(const GridView& v, ConstFaceFields u, double x, double y,
                                           double z, double out[3], double c[3][3]) {
  Stencil s[3];
  face_stencils(v, x, y, z, s);
  for (int a = 0; a < 3; ++a) out[a] = interpolate_with_gradient(v, s[a], u.c[a], c[a]);
}

/// \brief APIC's affine part of a motion turning at w, v = V + w x (x - c): its
/// gradient [w]x, a row per velocity component.
FLOE_HD inline void spin_affine(double wx, double wy, double wz, Vec3f c[3]) {
  c[0] = Vec3f{0.0f, float(-wz), float(wy)};
  c[1] = Vec3f{float(wz), 0.0f, float(-wx)};
  c[2] = Vec3f{float(-wy), float(wx), 0.0f};
}

/// \brief Eq. 3 on one component: the particle's new velocity, FLIP (its own
/// plus the grid's change u_new - u_old) blended with PIC (the grid's u_new) by
/// the FLIP ratio.
FLOE_HD inline double flip_pic(double vp, double u_new, double u_old, double ratio) {
  double flip = vp + (u_new - u_old);
  return ratio * flip + (1 - ratio) * u_new;
}

}  // namespace floe
