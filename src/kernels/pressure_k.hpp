// Point functions of the pressure projection with a ghost-fluid free surface.
// Scaled pressure P = p dt / (rho h): the face update is u -= P_1 - P_0.
#pragma once
#include "backend/exec.hpp"
#include "model/grid.hpp"
#include "kernels/faces_k.hpp"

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
/// (the ghost pressure is P (1 - 1/theta)); with `ghost` false theta is 1 (the
/// value 0 at the air cell's centre: the density projection's).
FLOE_HD inline double pressure_diagonal(const GridView& v, const int* cell, const double* frac,
                                        const double* const coef[3], Index l, bool ghost = true) {
  double d = 0;
  for (int a = 0; a < 3; ++a)
    for (int s = -1; s <= 1; s += 2) {
      Index m = l + s * v.stride(a);
      double c = coef[a][s < 0 ? l : m];
      if (cell[m] == kLiquid) d += c;
      if (cell[m] == kAir) d += ghost ? c / ghost_theta(frac[l], frac[m]) : c;
    }
  return d;
}

/// \brief h times the divergence of the face velocities of cell l (outflow positive).
FLOE_HD inline double cell_divergence(const GridView& v, const double* const u[3], Index l) {
  double d = 0;
  for (int a = 0; a < 3; ++a) d += u[a][l + v.stride(a)] - u[a][l];
  return d;
}

/// \brief h times the divergence of cell l where mesh obstacles cut its faces
/// (Batty et al. 2007): through each face its open share moves at the liquid's
/// velocity and the rest at the obstacle's (`wall`, null where none moves).
FLOE_HD inline double cut_divergence(const GridView& v, const double* const u[3],
                                     const double* const open[3], const double* const wall[3],
                                     Index l) {
  double d = 0;
  for (int a = 0; a < 3; ++a)
    for (int s = 0; s < 2; ++s) {
      Index f = l + s * v.stride(a);
      double w = wall ? wall[a][f] : 0.0;
      d += (s ? 1 : -1) * (open[a][f] * u[a][f] + (1 - open[a][f]) * w);
    }
  return d;
}

/// \brief Scaled pressure of cell m seen from its liquid neighbour l: its own
/// value if liquid, the ghost-fluid value if air.
FLOE_HD inline double side_pressure(const int* cell, const double* frac, const double* P, Index m,
                                    Index l) {
  if (cell[m] == kLiquid) return P[m];
  return P[l] * (1.0 - 1.0 / ghost_theta(frac[l], frac[m]));
}

/// \brief The density projection's target for cell l (project_density): the
/// share s of its deviation from rest, s (f - 1), in cell widths of outflow.
/// Over-full cells always give it back; an under-full one draws particles in
/// only away from the surface (no air beside it), since a surface cell is
/// partly empty by nature. One-sided, the liquid spread into the holes FLIP's
/// noise leaves and never came back: 13 % over its volume in 3 s of the
/// floating block.
FLOE_HD inline double density_target(const GridView& v, const int* cell, const double* frac,
                                     Index l, double s) {
  double f = frac[l];
  if (f < 1.0)
    for (int a = 0; a < 3; ++a)
      if (cell[l - v.stride(a)] == kAir || cell[l + v.stride(a)] == kAir) return 0.0;
  return s * (f - 1.0);
}

/// \brief Sec. 3.1 on face `axis` at l (between cells l - stride and l): a wall
/// face takes the wall's velocity 0 (or a moving obstacle's), or with `kept`
/// keeps the one it holds (hold_liquid set it: the wall's, or a parting
/// body's); a face beside liquid loses the scaled
/// pressure difference, u -= coef (P_1 - P_0), each side's pressure its own if
/// liquid, its ghost-fluid value if air. Returns whether the face holds a
/// value now (the extrapolation fills the others).
FLOE_HD inline bool projected_face(const GridView& v, const int* solid, const int* cell,
                                   const double* frac, const double* P, double coef, int axis,
                                   Index l, double& u, double wall = 0.0, bool kept = false) {
  if (!has_low_cell(v, axis, l)) return false;
  Index m = l - v.stride(axis);
  if (boundary_face(v, solid, axis, l)) {
    if (!kept) u = wall;  // the wall's normal velocity: 0, or a moving obstacle's
    return true;
  }
  if (!fluid_face(v, cell, axis, l)) return false;
  u -= coef * (side_pressure(cell, frac, P, l, m) - side_pressure(cell, frac, P, m, l));
  return true;
}

/// \brief The push the last projection's pressure P gave face `axis` at l,
/// -(P_1 - P_0) per unit coef, into `push`; false where the face is not
/// between two cells that held an unknown (the solve leaves P 0 in air and
/// solid cells) or a wall or a closed mesh face bounds it. From P and the
/// walls alone: the cells' kinds are rebuilt after the step, and a restart
/// has none.
FLOE_HD inline bool carried_push(const GridView& v, const int* solid, const double* shut,
                                 const double* P, int axis, Index l, double& push) {
  if (!has_low_cell(v, axis, l) || solid[l] != 0 || solid[l - v.stride(axis)] != 0) return false;
  double p0 = P[l - v.stride(axis)], p1 = P[l];
  if (p0 == 0.0 || p1 == 0.0 || (shut && shut[l] == 0)) return false;
  push = p0 - p1;
  return true;
}

// The combined solve of the two-phase (MultiFLIP) run: every open cell is an
// unknown; the density jumps at the liquid surface (ghost fluid, Kang, Fedkiw
// & Liu 2000).

/// \brief Share of the span between the centres of cells m and l (neighbours
/// across one face) that lies in liquid: 1 or 0 away from the surface, theta
/// across it.
FLOE_HD inline double liquid_share(const int* cell, const double* frac, Index m, Index l) {
  bool lm = cell[m] == kLiquid, ll = cell[l] == kLiquid;
  if (lm == ll) return lm ? 1.0 : 0.0;
  return lm ? ghost_theta(frac[m], frac[l]) : ghost_theta(frac[l], frac[m]);
}

/// \brief rho_ref / rho of the face between m and l: the liquid's own face
/// density (liquid_coef = rho_ref / rho_liquid) blended with the air's by the
/// liquid share of the span.
FLOE_HD inline double two_phase_coef(double share, double liquid_coef, double air_coef) {
  return 1.0 / (share / liquid_coef + (1.0 - share) / air_coef);
}

}  // namespace floe
