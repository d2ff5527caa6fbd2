// Point functions of shape matching (Eqs. 11, 13, 15, 16) and the clamp of
// Fig. 9, over one body's row of the goal table (BodyGoalRow).
#pragma once
#include "backend/exec.hpp"
#include "kernels/vec_k.hpp"

namespace floe {

/// \brief q~ = [q, q_x^2, q_y^2, q_z^2, q_x q_y, q_y q_z, q_z q_x] (Eq. 11).
FLOE_HD inline void quadratic_terms(double qx, double qy, double qz, double t[9]) {
  t[0] = qx, t[1] = qy, t[2] = qz, t[3] = qx * qx, t[4] = qy * qy, t[5] = qz * qz;
  t[6] = qx * qy, t[7] = qy * qz, t[8] = qz * qx;
}

/// \brief How a body's particles take their velocity from the goal (the
/// values of Constraint).
enum class VelocityRule : int { eq16 = 0, pbd = 1, rigid_motion = 2, eq16_turning = 3 };

/// \brief What the shape-matching kernel reads of one body this step.
struct BodyGoalRow {
  double C[27] = {};  // Eq. 13: g = C q~ + c, 3 x 9 row-major ([R 0 0] when rigid)
  Vec3d c;            // the body's centre of mass x_cm
  double alpha = 0;   // Eq. 15's stiffness; 0 for a body without members
  VelocityRule rule = VelocityRule::eq16;
  Vec3d V, omega;        // rigid_motion, eq16_turning: the body's velocity and spin
  double R[9] = {}, R0[9] = {};  // eq16_turning: the body's rotation now and at the step's start
  Vec3d com, com0;               // eq16_turning: its centre of mass now and at the step's start
  bool clamped = false;  // Fig. 9: particles resting in [clamp_lo, clamp_hi] are held
  Vec3d clamp_lo, clamp_hi, rest_com;
};

/// \brief Eq. 13: the goal position g = C q~ + x_cm of rest offset q.
FLOE_HD inline Vec3d goal_position(const BodyGoalRow& t, const Vec3d& q) {
  double qt[9];
  quadratic_terms(q.x, q.y, q.z, qt);
  Vec3d g = t.c;
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 9; ++k) g[r] += t.C[9 * r + k] * qt[k];
  return g;
}

/// \brief Eq. 15: the position moved the share alpha of the way to its goal.
FLOE_HD inline Vec3d toward_goal(const Vec3d& x, const Vec3d& g, double alpha) {
  return x + alpha * (g - x);
}

/// \brief M x and M^T x for a row-major 3 x 3 M.
FLOE_HD inline Vec3d times(const double M[9], const Vec3d& x) {
  return Vec3d(M[0] * x.x + M[1] * x.y + M[2] * x.z, M[3] * x.x + M[4] * x.y + M[5] * x.z,
               M[6] * x.x + M[7] * x.y + M[8] * x.z);
}
FLOE_HD inline Vec3d times_transposed(const double M[9], const Vec3d& x) {
  return Vec3d(M[0] * x.x + M[3] * x.y + M[6] * x.z, M[1] * x.x + M[4] * x.y + M[7] * x.z,
               M[2] * x.x + M[5] * x.y + M[8] * x.z);
}

/// \brief The particle's velocity after matching from its matched position xs,
/// its start-of-step position x0 and its grid velocity v: Eq. 16 (the mean of
/// v and the position change over dt), the position change alone (PBD), the
/// body's rigid motion V + omega x (xs - c), or Eq. 16 in the frame that turns
/// with the body (eq16_turning): there a particle turning with the body is at
/// rest, so the body's own motion V + omega x r is kept whole and Eq. 16
/// averages what is left, the particle's velocity relative to that motion and
/// its move relative to the body's frame (both in the rest frame's axes).
/// Eq. 16 in the world frame averages a velocity along the start's tangent with
/// a chord, which lags the body's turn and takes its spin.
FLOE_HD inline Vec3d matched_velocity(const BodyGoalRow& t, const Vec3d& xs, const Vec3d& x0,
                                      const Vec3d& v, double dt) {
  if (t.rule == VelocityRule::rigid_motion) return t.V + cross(t.omega, xs - t.c);
  if (t.rule == VelocityRule::eq16_turning) {
    Vec3d r0 = x0 - t.com0, r = xs - t.com;
    Vec3d own = times_transposed(t.R0, v - t.V - cross(t.omega, r0));
    Vec3d move = (times_transposed(t.R, r) - times_transposed(t.R0, r0)) / dt;
    return t.V + cross(t.omega, r) + times(t.R, 0.5 * (own + move));
  }
  Vec3d moved = (xs - x0) / dt;
  return t.rule == VelocityRule::pbd ? moved : 0.5 * (v + moved);
}

/// \brief Fig. 9: a particle whose rest position lies in the body's clamped
/// box is held there at rest; returns whether it was.
FLOE_HD inline bool hold_clamped(const BodyGoalRow& t, const Vec3d& q, Vec3d& xs, Vec3d& vs) {
  if (!t.clamped) return false;
  Vec3d at = t.rest_com + q;
  for (int r = 0; r < 3; ++r)
    if (at[r] < t.clamp_lo[r] || at[r] > t.clamp_hi[r]) return false;
  xs = at, vs = Vec3d{};
  return true;
}

}  // namespace floe
