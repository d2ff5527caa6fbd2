// Point functions of the heat step (Eq. 21, backward Euler on the cells) and
// of melting (Sec. 5.3).
#pragma once
#include "backend/exec.hpp"
#include "model/grid.hpp"
#include "kernels/materials_k.hpp"

namespace floe {

/// \brief The heat system's cell kinds: unknown (kLiquid: holds particles), out
/// of the system (kAir), or held at a source's temperature, which enters its
/// neighbours' right-hand sides (CellSolver takes only kLiquid as unknowns).
constexpr int kHeldCell = 2;

/// \brief The diffusivity b_f on the face between cells of kinds kl, ko and
/// diffusivities bl, bo: their mean, or the free side's where the other is a
/// held source (a source has no particles to carry a diffusivity).
FLOE_HD inline double face_diffusivity(int kl, int ko, double bl, double bo) {
  if (kl == kHeldCell) return bo;
  if (ko == kHeldCell) return bl;
  return 0.5 * (bl + bo);
}

/// \brief Eq. 21's backward-Euler row of unknown cell l: (m + sum k_f) T_l -
/// sum k_f T_o = m T_l^n + sum over held neighbours k_f T_source, with k_f =
/// dt b_f / h^2 on its six faces (kf[a][l] the low face on axis a). Gives the
/// diagonal and the right-hand side.
FLOE_HD inline void heat_row(const GridView& v, const int* kind, const double* const kf[3],
                             const double* held, double m, double T, Index l, double& diag,
                             double& rhs) {
  diag = m, rhs = m * T;
  for (int a = 0; a < 3; ++a)
    for (int s = -1; s <= 1; s += 2) {
      Index o = l + s * v.stride(a);
      double k = kf[a][s < 0 ? l : o];
      diag += k;
      if (kind[o] == kHeldCell) rhs += k * held[o];
    }
}

/// \brief A particle's new temperature: its own plus the grid's change (FLIP),
/// blended by `ratio` with the new grid temperature (PIC), as Eq. 3 blends
/// velocities.
FLOE_HD inline double blended_temperature(double Tp, double dT_at_p, double T_at_p, double ratio) {
  return ratio * (Tp + dT_at_p) + (1 - ratio) * T_at_p;
}

/// \brief Sec. 5.3: a body particle at or above its material's melting point
/// leaves its body and becomes the material it melts into; returns whether it did.
FLOE_HD inline bool melt_particle(const MaterialTable& t, float T, int& body, int& material) {
  if (body < 0 || T < t.melting_point[material]) return false;
  body = -1;
  material = t.melts_into[material];
  return true;
}

}  // namespace floe
