// Closed triangle meshes (OBJ, STL) as body shapes, filled by an inside test,
// and as static colliders, by their signed distance (mesh_distance.cpp).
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

/// \brief The box from lo to hi as a closed mesh of its six faces, two
/// triangles each, wound outwards (a moving box obstacle is this mesh).
TriangleMesh box_mesh(const std::array<double, 3>& lo, const std::array<double, 3>& hi);

/// \brief The edges that do not join exactly two triangles (0: the mesh is closed).
long long open_edges(const TriangleMesh& m);

/// \brief The signed distance to a closed mesh (negative inside), in m, at the
/// points origin + (i, j, k) h, i < n[0], j < n[1], k < n[2] (x fastest):
/// OpenVDB's level set of the mesh on that lattice, exact within `band` points
/// of the surface and +-band h beyond it (the sign by flood fill).
std::vector<double> signed_distance(const TriangleMesh& m, double h,
                                    const std::array<double, 3>& origin,
                                    const std::array<int, 3>& n, int band);

/// \brief For each axis a, per cell of the lattice of n cells whose centres
/// are (first + (i, j, k) + 1/2) h (x fastest): 1 where the line from the centre of
/// the cell below along a to its own crosses the mesh's surface twice or more,
/// so that a part thinner than the cells lies across the face between them
/// (mesh_crossings.cpp), else 0 (and 0 for the first cell along a).
std::array<std::vector<unsigned char>, 3> crossed_twice(const TriangleMesh& m, double h,
                                                        const std::array<int, 3>& first,
                                                        const std::array<int, 3>& n);

/// \brief Reads an OBJ (v / f lines, polygons fanned into triangles) or an STL
/// (ASCII or binary) file; throws std::runtime_error naming the file and line.
TriangleMesh read_mesh(const std::string& path);

}  // namespace floe
