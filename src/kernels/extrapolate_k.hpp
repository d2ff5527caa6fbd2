// Point function of the velocity extrapolation: the faces next to the liquid
// take, layer by layer, the mean of their valid neighbours, so that g2p and
// the advection read a velocity past the surface (and the walls).
#pragma once
#include "backend/exec.hpp"

namespace floe {

/// \brief Layer s at face l (its six neighbours in the storage): where l has
/// no value yet, the mean of its neighbours valid before this layer (mark 1,
/// or 2 + an earlier layer; a face of this layer is marked 2 + s, so no face
/// of the layer reads another of it), of u into `out` and, where `w` is given,
/// of w from the same faces into `out_w` (one scan of the marks for both).
/// False where l is valid or no neighbour is.
FLOE_HD inline bool grown_faces(const double* u, const double* w, const int* valid, Index l,
                                Index sy, Index sz, int mark, double& out, double& out_w) {
  if (valid[l]) return false;
  // Most faces are far from the liquid: one test of all six marks first.
  if ((valid[l - 1] | valid[l + 1] | valid[l - sy] | valid[l + sy] | valid[l - sz] |
       valid[l + sz]) == 0)
    return false;
  const Index step[3] = {1, sy, sz};
  double sum = 0, sum_w = 0;
  int n = 0;
  for (int a = 0; a < 3; ++a)
    for (int d = -1; d <= 1; d += 2) {
      Index m = l + d * step[a];
      if (valid[m] != 0 && valid[m] < mark) {
        sum += u[m], ++n;
        if (w) sum_w += w[m];
      }
    }
  if (n == 0) return false;
  out = sum / n;
  if (w) out_w = sum_w / n;
  return true;
}

/// \brief grown_faces of one component.
FLOE_HD inline bool grown_face(const double* u, const int* valid, Index l, Index sy, Index sz,
                               int mark, double& out) {
  double unused = 0;
  return grown_faces(u, nullptr, valid, l, sy, sz, mark, out, unused);
}

}  // namespace floe
