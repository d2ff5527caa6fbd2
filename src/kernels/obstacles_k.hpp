// Static obstacles, passed to kernels by value: boxes, and closed meshes by
// their signed distance on the grid.
#pragma once
#include <math.h>

#include "backend/exec.hpp"
#include "model/grid.hpp"
#include "model/scene.hpp"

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

/// \brief The trilinear blend of the 8 values about a point: the corner
/// (i, j, k) of the cell at `base` lies at base + i s[0] + j s[1] + k s[2], the
/// point `f` of the way across on each axis; with `grad` (spacing h) its gradient.
FLOE_HD inline double trilinear(const double* phi, Index base, const Index s[3], const double f[3],
                                double* grad = nullptr, double h = 1) {
  double d = 0;
  if (grad) grad[0] = grad[1] = grad[2] = 0;
  for (int c = 0; c < 8; ++c) {
    int o[3] = {c & 1, (c >> 1) & 1, (c >> 2) & 1};
    double w[3], dw[3];
    for (int a = 0; a < 3; ++a) w[a] = o[a] ? f[a] : 1 - f[a], dw[a] = o[a] ? 1 : -1;
    double val = phi[base + o[0] * s[0] + o[1] * s[1] + o[2] * s[2]];
    d += w[0] * w[1] * w[2] * val;
    if (grad) {
      grad[0] += dw[0] * w[1] * w[2] * val / h;
      grad[1] += w[0] * dw[1] * w[2] * val / h;
      grad[2] += w[0] * w[1] * dw[2] * val / h;
    }
  }
  return d;
}

/// \brief The static meshes' signed distance at the cell centres
/// (MacGrid::collider, negative inside); phi is null in a scene without them.
struct ColliderField {
  const double* phi = nullptr;
  GridView v;

  /// \brief The distance at p, trilinear between cell centres, and its gradient.
  FLOE_HD double at(const double p[3], double grad[3]) const {
    int b[3];
    double f[3];
    for (int a = 0; a < 3; ++a) {
      double g = p[a] / v.h - 0.5;
      int lo = v.lo[a] - kGhost, hi = lo + v.ex[a] - 2;
      b[a] = int(floor(g));
      f[a] = g - b[a];
      if (b[a] < lo) b[a] = lo, f[a] = 0;
      if (b[a] > hi) b[a] = hi, f[a] = 1;
    }
    const Index s[3] = {v.stride(0), v.stride(1), v.stride(2)};
    return trilinear(phi, v.idx(b[0], b[1], b[2]), s, f, grad, v.h);
  }
  /// \brief Moves p out of the meshes along the distance's gradient to
  /// `margin` outside (a twentieth of a cell unless told; Newton steps: the
  /// distance is nearly linear there; up to four, for a corner or a wall a few
  /// cells thin). Returns whether it moved p.
  FLOE_HD bool push_out(double p[3], double margin = -1) const {
    if (!phi) return false;
    if (margin < 0) margin = 0.05 * v.h;
    bool moved = false;
    for (int it = 0; it < 4; ++it) {
      double g[3], d = at(p, g);
      if (d >= margin) return moved;
      double n = sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
      if (!(n > 1e-12)) return moved;
      for (int a = 0; a < 3; ++a) p[a] += (margin - d) * g[a] / (n * n);
      moved = true;
    }
    return moved;
  }
};

/// \brief True where a wall, a box or a mesh lies within about a cell of p: a solid
/// cell in the 3 x 3 x 3 block about its cell, or the meshes' distance under
/// 1.5 h there.
FLOE_HD inline bool near_solid(const GridView& v, const int* solid, const ColliderField& mesh,
                               const double p[3]) {
  int c[3];
  for (int a = 0; a < 3; ++a) {
    int lo = v.lo[a] - kGhost + 1, hi = v.lo[a] - kGhost + v.ex[a] - 2;
    c[a] = int(floor(p[a] / v.h));
    c[a] = c[a] < lo ? lo : (c[a] > hi ? hi : c[a]);
  }
  for (int dk = -1; dk <= 1; ++dk)
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di)
        if (solid[v.idx(c[0] + di, c[1] + dj, c[2] + dk)]) return true;
  double grad[3];
  return mesh.phi && mesh.at(p, grad) < 1.5 * v.h;
}

/// \brief Whether a free liquid particle at p moves straight by the velocity
/// g2p read (x + dt u) rather than by RK2 (FlipSettings::move).
FLOE_HD inline bool moves_straight(Move m, const GridView& v, const int* solid,
                                   const ColliderField& mesh, const double p[3]) {
  return m == Move::euler || (m == Move::automatic && !near_solid(v, solid, mesh, p));
}

/// \brief The mesh obstacles' velocity over a step, where a particle meets
/// them: the nearest one's to each cell (MacGrid::mover), its poses at the
/// step's start and end (T[2k], T[2k + 1]; move_obstacles put it at the end).
/// Without moving obstacles (mover null) every velocity is 0.
struct ColliderMotion {
  const int* mover = nullptr;
  const Pose* T = nullptr;
  double inv_dt = 0;
  GridView v;

  /// \brief u = (q - pose_start(pose_end^-1(q))) / dt of the mesh nearest q.
  FLOE_HD void velocity(const double q[3], double u[3]) const {
    u[0] = u[1] = u[2] = 0;
    if (!mover) return;
    int c[3];
    for (int a = 0; a < 3; ++a) {
      int lo = v.lo[a] - kGhost, hi = lo + v.ex[a] - 1, at = int(floor(q[a] / v.h));
      c[a] = at < lo ? lo : (at > hi ? hi : at);
    }
    int k = mover[v.idx(c[0], c[1], c[2])];
    if (k < 0) return;
    double x0[3], xs[3];
    T[2 * k + 1].undo(q, x0);
    T[2 * k].apply(x0, xs);
    for (int a = 0; a < 3; ++a) u[a] = (q[a] - xs[a]) * inv_dt;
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
  ColliderField col;  // static meshes (domain_box with the grid; none without it)

  /// \brief Moves p inside the walls and out of every obstacle; a particle of
  /// the free liquid (`free`) may go `past` an open face (a closed one's past
  /// is -eps: the same bound as the wall's).
  FLOE_HD void keep(double p[3], bool free = false) const {
    // The meshes first: where one meets a wall its gradient may point through it.
    col.push_out(p);
    for (int a = 0; a < 3; ++a) {
      double l = free ? -past[2 * a] : eps, u = hi[a] + (free ? past[2 * a + 1] : -eps);
      p[a] = p[a] < l ? l : (p[a] > u ? u : p[a]);
    }
    obs.push_out(p, eps, hi);
  }
};

}  // namespace floe
