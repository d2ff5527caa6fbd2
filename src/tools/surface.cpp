#include "tools/surface.hpp"

#include <openvdb/openvdb.h>
#include <openvdb/tools/LevelSetFilter.h>
#include <openvdb/tools/LevelSetMeasure.h>
#include <openvdb/tools/LevelSetRebuild.h>
#include <openvdb/tools/ParticlesToLevelSet.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

namespace floe {

namespace fs = std::filesystem;

namespace {

/// The particle list OpenVDB's rasteriser reads: positions and one radius.
struct Particles {
  using PosType = openvdb::Vec3R;
  const std::vector<float>& xyz;
  double radius;
  size_t size() const { return xyz.size() / 3; }
  void getPos(size_t n, openvdb::Vec3R& p) const {
    p = {xyz[3 * n], xyz[3 * n + 1], xyz[3 * n + 2]};
  }
  void getPosRad(size_t n, openvdb::Vec3R& p, openvdb::Real& r) const {
    getPos(n, p);
    r = radius;
  }
};

}  // namespace

double SurfaceMesh::volume() const {
  double v = 0;
  for (const auto& t : triangles) {
    const auto &a = points[t[0]], &b = points[t[1]], &c = points[t[2]];
    v += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
         a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  return std::abs(v) / 6.0;
}

bool SurfaceMesh::closed_manifold() const {
  std::map<std::pair<int, int>, int> edges;
  for (const auto& t : triangles)
    for (int e = 0; e < 3; ++e) {
      int a = t[e], b = t[(e + 1) % 3];
      ++edges[{std::min(a, b), std::max(a, b)}];
    }
  for (const auto& e : edges)
    if (e.second != 2) return false;
  return !triangles.empty();
}

SurfaceMesh particles_to_surface(const std::vector<float>& xyz, double spacing,
                                 const std::string& vdb, int smooth) {
  openvdb::initialize();
  SurfaceMesh mesh;
  if (xyz.empty()) return mesh;
  double voxel = 0.5 * spacing;
  auto grid = openvdb::createLevelSet<openvdb::FloatGrid>(voxel, 4.0);
  Particles list{xyz, spacing};
  openvdb::tools::particlesToSdf(list, *grid);
  // The union of the spheres' distances is a distance only near the surface;
  // rebuilt from its zero crossing it is one everywhere in the band. Spheres of
  // one spacing overlap into a solid; the contour half a spacing inside their
  // union is where the particles' volume ends, and the mesh is drawn there.
  grid = openvdb::tools::levelSetRebuild(*grid, 0.0f, 4.0f);
  float iso = float(-0.5 * spacing);
  if (smooth > 0) {
    // Mean-curvature flow takes the particle-sized bumps first (their curvature
    // is highest) and leaves flat surfaces and sheets flat; it shrinks what is
    // curved, so the mesh moves out by the volume lost over the area (to first
    // order), which gives back the volume of the unsmoothed surface.
    double before = openvdb::tools::levelSetVolume(*grid);
    openvdb::tools::LevelSetFilter<openvdb::FloatGrid> filter(*grid);
    for (int i = 0; i < smooth; ++i) filter.meanCurvature();
    double after = openvdb::tools::levelSetVolume(*grid), area = openvdb::tools::levelSetArea(*grid);
    if (area > 0) iso += float((before - after) / area);
  }
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> tris;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(*grid, points, tris, quads, iso, 0.0);
  for (const auto& p : points) mesh.points.push_back({p[0], p[1], p[2]});
  // OpenVDB winds its faces clockwise seen from outside; reverse to outward normals.
  for (const auto& t : tris) mesh.triangles.push_back({int(t[0]), int(t[2]), int(t[1])});
  for (const auto& q : quads) {
    mesh.triangles.push_back({int(q[0]), int(q[2]), int(q[1])});
    mesh.triangles.push_back({int(q[0]), int(q[3]), int(q[2])});
  }
  if (!vdb.empty()) {
    grid->setName("surface");
    openvdb::io::File(vdb + ".tmp").write({grid});
    fs::rename(vdb + ".tmp", vdb);
  }
  return mesh;
}

void write_ply(const std::string& path, const SurfaceMesh& mesh) {
  std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << "ply\nformat binary_little_endian 1.0\ncomment floe surface\n"
        << "element vertex " << mesh.points.size() << "\nproperty float x\nproperty float y\n"
        << "property float z\nelement face " << mesh.triangles.size()
        << "\nproperty list uchar int vertex_indices\nend_header\n";
    out.write(reinterpret_cast<const char*>(mesh.points.data()),
              std::streamsize(mesh.points.size() * sizeof(mesh.points[0])));
    for (const auto& t : mesh.triangles) {
      unsigned char three = 3;
      out.write(reinterpret_cast<const char*>(&three), 1);
      out.write(reinterpret_cast<const char*>(t.data()), sizeof(t));
    }
    if (!out) throw std::runtime_error("cannot write " + tmp);
  }
  fs::rename(tmp, path);
}

SurfaceMesh obstacle_surface(const FrameData& d) {
  SurfaceMesh mesh;
  for (size_t v = 0; v + 2 < d.obstacle_vertices.size(); v += 3)
    mesh.points.push_back({float(d.obstacle_vertices[v]), float(d.obstacle_vertices[v + 1]),
                           float(d.obstacle_vertices[v + 2])});
  for (size_t t = 0; t + 2 < d.obstacle_triangles.size(); t += 3)
    mesh.triangles.push_back(
        {d.obstacle_triangles[t], d.obstacle_triangles[t + 1], d.obstacle_triangles[t + 2]});
  return mesh;
}

int mesh_frames(const std::string& out, MPI_Comm comm, int smooth) {
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  std::vector<std::string> frames;
  fs::path dir = fs::path(out) / "frames";
  if (!fs::is_directory(dir)) throw std::runtime_error("no frames in " + dir.string());
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".h5") frames.push_back(e.path().string());
  std::sort(frames.begin(), frames.end());
  fs::path meshes = fs::path(out) / "meshes";
  if (rank == 0) fs::create_directories(meshes);
  MPI_Barrier(comm);
  int written = 0;
  for (size_t f = rank; f < frames.size(); f += size) {
    FrameData d = read_frame(frames[f]);
    // Sec. 4.3: the fluid (liquids, immiscible ones too) and the solids apart; no air.
    std::vector<float> phase[2];
    for (size_t p = 0; p < d.material.size(); ++p) {
      int kind = d.material_kind.empty() ? kKindLiquid : d.material_kind[d.material[p]];
      if (kind == kKindAir) continue;
      bool solid = kind == kKindSolid && (d.body.empty() || d.body[p] >= 0);
      phase[solid].insert(phase[solid].end(), &d.position[3 * p], &d.position[3 * p] + 3);
    }
    std::string stem = fs::path(frames[f]).stem().string();  // frame_NNNNNN
    std::string number = stem.substr(stem.find('_') + 1);
    const char* names[2] = {"fluid", "solid"};
    for (int s = 0; s < 2; ++s) {
      if (phase[s].empty()) continue;
      std::string base = (meshes / (std::string(names[s]) + "_" + number)).string();
      write_ply(base + ".ply", particles_to_surface(phase[s], d.spacing, base + ".vdb", smooth));
      ++written;
    }
    // The mesh obstacles as the frame placed them (a moving one where it was at
    // the frame's time), so a renderer finds liquid and collider side by side.
    if (!d.obstacle_triangles.empty()) {
      write_ply((meshes / ("obstacles_" + number + ".ply")).string(), obstacle_surface(d));
      ++written;
    }
  }
  int total = 0;
  MPI_Allreduce(&written, &total, 1, MPI_INT, MPI_SUM, comm);
  return total;
}

}  // namespace floe
