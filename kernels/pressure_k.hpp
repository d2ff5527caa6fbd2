// Point functions of the pressure projection with a ghost-fluid free surface.
// Scaled pressure P = p dt / (rho h): the face update is u -= P_1 - P_0.
#pragma once
#include "floe/exec.hpp"
#include "floe/grid.hpp"

namespace floe {

/// \brief Fraction of the face-normal distance from the liquid cell centre to the
/// interface, from the liquid fractions of the liquid and the air cell (the
/// interface sits where the fraction is 1/2). Clamped to keep the system well posed.
FLOE_HD inline double ghost_theta(double f_liquid, double f_air) {
  double t = (f_liquid - 0.5) / (f_liquid - f_air);
  return t < 0.01 ? 0.01 : (t > 1.0 ? 1.0 : t);
}

/// \brief Diagonal of the pressure row of liquid cell l: the face coefficient
/// rho_ref / rho of every non-solid face, over theta where the neighbour is air
/// (the ghost pressure is P (1 - 1/theta)).
FLOE_HD inline double pressure_diagonal(const GridView& v, const int* cell, const double* frac,
                                        const double* const coef[3], Index l) {
  double d = 0;
  for (int a = 0; a < 3; ++a)
    for (int s = -1; s <= 1; s += 2) {
      Index m = l + s * v.stride(a);
      double c = coef[a][s < 0 ? l : m];
      if (cell[m] == kLiquid) d += c;
      if (cell[m] == kAir) d += c / ghost_theta(frac[l], frac[m]);
    }
  return d;
}

/// \brief h times the divergence of the face velocities of cell l (outflow positive).
FLOE_HD inline double cell_divergence(const GridView& v, const double* const u[3], Index l) {
  double d = 0;
  for (int a = 0; a < 3; ++a) d += u[a][l + v.stride(a)] - u[a][l];
  return d;
}

/// \brief Scaled pressure of cell m seen from its liquid neighbour l: its own
/// value if liquid, the ghost-fluid value if air.
FLOE_HD inline double side_pressure(const int* cell, const double* frac, const double* P, Index m,
                                    Index l) {
  if (cell[m] == kLiquid) return P[m];
  return P[l] * (1.0 - 1.0 / ghost_theta(frac[l], frac[m]));
}

}  // namespace floe
