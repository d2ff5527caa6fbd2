// Point functions of shape matching (Eqs. 11, 13, 15, 16).
#pragma once
#include "floe/exec.hpp"

namespace floe {

/// \brief q~ = [q, q_x^2, q_y^2, q_z^2, q_x q_y, q_y q_z, q_z q_x] (Eq. 11).
FLOE_HD inline void quadratic_terms(double qx, double qy, double qz, double t[9]) {
  t[0] = qx, t[1] = qy, t[2] = qz, t[3] = qx * qx, t[4] = qy * qy, t[5] = qz * qz;
  t[6] = qx * qy, t[7] = qy * qz, t[8] = qz * qx;
}

}  // namespace floe
