// Where a body is now: its rest shape carried by the last match (R, c), so a
// fluid particle can be tested against the body's volume in rest space.
#pragma once
#include <math.h>

#include "backend/exec.hpp"

namespace floe {

struct BodyFrame {
  int kind;             // ShapeKind of the seeding shape: 0 box, 1 sphere, 2 cylinder
  int axis;             // cylinder axis
  double lo[3], hi[3];  // box
  double center[3], radius, height, inner;  // sphere, cylinder (a tube when inner > 0)
  double R[9];                              // rotation of the last match, row-major
  double c[3];                              // centre of mass now
  double rest_com[3];                       // centre of mass at rest
  double v[3];                              // velocity of the centre of mass
};

/// \brief World point x into the frame's rest space: q = R^T (x - c) + x_cm^0.
FLOE_HD inline void to_rest_space(const BodyFrame& f, const double x[3], double q[3]) {
  double d[3] = {x[0] - f.c[0], x[1] - f.c[1], x[2] - f.c[2]};
  for (int r = 0; r < 3; ++r)
    q[r] = f.R[r] * d[0] + f.R[3 + r] * d[1] + f.R[6 + r] * d[2] + f.rest_com[r];
}

/// \brief If rest-space point q lies inside the frame's box, moves it onto the
/// face that rest-space point t lies beyond (the face the line from the box's
/// centre to t leaves by), sets that face's normal n and returns true.
FLOE_HD inline bool push_out_of_box(const BodyFrame& f, double q[3], const double t[3],
                                    double n[3]) {
  n[0] = n[1] = n[2] = 0;
  for (int a = 0; a < 3; ++a)
    if (!(q[a] > f.lo[a] && q[a] < f.hi[a])) return false;
  int best = 0;
  double reach = -1;
  for (int a = 0; a < 3; ++a) {
    double half = 0.5 * (f.hi[a] - f.lo[a]), off = t[a] - 0.5 * (f.lo[a] + f.hi[a]);
    double r = half > 0 ? fabs(off) / half : 0;
    if (r > reach) reach = r, best = a;
  }
  bool up = t[best] >= 0.5 * (f.lo[best] + f.hi[best]);
  q[best] = up ? f.hi[best] : f.lo[best];
  n[best] = up ? 1 : -1;
  return true;
}

/// \brief If rest-space point q lies inside the frame's shape, moves it onto the
/// surface plus `margin`, sets the outward rest-space normal n and returns true.
FLOE_HD inline bool push_to_surface(const BodyFrame& f, double q[3], double margin, double n[3]) {
  n[0] = n[1] = n[2] = 0;
  if (f.kind > 2) return false;  // meshes, melting bodies: contact by Eqs. 19-20 only
  if (f.kind == 0) {
    int best = -1;
    double d = 1e300, to = 0, sign = 0;
    for (int a = 0; a < 3; ++a) {
      if (!(q[a] > f.lo[a] && q[a] < f.hi[a])) return false;
      if (q[a] - f.lo[a] < d) d = q[a] - f.lo[a], best = a, to = f.lo[a] - margin, sign = -1;
      if (f.hi[a] - q[a] < d) d = f.hi[a] - q[a], best = a, to = f.hi[a] + margin, sign = 1;
    }
    q[best] = to;
    n[best] = sign;
    return true;
  }
  double r[3] = {q[0] - f.center[0], q[1] - f.center[1], q[2] - f.center[2]};
  if (f.kind == 1) {
    double len = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    if (len >= f.radius) return false;
    if (len == 0) r[0] = 1, len = 1;
    for (int a = 0; a < 3; ++a) {
      n[a] = r[a] / len;
      q[a] = f.center[a] + n[a] * (f.radius + margin);
    }
    return true;
  }
  double radial2 = 0;
  for (int a = 0; a < 3; ++a)
    if (a != f.axis) radial2 += r[a] * r[a];
  double rad = sqrt(radial2), half = 0.5 * f.height;
  if (rad >= f.radius || rad <= f.inner || fabs(r[f.axis]) >= half) return false;
  if (f.inner > 0 && rad - f.inner < f.radius - rad && rad - f.inner < half - fabs(r[f.axis])) {
    // Inside a tube's wall, nearer its inner face: back into the bore.
    for (int a = 0; a < 3; ++a)
      if (a != f.axis) n[a] = -r[a] / rad, q[a] = f.center[a] - n[a] * (f.inner - margin);
  } else if (f.radius - rad < half - fabs(r[f.axis])) {
    if (rad == 0) r[f.axis == 0 ? 1 : 0] = 1, rad = 1;
    for (int a = 0; a < 3; ++a)
      if (a != f.axis) n[a] = r[a] / rad, q[a] = f.center[a] + n[a] * (f.radius + margin);
  } else {
    n[f.axis] = r[f.axis] < 0 ? -1 : 1;
    q[f.axis] = f.center[f.axis] + n[f.axis] * (half + margin);
  }
  return true;
}

}  // namespace floe
