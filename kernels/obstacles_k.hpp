// Static box obstacles, passed to kernels by value.
#pragma once
#include "floe/exec.hpp"

namespace floe {

constexpr int kMaxObstacles = 16;

struct ObstacleList {
  int n = 0;
  double lo[kMaxObstacles][3], hi[kMaxObstacles][3];

  /// \brief True when p lies strictly inside obstacle o.
  FLOE_HD bool inside(int o, const double p[3]) const {
    for (int a = 0; a < 3; ++a)
      if (!(p[a] > lo[o][a] && p[a] < hi[o][a])) return false;
    return true;
  }
  /// \brief Moves p out of every obstacle it is in, through the nearest face
  /// that is not on a wall of the domain [0, top].
  FLOE_HD void push_out(double p[3], double margin, const double top[3]) const {
    for (int o = 0; o < n; ++o) {
      if (!inside(o, p)) continue;
      int best = -1;
      double d = 1e300, to = 0;
      for (int a = 0; a < 3; ++a) {
        double dl = p[a] - lo[o][a], dh = hi[o][a] - p[a];
        if (dl < d && lo[o][a] > 0) d = dl, best = a, to = lo[o][a] - margin;
        if (dh < d && hi[o][a] < top[a]) d = dh, best = a, to = hi[o][a] + margin;
      }
      if (best >= 0) p[best] = to;
    }
  }
};

/// \brief The open domain: walls at 0 and size, a hair inside (eps) so every
/// stencil stays in the grid, and the static obstacles.
struct DomainBox {
  double hi[3];
  double eps;
  ObstacleList obs;

  /// \brief Moves p inside the walls and out of every obstacle.
  FLOE_HD void keep(double p[3]) const {
    for (int a = 0; a < 3; ++a) p[a] = p[a] < eps ? eps : (p[a] > hi[a] - eps ? hi[a] - eps : p[a]);
    obs.push_out(p, eps, hi);
  }
};

}  // namespace floe
