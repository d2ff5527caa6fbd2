// Point function of the velocity extrapolation: the faces next to the liquid
// take, layer by layer, the mean of their valid neighbours, so that g2p and
// the advection read a velocity past the surface (and the walls).
#pragma once
#include "backend/exec.hpp"

namespace floe {

/// \brief Layer s of one component at face l (its six neighbours in the storage):
/// where l has no value yet, the mean of its neighbours valid before this
/// layer (mark 1, or 2 + an earlier layer; a face of this layer is marked
/// 2 + s, so no face of the layer reads another of it). False where l is
/// valid or no neighbour is.
FLOE_HD inline bool grown_face(const double* u, const int* valid, Index l, Index sy, Index sz,
                               int mark, double& out) {
  if (valid[l]) return false;
  // Most faces are far from the liquid: one test of all six marks first.
  if ((valid[l - 1] | valid[l + 1] | valid[l - sy] | valid[l + sy] | valid[l - sz] |
       valid[l + sz]) == 0)
    return false;
  const Index step[3] = {1, sy, sz};
  double sum = 0;
  int n = 0;
  for (int a = 0; a < 3; ++a)
    for (int d = -1; d <= 1; d += 2) {
      Index m = l + d * step[a];
      if (valid[m] != 0 && valid[m] < mark) sum += u[m], ++n;
    }
  if (n == 0) return false;
  out = sum / n;
  return true;
}

}  // namespace floe
