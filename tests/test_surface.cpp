// Surfaces from particles (floe mesh): closed, the right volume, fluid and
// solid apart.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "io/output.hpp"
#include "io/render.hpp"
#include "driver/run.hpp"
#include "setup/make_simulation.hpp"
#include "setup/scene_file.hpp"
#include "tools/surface.hpp"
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

namespace {

/// Particles of a block at rest as seeding places them (jitter 1): one per
/// sub-cell of size s, anywhere inside it (a fixed pseudo-random sequence).
std::vector<float> jittered_block(const int n[3], double s) {
  std::vector<float> xyz;
  unsigned state = 12345;
  auto jitter = [&] {
    state = state * 1664525u + 1013904223u;
    return (state >> 8) / double(1 << 24) - 0.5;
  };
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        double p[3] = {(i + 0.5 + jitter()) * s, (j + 0.5 + jitter()) * s,
                       (k + 0.5 + jitter()) * s};
        for (double x : p) xyz.push_back(float(x));
      }
  return xyz;
}

/// RMS height of the top surface's vertices away from the block's edges, about their mean.
double top_roughness(const floe::SurfaceMesh& m, double top, double lo, double hi) {
  double sum = 0, sum2 = 0;
  int n = 0;
  for (const auto& p : m.points)
    if (p[1] > top - 1.0 * (hi - lo) / 10 && p[0] > lo && p[0] < hi && p[2] > lo && p[2] < hi) {
      sum += p[1], sum2 += p[1] * p[1], ++n;
    }
  return n ? std::sqrt(std::max(0.0, sum2 / n - (sum / n) * (sum / n))) : 0.0;
}

}  // namespace

TEST(Surface, SmoothingFlattensATankAtRestAndKeepsItsVolume) {
  const double s = 0.01;
  const int n[3] = {40, 20, 40};
  std::vector<float> xyz = jittered_block(n, s);
  floe::SurfaceMesh raw = floe::particles_to_surface(xyz, s, "", 0);
  floe::SurfaceMesh smooth = floe::particles_to_surface(xyz, s, "", floe::kDefaultSmooth);
  double top = n[1] * s, lo = 0.1, hi = 0.3;
  double r0 = top_roughness(raw, top, lo, hi), r1 = top_roughness(smooth, top, lo, hi);
  std::printf("tank: top roughness %.4f -> %.4f spacings, volume smoothed / raw %.4f\n", r0 / s,
              r1 / s, smooth.volume() / raw.volume());
  EXPECT_LT(r1, 0.1 * s) << "the surface of a tank at rest is flat to a tenth of a spacing";
  EXPECT_LT(r1, r0);
  EXPECT_NEAR(smooth.volume() / raw.volume(), 1.0, 0.01);
  EXPECT_TRUE(smooth.closed_manifold());
}

TEST(Surface, SmoothingKeepsASphereVolumeAndAThinSheet) {
  const double s = 0.0125, R = 0.2, c = 0.25;
  std::vector<float> sphere, sheet;
  for (int k = 0; k < 40; ++k)
    for (int j = 0; j < 40; ++j)
      for (int i = 0; i < 40; ++i) {
        double p[3] = {(i + 0.5) * s, (j + 0.5) * s, (k + 0.5) * s}, r2 = 0;
        for (double x : p) r2 += (x - c) * (x - c);
        if (r2 < R * R)
          for (double x : p) sphere.push_back(float(x));
        if (j < 2)  // a sheet two particles thick
          for (double x : p) sheet.push_back(float(x));
      }
  floe::SurfaceMesh raw = floe::particles_to_surface(sphere, s, "", 0);
  floe::SurfaceMesh smooth = floe::particles_to_surface(sphere, s, "", floe::kDefaultSmooth);
  EXPECT_NEAR(smooth.volume() / raw.volume(), 1.0, 0.01);
  // The sheet survives: closed, its volume kept, its extent the particles'.
  floe::SurfaceMesh flat = floe::particles_to_surface(sheet, s, "", floe::kDefaultSmooth),
                    flat0 = floe::particles_to_surface(sheet, s, "", 0);
  ASSERT_FALSE(flat.triangles.empty());
  EXPECT_TRUE(flat.closed_manifold());
  EXPECT_NEAR(flat.volume() / flat0.volume(), 1.0, 0.05);
  float x0 = 1e9, x1 = -1e9;
  for (const auto& p : flat.points) x0 = std::min(x0, p[0]), x1 = std::max(x1, p[0]);
  EXPECT_LT(x0, 2 * s);
  EXPECT_GT(x1, 40 * s - 2 * s);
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

TEST(Render, TheCameraFramesWhatIsThereAndDrawsObstacles) {
  FLOE_REQUIRE_BACKEND();
  std::string out = floe::test::shared_dir("frame");
  // Water in one corner of a large tank, an obstacle beside it.
  floe::Scene s = floe::test::scene_from(R"(
domain: {size: [2, 2, 2], cell_size: 0.125}
materials: {water: {density: 1000}}
fluids: [{shape: box, material: water, min: [0, 0, 0], max: [0.5, 0.25, 0.5]}]
obstacles: [{shape: box, min: [0.6, 0, 0], max: [0.7, 0.3, 0.5]}]
time: {frames: 1, fps: 30}
)");
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::run(sim, floe::test::quiet_to(out));
  if (floe::test::world_rank() != 0) return;
  std::string frame = out + "/frames/frame_000001.h5";
  floe::FrameData d = floe::read_frame(frame);
  ASSERT_EQ(d.obstacles.size(), 6u);
  EXPECT_EQ(d.obstacles[0], 0.6);
  EXPECT_EQ(d.obstacles[3], 0.7);
  floe::RenderOptions ro;
  ro.width = 320, ro.height = 180;
  // What is drawn (not the grey backdrop, whose three channels are equal) spans
  // more than half the picture's width or height, over twice what it spans
  // when the camera frames the 2 m domain.
  auto drawn_height = [&](const floe::Image& img) {
    int top = img.height, bottom = -1, left = img.width, right = -1;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        auto c = img.at(x, y);
        if (c[0] == c[1] && c[1] == c[2]) continue;
        top = std::min(top, y), bottom = std::max(bottom, y);
        left = std::min(left, x), right = std::max(right, x);
      }
    if (bottom < top) return 0.0;
    return std::max(double(bottom - top + 1) / img.height, double(right - left + 1) / img.width);
  };
  double framed = drawn_height(floe::render_frame(frame, out, ro));
  ro.camera = floe::default_camera(d.domain, ro.width, ro.height);
  ro.has_camera = true;
  double whole = drawn_height(floe::render_frame(frame, out, ro));
  EXPECT_GT(framed, 0.5);
  EXPECT_LT(whole, 0.5 * framed) << "framed " << framed;
  fs::remove_all(out);
}
