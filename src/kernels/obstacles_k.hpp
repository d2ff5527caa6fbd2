// Static box obstacles, passed to kernels by value.
#pragma once
#include "backend/exec.hpp"

namespace floe {

constexpr int kMaxObstacles = 16;

struct ObstacleList {
  int n = 0;
  double lo[kMaxObstacles][3], hi[kMaxObstacles][3];

  /// \brief True when p lies strictly inside obstacle o grown by `grow`.
  FLOE_HD bool inside(int o, const double p[3], double grow = 0) const {
    for (int a = 0; a < 3; ++a)
      if (!(p[a] > lo[o][a] - grow && p[a] < hi[o][a] + grow)) return false;
    return true;
  }
  /// \brief Moves p out of every obstacle grown by `grow` that it is in, to
  /// `margin` past the nearest face that is not on a wall of the domain [0, top].
  /// Solids keep out of the obstacles grown by lambda h, as out of the walls
  /// shrunk by it (Eq. 17); fluid keeps out of the obstacles themselves.
  FLOE_HD void push_out(double p[3], double margin, const double top[3], double grow = 0) const {
    for (int o = 0; o < n; ++o) {
      if (!inside(o, p, grow)) continue;
      int best = -1;
      double d = 1e300, to = 0;
      for (int a = 0; a < 3; ++a) {
        double l = lo[o][a] - grow, u = hi[o][a] + grow;
        double dl = p[a] - l, dh = u - p[a];
        if (dl < d && lo[o][a] > 0) d = dl, best = a, to = l - margin;
        if (dh < d && hi[o][a] < top[a]) d = dh, best = a, to = u + margin;
      }
      if (best >= 0) p[best] = to;
    }
  }
};

/// \brief The domain: walls at 0 and size, a hair inside (eps) so every
/// stencil stays in the grid, and the static obstacles. An open face
/// (domain.open) lets the free liquid's particles pass up to `past` beyond it,
/// where drain removes them at the step's end.
struct DomainBox {
  double hi[3];
  double eps;
  double past[6];  // per face (2 a + side): how far past it a free particle may go; -eps if closed
  ObstacleList obs;

  /// \brief Moves p inside the walls and out of every obstacle.
  FLOE_HD void keep(double p[3]) const {
    for (int a = 0; a < 3; ++a) p[a] = p[a] < eps ? eps : (p[a] > hi[a] - eps ? hi[a] - eps : p[a]);
    obs.push_out(p, eps, hi);
  }
  /// \brief keep for a particle of the free liquid: past an open face it may go.
  FLOE_HD void keep_free(double p[3]) const {
    for (int a = 0; a < 3; ++a) {
      double l = -past[2 * a], u = hi[a] + past[2 * a + 1];
      p[a] = p[a] < l ? l : (p[a] > u ? u : p[a]);
    }
    obs.push_out(p, eps, hi);
  }
};

}  // namespace floe
