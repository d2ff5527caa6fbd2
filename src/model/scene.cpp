#include "model/scene.hpp"

#include <cmath>

#include "model/mesh.hpp"

namespace floe {

SceneError::SceneError(const std::string& f, int l, const std::string& k, const std::string& m)
    : std::runtime_error(f + ":" + std::to_string(l) + ": " + k + ": " + m),
      file(f),
      key(k),
      line(l) {}

int Scene::material_index(const std::string& name) const {
  for (size_t i = 0; i < materials.size(); ++i)
    if (materials[i].name == name) return int(i);
  return -1;
}

bool Shape::contains(const Vec3& p) const {
  switch (kind) {
    case ShapeKind::box:
      return p[0] >= lo[0] && p[0] <= hi[0] && p[1] >= lo[1] && p[1] <= hi[1] && p[2] >= lo[2] &&
             p[2] <= hi[2];
    case ShapeKind::sphere: {
      double d2 = 0;
      for (int a = 0; a < 3; ++a) d2 += (p[a] - center[a]) * (p[a] - center[a]);
      return d2 <= radius * radius;
    }
    case ShapeKind::cylinder: {
      double d2 = 0;
      for (int a = 0; a < 3; ++a)
        if (a != axis) d2 += (p[a] - center[a]) * (p[a] - center[a]);
      return d2 <= radius * radius && d2 >= inner_radius * inner_radius &&
             std::abs(p[axis] - center[axis]) <= 0.5 * height;
    }
    case ShapeKind::mesh:
      return mesh->contains(p);
  }
  return false;
}

Vec3 Shape::middle() const {
  if (kind != ShapeKind::box) return center;
  return {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
}

namespace {
using Quat = std::array<double, 4>;  // w, x, y, z

/// Rotation by `angle` rad about the unit axis n.
Quat about(const Vec3& n, double angle) {
  double s = std::sin(angle / 2);
  return {std::cos(angle / 2), n[0] * s, n[1] * s, n[2] * s};
}

Quat times(const Quat& a, const Quat& b) {
  return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
          a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
          a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
          a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
}

/// Degrees about x, then y, then z.
Quat from_degrees(const Vec3& r) {
  const double k = M_PI / 180;
  return times(about({0, 0, 1}, r[2] * k), times(about({0, 1, 0}, r[1] * k), about({1, 0, 0}, r[0] * k)));
}

Quat slerp(Quat a, const Quat& b, double s) {
  double d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
  if (d < 0) {  // the short way round
    for (double& c : a) c = -c;
    d = -d;
  }
  Quat q;
  if (d > 0.9995) {
    for (int i = 0; i < 4; ++i) q[i] = a[i] + s * (b[i] - a[i]);
  } else {
    double th = std::acos(d), wa = std::sin((1 - s) * th) / std::sin(th), wb = std::sin(s * th) / std::sin(th);
    for (int i = 0; i < 4; ++i) q[i] = wa * a[i] + wb * b[i];
  }
  double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (double& c : q) c /= n;
  return q;
}

void to_matrix(const Quat& q, double R[9]) {
  double w = q[0], x = q[1], y = q[2], z = q[3];
  double m[9] = {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
                 2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
                 2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
  for (int i = 0; i < 9; ++i) R[i] = m[i];
}
}  // namespace

Pose Motion::at(double t) const {
  Pose p;
  switch (kind) {
    case Kind::none:
      break;
    case Kind::velocity:
      for (int a = 0; a < 3; ++a) p.offset[a] = velocity[a] * t;
      break;
    case Kind::oscillate:
      for (int a = 0; a < 3; ++a) p.offset[a] = amplitude[a] * std::sin(2 * M_PI * t / period);
      break;
    case Kind::spin: {
      double w = std::sqrt(spin[0] * spin[0] + spin[1] * spin[1] + spin[2] * spin[2]);
      for (int a = 0; a < 3; ++a) p.pivot[a] = pivot[a];
      if (w > 0) to_matrix(about({spin[0] / w, spin[1] / w, spin[2] / w}, w * t), p.R);
      break;
    }
    case Kind::keyframes: {
      for (int a = 0; a < 3; ++a) p.pivot[a] = centre[a];
      size_t i = 0;
      while (i + 1 < keys.size() && keys[i + 1].time <= t) ++i;
      const Key& a = keys[i];
      const Key& b = keys[std::min(i + 1, keys.size() - 1)];
      double s = b.time > a.time ? std::min(1.0, std::max(0.0, (t - a.time) / (b.time - a.time))) : 0.0;
      if (t <= keys.front().time) s = 0;
      for (int c = 0; c < 3; ++c) p.offset[c] = a.offset[c] + s * (b.offset[c] - a.offset[c]);
      to_matrix(slerp(from_degrees(a.rotation), from_degrees(b.rotation), s), p.R);
      break;
    }
  }
  return p;
}

}  // namespace floe
