// Surfaces from particles (floe mesh): closed, the right volume, fluid and
// solid apart.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "floe/run.hpp"
#include "floe/surface.hpp"
#include "helpers.hpp"

namespace fs = std::filesystem;

TEST(Surface, SphereOfParticlesMeshesClosedWithItsVolume) {
  // Particles on the lattice of 8 per cell, inside a sphere of 16 spacings.
  const double s = 0.0125, R = 0.2, c = 0.25;
  std::vector<float> xyz;
  for (int k = 0; k < 40; ++k)
    for (int j = 0; j < 40; ++j)
      for (int i = 0; i < 40; ++i) {
        double p[3] = {(i + 0.5) * s, (j + 0.5) * s, (k + 0.5) * s};
        double r2 = 0;
        for (double x : p) r2 += (x - c) * (x - c);
        if (r2 < R * R)
          for (double x : p) xyz.push_back(float(x));
      }
  floe::SurfaceMesh m = floe::particles_to_surface(xyz, s);
  EXPECT_TRUE(m.closed_manifold());
  const double sphere = 4.0 / 3.0 * M_PI * R * R * R;
  EXPECT_NEAR(m.volume() / sphere, 1.0, 0.03) << "mesh " << m.volume() << " m^3";
  std::printf("sphere of %zu particles: mesh volume / sphere volume = %.4f\n", xyz.size() / 3,
              m.volume() / sphere);
}

TEST(Surface, FluidAndSolidMeshesAreSeparateFiles) {
  FLOE_REQUIRE_BACKEND();
  long long pid = getpid();
  MPI_Bcast(&pid, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  std::string out = (fs::temp_directory_path() / ("floe_mesh_" + std::to_string(pid))).string();
  floe::Scene s = floe::load_scene(floe::test::source_dir() + "/runs/validation/floating_block.yaml",
                                   {"time.frames=1"});
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::RunOptions opt;
  opt.out = out;
  opt.quiet = true;
  floe::run(sim, opt);
  EXPECT_EQ(floe::mesh_frames(out, MPI_COMM_WORLD), 4);  // 2 frames x fluid and solid
  if (floe::test::world_rank() != 0) return;
  for (const char* f : {"fluid_000000.ply", "solid_000000.ply", "fluid_000001.ply",
                        "solid_000001.ply", "fluid_000001.vdb", "solid_000001.vdb"})
    EXPECT_TRUE(fs::exists(out + "/meshes/" + f)) << f;
  fs::remove_all(out);
}
