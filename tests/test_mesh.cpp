// Mesh bodies: the inside test fills a closed mesh with its own volume.
#include <gtest/gtest.h>

#include <cmath>

#include "model/mesh.hpp"
#include "model/scene.hpp"
#include "helpers.hpp"

namespace {

/// Volume enclosed by a closed mesh (divergence theorem).
double enclosed_volume(const floe::TriangleMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles) {
    const auto &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
    v += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
         a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  return std::abs(v) / 6;
}

}  // namespace

TEST(Mesh, BunnyIsFilledWithItsVolume) {
  floe::TriangleMesh m = floe::read_mesh(floe::test::source_dir() + "/runs/bunny.obj");
  EXPECT_EQ(m.vertices.size(), 1839u);
  m.place({0, 0, 0}, 1.0);
  const double step = 1.0 / 32;
  long inside = 0;
  for (double x = m.lo[0] + step / 2; x < m.hi[0]; x += step)
    for (double y = m.lo[1] + step / 2; y < m.hi[1]; y += step)
      for (double z = m.lo[2] + step / 2; z < m.hi[2]; z += step) inside += m.contains({x, y, z});
  double filled = inside * step * step * step, exact = enclosed_volume(m);
  EXPECT_NEAR(filled / exact, 1.0, 0.03) << filled << " vs " << exact << " m^3";
  EXPECT_FALSE(m.contains({m.hi[0] + 0.1, 0, 0}));
}

TEST(Mesh, SceneNamesAMissingMeshFile) {
  try {
    floe::test::scene_from(R"(
domain: {size: [1, 1, 1], cell_size: 0.125}
materials: {plastic: {density: 800, mode: rigid}}
bodies:
  - {shape: mesh, file: no_such.obj, center: [0.5, 0.5, 0.5], size: 0.5, material: plastic}
time: {frames: 1, fps: 30}
)");
    FAIL();
  } catch (const floe::SceneError& e) {
    EXPECT_EQ(e.key, "bodies[0].file");
    EXPECT_EQ(e.line, 5);
    EXPECT_NE(std::string(e.what()).find("no_such.obj"), std::string::npos);
  }
}
