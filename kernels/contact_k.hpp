// Point functions of solid contact (Eqs. 17-20 for solid particles): the walls
// shrunk by lambda h, the obstacles grown by it, and the other bodies' volumes.
#pragma once
#include "floe/exec.hpp"
#include "floe/grid.hpp"
#include "kernels/body_frame_k.hpp"
#include "kernels/obstacles_k.hpp"
#include "kernels/vec_k.hpp"

namespace floe {

/// \brief Moves solid point q inside the walls shrunk to [lo, hi] (Eq. 17) and
/// out of the obstacles grown by `grow`; adds the move to pushed (P_0 - P of
/// Eq. 18) and stops the velocity u where it points into what pushed it.
FLOE_HD inline void keep_off_walls(double q[3], double u[3], double lo, const double hi[3],
                                   const ObstacleList& obs, const double top[3], double grow,
                                   double pushed[3]) {
  for (int a = 0; a < 3; ++a) {
    double to = q[a] < lo ? lo : (q[a] > hi[a] ? hi[a] : q[a]);
    if (to == q[a]) continue;
    pushed[a] += to - q[a];
    // The particle stops moving into the wall: a goal past the wall (a
    // rotated body's corner) would otherwise feed Eq. 16 a velocity that
    // grows every step; the bounce is the body's, Eq. 18.
    if ((to - q[a]) * u[a] < 0) u[a] = 0;
    q[a] = to;
  }
  if (obs.n == 0) return;
  double before[3] = {q[0], q[1], q[2]};
  obs.push_out(q, 0.0, top, grow);
  for (int a = 0; a < 3; ++a) {
    double d = q[a] - before[a];
    if (d == 0) continue;
    pushed[a] += d;
    if (d * u[a] < 0) u[a] = 0;
  }
}

/// \brief Index of the owned cell that holds point p, or -1 where this rank
/// does not own it.
FLOE_HD inline Index owned_cell_of(const GridView& v, const Vec3f& p) {
  int i = int(floor(p.x / v.h)), j = int(floor(p.y / v.h)), k = int(floor(p.z / v.h));
  return v.owned(i, j, k) ? v.idx(i, j, k) : -1;
}

/// \brief True when cell l has a wall or an obstacle (a static solid cell) across
/// one of its faces.
FLOE_HD inline bool beside_solid(const GridView& v, const int* solid, Index l) {
  for (int a = 0; a < 3; ++a)
    if (solid[l - v.stride(a)] || solid[l + v.stride(a)]) return true;
  return false;
}

/// \brief The push of the walls and obstacles (static solid cells) on one of
/// the n particles in liquid cell l, from the scaled pressure P of l on each of
/// its solid faces: out[2 a] from the solid below on axis a (along +a),
/// out[2 a + 1] from the solid above (along -a), in units of rho_ref h^3
/// (momentum; u -= P_1 - P_0 on a face holds rho h^3 of mass at rho_ref / rho).
FLOE_HD inline void wall_push_share(const GridView& v, const int* solid, double P, int n, Index l,
                                    double out[6]) {
  for (int a = 0; a < 3; ++a)
    for (int s = 0; s < 2; ++s)
      out[2 * a + s] = n > 0 && solid[l + (s ? 1 : -1) * v.stride(a)] ? P / n : 0.0;
}

/// \brief If world point x of a solid lies inside the volume of the body of
/// frame f, moves it out by half the depth (the other body's particles move
/// out of this one by the other half) and returns true with the outward
/// world normal n. A box is left through the face that faces `toward` (the
/// other body's centre of mass, world): every particle of one body then leaves
/// through the same face, where the nearest face would send the particles
/// along its edges out sideways.
FLOE_HD inline bool leave_body(const BodyFrame& f, double x[3], const double toward[3],
                               double n[3]) {
  double q[3], t[3], nr[3];
  to_rest_space(f, x, q);
  to_rest_space(f, toward, t);
  bool in = f.kind == 0 ? push_out_of_box(f, q, t, nr) : push_to_surface(f, q, 0.0, nr);
  if (!in) return false;
  for (int r = 0; r < 3; ++r) q[r] -= f.rest_com[r];
  for (int r = 0; r < 3; ++r) {
    double to = f.c[r] + f.R[3 * r] * q[0] + f.R[3 * r + 1] * q[1] + f.R[3 * r + 2] * q[2];
    x[r] += 0.5 * (to - x[r]);
    n[r] = f.R[3 * r] * nr[0] + f.R[3 * r + 1] * nr[1] + f.R[3 * r + 2] * nr[2];
  }
  return true;
}

/// \brief Eqs. 19-20 for a fluid particle of mass m at x moving v whose nearest
/// solid particle is at xs moving vs: when the two approach along the normal
/// n = (x - xs) / |x - xs|, the fluid loses its normal relative velocity (Eq. 19)
/// and `impulse` is what the body takes for it, f dt = m v_n n (Eq. 20). Returns
/// false, changing nothing, when they separate.
FLOE_HD inline bool stop_penetration(const Vec3d& x, Vec3d& v, const Vec3d& xs, const Vec3d& vs,
                                     double m, Vec3d& impulse) {
  Vec3d d = x - xs;
  double len = sqrt(dot(d, d));
  if (!(len > 0)) return false;
  Vec3d n = d / len;
  double vn = dot(v - vs, n);
  if (vn >= 0) return false;  // separating: no penetration
  v = v - vn * n;
  impulse = (m * vn) * n;
  return true;
}

}  // namespace floe
