// Classification of MAC faces from the cell kinds on either side.
#pragma once
#include <cmath>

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

/// \brief The share of a square face that the mesh obstacles leave open
/// (Batty, Bertails & Bridson 2007), from their signed distance at its four
/// corners taken in turn around it: the region phi >= 0 with the surface
/// straight between the edges' crossings (exact for a plane), its area by the
/// shoelace rule. Where two opposite corners are open and the other two closed,
/// the corners' mean says whether the open region joins across the middle or
/// is two corner triangles. Below kLeastOpen the face counts as closed.
constexpr double kLeastOpen = 1e-3;
FLOE_HD inline double open_share(const double phi[4]) {
  const double cx[4] = {0, 1, 1, 0}, cy[4] = {0, 0, 1, 1};
  bool open[4];
  for (int c = 0; c < 4; ++c) open[c] = phi[c] >= 0;
  double share;
  bool saddle = open[0] == open[2] && open[1] == open[3] && open[0] != open[1];
  if (saddle && phi[0] + phi[1] + phi[2] + phi[3] < 0) {
    // Two open corners apart: each a triangle out to its edges' crossings.
    share = 0;
    for (int c = open[0] ? 0 : 1; c < 4; c += 2) {
      double next = phi[c] / (phi[c] - phi[(c + 1) & 3]);
      double prev = phi[c] / (phi[c] - phi[(c + 3) & 3]);
      share += 0.5 * next * prev;
    }
  } else {
    double x[8], y[8];
    int n = 0;
    for (int c = 0; c < 4; ++c) {
      int d = (c + 1) & 3;
      if (open[c]) x[n] = cx[c], y[n] = cy[c], ++n;
      if (open[c] != open[d]) {
        double t = phi[c] / (phi[c] - phi[d]);
        x[n] = cx[c] + t * (cx[d] - cx[c]), y[n] = cy[c] + t * (cy[d] - cy[c]), ++n;
      }
    }
    share = 0;
    for (int i = 0; i < n; ++i) {
      int j = i + 1 < n ? i + 1 : 0;
      share += 0.5 * (x[i] * y[j] - x[j] * y[i]);
    }
  }
  return share < kLeastOpen ? 0.0 : (share > 1 ? 1.0 : share);
}

/// \brief The share of a cell's volume the mesh obstacles leave open, from
/// their signed distance phi at its centre: a plane's, 1/2 + phi / h, within [0, 1].
FLOE_HD inline double cell_open_share(double phi, double h) {
  return fmin(1.0, fmax(0.0, 0.5 + phi / h));
}

/// \brief The node lattice of the mesh obstacles' corner distances
/// (MacGrid::corner): one node more than the extent's cells on each axis, node
/// (i, j, k) the low corner of cell (i, j, k) in local coordinates.
struct CornerView {
  Index n0, n1;
  FLOE_HD explicit CornerView(const GridView& v) : n0(v.ex[0] + 1), n1(v.ex[1] + 1) {}
  FLOE_HD Index at(Index i, Index j, Index k) const { return (k * n1 + j) * n0 + i; }
};

/// \brief The open share of the low face on `axis` of the cell at local
/// (i, j, k) (side 1: its high face), from the corner distances.
FLOE_HD inline double cell_face_share(const GridView& v, const double* corner, int axis, int side,
                                      const int c[3]) {
  CornerView n(v);
  int b = (axis + 1) % 3, d = (axis + 2) % 3;
  double phi[4];
  for (int q = 0; q < 4; ++q) {
    int at[3] = {c[0], c[1], c[2]};
    at[axis] += side;
    at[b] += (q == 1 || q == 2) ? 1 : 0;  // around the face: (0,0) (1,0) (1,1) (0,1)
    at[d] += q >= 2 ? 1 : 0;
    phi[q] = corner[n.at(at[0], at[1], at[2])];
  }
  return open_share(phi);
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
