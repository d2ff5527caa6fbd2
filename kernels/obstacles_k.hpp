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
  /// \brief Moves p out of every obstacle it is in, through the nearest face.
  FLOE_HD void push_out(double p[3], double margin) const {
    for (int o = 0; o < n; ++o) {
      if (!inside(o, p)) continue;
      int best = 0;
      double d = 1e300, to = 0;
      for (int a = 0; a < 3; ++a) {
        double dl = p[a] - lo[o][a], dh = hi[o][a] - p[a];
        if (dl < d) d = dl, best = a, to = lo[o][a] - margin;
        if (dh < d) d = dh, best = a, to = hi[o][a] + margin;
      }
      p[best] = to;
    }
  }
};

}  // namespace floe
