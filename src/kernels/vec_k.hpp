// A 3-vector of doubles for kernels, with the operators the equations are
// written in (Vec3f stores particles in float; kernels compute in double).
#pragma once
#include "backend/array.hpp"
#include "backend/exec.hpp"

namespace floe {

struct Vec3d {
  double x = 0, y = 0, z = 0;
  FLOE_HD Vec3d() = default;
  FLOE_HD Vec3d(double a, double b, double c) : x(a), y(b), z(c) {}
  FLOE_HD explicit Vec3d(const Vec3f& v) : x(v.x), y(v.y), z(v.z) {}
  FLOE_HD double operator[](int a) const { return a == 0 ? x : (a == 1 ? y : z); }
  FLOE_HD double& operator[](int a) { return a == 0 ? x : (a == 1 ? y : z); }
  FLOE_HD Vec3f to_float() const { return Vec3f{float(x), float(y), float(z)}; }
};

FLOE_HD inline Vec3d operator+(const Vec3d& a, const Vec3d& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
FLOE_HD inline Vec3d operator-(const Vec3d& a, const Vec3d& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
FLOE_HD inline Vec3d operator*(double s, const Vec3d& a) {
  return {s * a.x, s * a.y, s * a.z};
}
FLOE_HD inline Vec3d operator/(const Vec3d& a, double s) {
  return {a.x / s, a.y / s, a.z / s};
}
FLOE_HD inline double dot(const Vec3d& a, const Vec3d& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
FLOE_HD inline Vec3d cross(const Vec3d& a, const Vec3d& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

}  // namespace floe
