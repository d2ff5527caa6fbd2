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

}  // namespace floe
