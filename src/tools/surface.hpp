// Surfaces from particles (Sec. 4.3: the fluid's and the solids' apart):
// particles to a narrow-band level set and the level set to a triangle mesh,
// both by OpenVDB; PLY and .vdb files per frame and phase, and the frame's mesh
// obstacles as PLY (floe mesh).
#pragma once
#include <mpi.h>

#include <array>
#include <string>
#include <vector>

#include "io/output.hpp"

namespace floe {

/// Iterations of smoothing floe mesh applies unless told (--smooth N); chosen
/// by measurement (runs/bench/NOTES.md, 2026-12-17).
constexpr int kDefaultSmooth = 8;

struct SurfaceMesh {
  std::vector<std::array<float, 3>> points;
  std::vector<std::array<int, 3>> triangles;
  /// \brief Enclosed volume (divergence theorem; the mesh is closed) [m^3].
  double volume() const;
  /// \brief True when every edge is shared by exactly two triangles.
  bool closed_manifold() const;
};

/// \brief The surface of particles at `xyz` (3 floats each) of spacing s:
/// spheres of radius s rasterised on voxels of s/2, meshed at the level s/2
/// inside their union (so a full block of particles ends half a spacing past
/// its outer particles, where its volume ends). `smooth` iterations of
/// mean-curvature flow (OpenVDB's LevelSetFilter) smooth away the bumps of
/// single particles, the mesh then drawn at the level that keeps the unsmoothed
/// volume; 0 keeps the union of spheres as it is. Writes the level set to `vdb`
/// when that is not empty.
SurfaceMesh particles_to_surface(const std::vector<float>& xyz, double spacing,
                                 const std::string& vdb = "", int smooth = 0);

/// \brief Writes a binary little-endian PLY (through a temporary name).
void write_ply(const std::string& path, const SurfaceMesh& mesh);

/// \brief The mesh obstacles a frame stores, placed at its time (one mesh of them all).
SurfaceMesh obstacle_surface(const FrameData& d);

/// \brief floe mesh: every frame under OUT/frames to OUT/meshes/{fluid,solid}_NNNNNN.{ply,vdb},
/// and, where the scene has mesh obstacles, OUT/meshes/obstacles_NNNNNN.ply at the frame's
/// pose; frames are shared among the ranks of comm; `smooth` as particles_to_surface.
/// Returns the number of meshes written.
int mesh_frames(const std::string& out, MPI_Comm comm, int smooth = kDefaultSmooth);

}  // namespace floe
