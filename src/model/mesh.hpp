// Closed triangle meshes (OBJ, STL) as body shapes, filled by an inside test.
#pragma once
#include <array>
#include <string>
#include <vector>

namespace floe {

struct TriangleMesh {
  std::vector<std::array<double, 3>> vertices;
  std::vector<std::array<int, 3>> triangles;
  std::array<double, 3> lo{}, hi{};  // bounding box

  /// \brief Inside by the generalised winding number (Jacobson et al. 2013):
  /// robust to small gaps and slivers of a scanned mesh such as the bunny.
  bool contains(const std::array<double, 3>& p) const;
  /// \brief Scales about the bounding-box centre so the largest side is `size`,
  /// then moves that centre to `center`.
  void place(const std::array<double, 3>& center, double size);
};

/// \brief Reads an OBJ (v / f lines, polygons fanned into triangles) or an STL
/// (ASCII or binary) file; throws std::runtime_error naming the file and line.
TriangleMesh read_mesh(const std::string& path);

}  // namespace floe
