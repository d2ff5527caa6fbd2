// Classification of MAC faces from the cell kinds on either side.
#pragma once
#include "backend/exec.hpp"
#include "model/grid.hpp"

namespace floe {

/// \brief Face `axis` at linear index l lies between cells l - stride and l.
/// A face with exactly one solid side carries the solid's velocity (zero for the
/// static walls): no flow through walls and obstacles. `solid` is non-zero in solid cells.
FLOE_HD inline bool boundary_face(const GridView& v, const int* solid, int axis, Index l) {
  return (solid[l - v.stride(axis)] != 0) != (solid[l] != 0);
}

/// \brief Whether velocity u on boundary face l moves the fluid away from the
/// solid side faster than the wall moves (wall): the fluid lies on the high
/// side where the low cell is solid, on the low side otherwise.
FLOE_HD inline bool leaves_wall(const GridView& v, const int* solid, int axis, Index l, double u,
                                double wall) {
  return solid[l - v.stride(axis)] != 0 ? u > wall : u < wall;
}

/// \brief A face inside solid on both sides: no condition, filled by extrapolation.
FLOE_HD inline bool buried_face(const GridView& v, const int* solid, int axis, Index l) {
  return solid[l - v.stride(axis)] != 0 && solid[l] != 0;
}

/// \brief A face the pressure solve updates: no solid side, liquid on at least one.
FLOE_HD inline bool fluid_face(const GridView& v, const int* cell, int axis, Index l) {
  int c0 = cell[l - v.stride(axis)], c1 = cell[l];
  return c0 != kSolid && c1 != kSolid && (c0 == kLiquid || c1 == kLiquid);
}

/// \brief The share of a face between two open cells that the mesh obstacles
/// leave open (Batty, Bertails & Bridson 2007), from their signed distance at
/// the two cells' centres: the distance at the face's centre (their mean, exact
/// for a plane) read as a plane's across the face, 1/2 + phi / h, within [0, 1].
/// Both centres lie outside (a centre inside makes a solid cell), so at least 1/2.
FLOE_HD inline double open_share(double phi_low, double phi_high, double h) {
  double s = 0.5 + 0.5 * (phi_low + phi_high) / h;
  return s < 0 ? 0.0 : (s > 1 ? 1.0 : s);
}

/// \brief True when the face's low neighbour cell is inside the local extent.
FLOE_HD inline bool has_low_cell(const GridView& v, int axis, Index l) {
  // The local coordinate along `axis` is not 0: one 32-bit remainder at most
  // (as in GridView::ijk), where (i, j, k) takes two divisions.
  unsigned u = unsigned(l), plane = unsigned(v.stride(2));
  if (axis == 2) return u >= plane;
  if (axis == 1) return u % plane >= unsigned(v.ex[0]);
  return u % unsigned(v.ex[0]) != 0;
}

/// \brief Whether a cell of face (axis, l), or one of their six neighbours each,
/// is a liquid cell (within the local extent) that holds no body's particle
/// (`body` may be null: none does): a face at a fluid's surface.
FLOE_HD inline bool beside_fluid(const GridView& v, const int* cell, const int* body, int axis,
                                 Index l) {
  Index e0 = v.ex[0], e1 = v.ex[1];
  Index sides[2] = {l - v.stride(axis), l};
  for (Index c : sides) {
    int at[3] = {int(c % e0), int((c / e0) % e1), int(c / (e0 * e1))};
    auto fluid = [&](Index m) { return cell[m] == kLiquid && !(body && body[m]); };
    if (fluid(c)) return true;
    for (int a = 0; a < 3; ++a) {
      if (at[a] > 0 && fluid(c - v.stride(a))) return true;
      if (at[a] + 1 < v.ex[a] && fluid(c + v.stride(a))) return true;
    }
  }
  return false;
}

}  // namespace floe
