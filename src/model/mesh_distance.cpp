// A closed mesh as a collider: its signed distance on a lattice of points
// (OpenVDB's mesh-to-level-set).
#include <openvdb/openvdb.h>
#include <openvdb/tools/MeshToVolume.h>

#include "model/mesh.hpp"

namespace floe {

std::vector<double> signed_distance(const TriangleMesh& m, double h,
                                    const std::array<double, 3>& origin,
                                    const std::array<int, 3>& n, int band) {
  openvdb::initialize();
  // Index (i, j, k) is the point origin + (i, j, k) h.
  openvdb::math::Transform::Ptr xf = openvdb::math::Transform::createLinearTransform(h);
  xf->postTranslate(openvdb::Vec3d(origin[0], origin[1], origin[2]));
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
  for (const auto& v : m.vertices) points.emplace_back(float(v[0]), float(v[1]), float(v[2]));  // world space
  for (const auto& t : m.triangles) triangles.emplace_back(t[0], t[1], t[2]);
  std::vector<openvdb::Vec4I> quads;
  openvdb::FloatGrid::Ptr sdf = openvdb::tools::meshToSignedDistanceField<openvdb::FloatGrid>(
      *xf, points, triangles, quads, float(band), float(band));
  openvdb::FloatGrid::ConstAccessor at = sdf->getConstAccessor();
  std::vector<double> out(std::size_t(n[0]) * n[1] * n[2]);
  std::size_t l = 0;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) out[l++] = double(at.getValue(openvdb::Coord(i, j, k)));
  return out;
}

}  // namespace floe
