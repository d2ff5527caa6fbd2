// Surfaces from particles (floe mesh): closed, the right volume, fluid and
// solid apart.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "floe/render.hpp"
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
  floe::Scene s = floe::load_scene(
      floe::test::source_dir() + "/runs/validation/floating_block.yaml", {"time.frames=1"});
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

TEST(Render, ParticlesAppearWhereTheCameraProjectsThem) {
  const double domain[3] = {1, 1, 1};
  floe::Camera cam = floe::default_camera(domain, 320, 240);
  // The target is the domain's centre: it lands in the middle of the picture.
  double centre[3] = {0.5, 0.5, 0.5}, px, py, z;
  ASSERT_TRUE(floe::project(cam, centre, px, py, z));
  EXPECT_NEAR(px, 160, 1e-9);
  EXPECT_NEAR(py, 120, 1e-9);
  // A particle right and low in the domain lands right of and below the centre.
  std::vector<float> xyz = {0.8f, 0.2f, 0.5f};
  double p[3] = {0.8, 0.2, 0.5};
  ASSERT_TRUE(floe::project(cam, p, px, py, z));
  EXPECT_GT(px, 160);
  EXPECT_GT(py, 120);
  floe::Image img = floe::render_particles(cam, xyz, {{{220, 20, 20}}}, 0.02);
  std::array<std::uint8_t, 3> hit = img.at(int(px), int(py)), miss = img.at(10, 10);
  EXPECT_GT(hit[0], 150);
  EXPECT_LT(hit[1], 40);
  EXPECT_EQ(miss[0], miss[1]);  // the grey background
  // Every corner of the domain is in the picture.
  for (int c = 0; c < 8; ++c) {
    double q[3] = {double(c & 1), double((c >> 1) & 1), double(c >> 2)};
    ASSERT_TRUE(floe::project(cam, q, px, py, z));
    EXPECT_TRUE(px >= 0 && px < 320 && py >= 0 && py < 240) << "corner " << c;
  }
}

TEST(Render, FramesBecomePictures) {
  FLOE_REQUIRE_BACKEND();
  long long pid = getpid();
  MPI_Bcast(&pid, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  std::string out = (fs::temp_directory_path() / ("floe_render_" + std::to_string(pid))).string();
  floe::Scene s =
      floe::load_scene(floe::test::source_dir() + "/runs/default.yaml", {"time.frames=1"});
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::RunOptions opt;
  opt.out = out;
  opt.quiet = true;
  opt.preview = 1;  // floe run --preview 1: the newest frame as OUT/preview.png
  floe::run(sim, opt);
  if (floe::test::world_rank() == 0) EXPECT_TRUE(fs::exists(out + "/preview.png"));
  floe::RenderOptions ro;
  ro.width = 160, ro.height = 90;
  EXPECT_EQ(floe::render_frames(out, ro, MPI_COMM_WORLD), 2);
  if (floe::test::world_rank() == 0) {
    EXPECT_TRUE(fs::exists(out + "/render/frame_000001.png"));
    fs::remove_all(out);
  }
}
