// Point functions of solid contact (Eqs. 17-20 for solid particles): the walls
// shrunk by lambda h, the obstacles grown by it, and the other bodies' volumes.
#pragma once
#include "backend/exec.hpp"
#include "model/grid.hpp"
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

/// \brief Fig. 4a's friction on a soft body's particle the walls moved by
/// `pushed` (keep_off_walls): its velocity along the wall, on every axis it
/// was not pushed along, loses the share d.
FLOE_HD inline void wall_friction(double u[3], const double pushed[3], double d) {
  for (int a = 0; a < 3; ++a)
    if (pushed[a] == 0) u[a] *= 1.0 - d;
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

/// Per wall direction of wall_push_share, what a wall's contact row holds:
/// the push (kg m/s), its moment about the body's centre (3), and over the
/// particles it pushes their count, their offsets from the centre along the
/// wall's two other axes, and those offsets squared (the patch it touches).
constexpr int kWallRow = 9;

/// \brief Adds one particle's share of the six walls' pushes (wall_push_share's
/// out) at offset r from its body's centre to the six contact rows.
FLOE_HD inline void wall_contact_rows(const double push[6], const Vec3d& r,
                                      double out[6 * kWallRow]) {
  for (int w = 0; w < 6; ++w) {
    int a = w / 2, t1 = (a + 1) % 3, t2 = (a + 2) % 3;
    double* o = out + kWallRow * w;
    Vec3d f;
    f[a] = (w % 2 ? -1.0 : 1.0) * push[w];
    Vec3d m = cross(r, f);
    double on = push[w] > 0 ? 1.0 : 0.0;
    o[0] = push[w], o[1] = m.x, o[2] = m.y, o[3] = m.z;
    o[4] = on, o[5] = on * r[t1], o[6] = on * r[t2];
    o[7] = on * r[t1] * r[t1], o[8] = on * r[t2] * r[t2];
  }
}

/// \brief The angular impulse with which wall w holds a rigid body resting on
/// it against turning. The wall's push `kept` (kg m/s along its normal, this
/// step) may act anywhere in its contact patch (row, summed over the body; on
/// each axis along the wall its offsets' mean +- sqrt(3) deviations, a uniform
/// strip's ends), not only where the pressure put it: moved from there towards
/// where it cancels the body's angular momentum L along the wall, as far as
/// the patch reaches. A body flat on a wall with its centre over the patch
/// stops turning under any torque less than tips it; a body on an edge (a
/// patch of no width) still turns about the edge.
FLOE_HD inline Vec3d patch_turn(const double row[kWallRow], int w, double kept, const Vec3d& L) {
  int a = w / 2, t1 = (a + 1) % 3, t2 = (a + 2) % 3;
  double n = row[4], sk = (w % 2 ? -1.0 : 1.0) * kept, sp = (w % 2 ? -1.0 : 1.0) * row[0];
  if (!(n > 0) || !(kept > 0) || !(row[0] > 0)) return Vec3d{};
  // A push s P e_a at offset d along (t1, t2) has the moment s P (d2 e_t1 - d1 e_t2).
  double from[2] = {-row[1 + t2] / sp, row[1 + t1] / sp};  // the centre of pressure
  double want[2] = {from[0] + L[t2] / sk, from[1] - L[t1] / sk};
  double d[2];
  for (int k = 0; k < 2; ++k) {
    double mean = row[5 + k] / n, var = row[7 + k] / n - mean * mean;
    double half = sqrt(3.0 * (var > 0 ? var : 0.0));
    double at =
        want[k] < mean - half ? mean - half : (want[k] > mean + half ? mean + half : want[k]);
    d[k] = at - from[k];
  }
  Vec3d turn;
  turn[t1] = sk * d[1], turn[t2] = -sk * d[0];
  return turn;
}

/// \brief r turned by the rotation vector theta (its axis, its angle in
/// radians): Rodrigues' formula.
FLOE_HD inline Vec3d turned(const Vec3d& theta, const Vec3d& r) {
  double angle = sqrt(dot(theta, theta));
  if (!(angle > 0)) return r;
  Vec3d k = theta / angle;
  double c = cos(angle), s = sin(angle);
  return c * r + s * cross(k, r) + ((1 - c) * dot(k, r)) * k;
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
