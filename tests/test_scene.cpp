// Scene parsing: values land where they should; every error names line and key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "model/scene.hpp"
#include "helpers.hpp"
#include "setup/scene_file.hpp"

using floe::SceneError;
using floe::test::scene_from;

namespace {

const char* kGood = R"(# a comment
domain:
  size: [1.0, 0.5, 0.25]
  cell_size: 0.125
materials:
  water: {density: 1000}
  oil: {density: 800}
fluids:
  - shape: box
    material: water
    min: [0, 0, 0]
    max: [0.5, 0.25, 0.25]
  - {shape: sphere, material: oil, center: [0.7, 0.3, 0.12], radius: 0.1, velocity: [0, -1, 0]}
obstacles:
  - {shape: box, min: [0.4, 0, 0], max: [0.6, 0.1, 0.25]}
time: {frames: 3, fps: 30}
)";

/// Expects parsing to fail at this line with this key.
void expect_error(const std::string& text, int line, const std::string& key,
                  const std::vector<std::string>& sets = {}) {
  try {
    scene_from(text, sets);
    FAIL() << "no error for key " << key;
  } catch (const SceneError& e) {
    EXPECT_EQ(e.line, line) << e.what();
    EXPECT_EQ(e.key, key) << e.what();
    EXPECT_EQ(e.file, "test.yaml");
  }
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

}  // namespace

TEST(Scene, ReadsEverySection) {
  floe::Scene s = scene_from(kGood);
  EXPECT_EQ(s.cells[0], 8);
  EXPECT_EQ(s.cells[1], 4);
  EXPECT_EQ(s.cells[2], 2);
  ASSERT_EQ(s.materials.size(), 2u);
  EXPECT_EQ(s.materials[1].density, 800);
  ASSERT_EQ(s.fluids.size(), 2u);
  EXPECT_EQ(s.fluids[1].material, 1);
  EXPECT_EQ(s.fluids[1].velocity[1], -1);
  EXPECT_TRUE(s.fluids[1].shape.contains({0.7, 0.3, 0.12}));
  EXPECT_FALSE(s.fluids[1].shape.contains({0.7, 0.41, 0.12}));
  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_EQ(s.time.frames, 3);
  EXPECT_DOUBLE_EQ(s.flip.ratio, 0.95);
}

TEST(Scene, SetOverridesAValue) {
  floe::Scene s = scene_from(kGood, {"time.frames=7", "flip.ratio=0.5", "fluids.1.radius=0.05"});
  EXPECT_EQ(s.time.frames, 7);
  EXPECT_DOUBLE_EQ(s.flip.ratio, 0.5);
  EXPECT_DOUBLE_EQ(s.fluids[1].shape.radius, 0.05);
}

TEST(Scene, TheAutomaticTransferIsApicWhereThereAreBodies) {
  // kGood has no bodies: auto (the default) is FLIP there, APIC with a body.
  floe::Scene none = scene_from(kGood);
  EXPECT_EQ(none.flip.transfer, floe::Transfer::automatic);
  EXPECT_FALSE(none.affine());
  const std::string body = replace(kGood, "  oil: {density: 800}\n",
                                   "  oil: {density: 800}\n  pine: {density: 500, mode: rigid}\n") +
                           "bodies: [{shape: box, material: pine, min: [0.1, 0.3, 0.05], "
                           "max: [0.2, 0.4, 0.15]}]\n";
  EXPECT_TRUE(scene_from(body).affine());
  EXPECT_FALSE(scene_from(body, {"flip.transfer=flip"}).affine());
  EXPECT_TRUE(scene_from(kGood, {"flip.transfer=apic"}).affine());
  expect_error(std::string(kGood) + "flip: {transfer: apci}\n", 17, "flip.transfer");
}

TEST(Scene, UnknownKeyNamesItsLine) {
  expect_error(replace(kGood, "time: {frames: 3, fps: 30}", "time: {frames: 3, fps: 30, fsp: 2}"),
               16, "time.fsp");
  expect_error(replace(kGood, "  cell_size: 0.125", "  cell_size: 0.125\n  sise: 3"), 5,
               "domain.sise");
}

TEST(Scene, ImpossibleValuesAreErrors) {
  expect_error(replace(kGood, "water: {density: 1000}", "water: {density: -1000}"), 6,
               "materials.water.density");
  expect_error(replace(kGood, "time: {frames: 3, fps: 30}",
                       "time: {frames: 3, fps: 30}\nflip: {ratio: 1.5}"),
               17, "flip.ratio");
  expect_error(replace(kGood, "size: [1.0, 0.5, 0.25]", "size: [1.0, 0.0, 0.25]"), 3,
               "domain.size");
  expect_error(replace(kGood, "material: water\n", "material: wter\n"), 10, "fluids[0].material");
  expect_error(replace(kGood, "time: {frames: 3, fps: 30}", "time: {frames: 3, fps: 30, dt: -0.1}"),
               16, "time.dt");
  expect_error(replace(kGood, "radius: 0.1", "radius: .nan"), 13, "fluids[1].radius");
}

TEST(Scene, AShapeThatSeedsNothingIsAnError) {
  // Wholly outside the domain: the sphere moved past x = 1.
  expect_error(replace(kGood, "center: [0.7, 0.3, 0.12]", "center: [1.7, 0.3, 0.12]"), 13,
               "fluids[1]");
  // Thinner than the spacing: one particle a cell at its centre (y = 0.0625 m), a
  // box that ends below it.
  std::string one = replace(kGood, "time: {frames: 3, fps: 30}",
                            "time: {frames: 3, fps: 30}\nflip: {particles_per_cell: 1, jitter: 0}");
  expect_error(replace(one, "max: [0.5, 0.25, 0.25]", "max: [0.5, 0.05, 0.25]"), 9, "fluids[0]");
  EXPECT_NO_THROW(scene_from(replace(one, "max: [0.5, 0.25, 0.25]", "max: [0.5, 0.07, 0.25]")));
  // A flat mesh: a closed box squashed to no thickness holds no point.
  std::string dir = floe::test::shared_dir("flat_mesh"), obj = dir + "/flat.obj";
  if (floe::test::world_rank() == 0) {
    std::filesystem::create_directories(dir);
    std::ofstream f(obj);
    for (int v = 0; v < 8; ++v) f << "v " << (v & 1) << " 0.5 " << ((v >> 2) & 1) << "\n";
    f << "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
  }
  MPI_Barrier(MPI_COMM_WORLD);
  expect_error(replace(kGood, "{shape: sphere, material: oil, center: [0.7, 0.3, 0.12], radius: 0.1,",
                       "{shape: mesh, file: " + obj + ", material: oil, center: [0.7, 0.3, 0.12], "
                       "size: 0.2,"),
               13, "fluids[1]");
  try {
    scene_from(replace(kGood, "center: [0.7, 0.3, 0.12]", "center: [1.7, 0.3, 0.12]"));
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("holds no particle"), std::string::npos) << e.what();
  }
  // A sphere whose centre is outside the domain but that reaches into it seeds.
  EXPECT_NO_THROW(scene_from(replace(kGood, "center: [0.7, 0.3, 0.12]", "center: [1.05, 0.3, 0.12]")));
}

TEST(Scene, ADuplicateKeyAndAnImpossibleSpeedAreErrors) {
  // yaml-cpp keeps one of two equal keys without a word: floe names the second.
  expect_error(replace(kGood, "time: {frames: 3, fps: 30}", "time: {frames: 3, fps: 30, frames: 4}"),
               16, "time.frames");
  expect_error(replace(kGood, "velocity: [0, -1, 0]", "velocity: [0, -1e39, 0]"), 13,
               "fluids[1].velocity[1]");
}

TEST(Scene, BadOverrideAndSyntaxAreErrors) {
  expect_error(kGood, 0, "--set time.frames", {"time.frames"});
  expect_error(kGood, 0, "--set time.frames", {"time.frames=-3"});
  expect_error(kGood, 0, "--set fluids[1].radius", {"fluids.1.radius=-3"});
  expect_error("domain: [1, 2\n", 2, "(syntax)");
}

TEST(Scene, ProbesAndFieldsAreCheckedWhereTheyAreWritten) {
  std::string t = std::string(kGood) + "output: {fields: [pressure, velocity]}\n" +
                  "probes:\n  - {name: wall, at: [0.1, 0.1, 0.1]}\n" +
                  "  - {name: column, from: [0.2, 0, 0.1], to: [0.2, 0.4, 0.1], count: 5}\n";
  floe::Scene s = scene_from(t);
  ASSERT_EQ(s.probes.size(), 2u);
  EXPECT_EQ(s.probes[1].count, 5);
  EXPECT_EQ(s.output.fields, (std::vector<std::string>{"pressure", "velocity"}));
  expect_error(replace(t, "[pressure, velocity]", "[pressure, velcity]"), 17, "output.fields[1]");
  expect_error(replace(t, "[pressure, velocity]", "[temperature]"), 17, "output.fields[0]");
  expect_error(replace(t, "at: [0.1, 0.1, 0.1]", "at: [0.1, 0.6, 0.1]"), 19, "probes[0].at");
  expect_error(replace(t, "name: column", "name: wall"), 20, "probes[1].name");
  expect_error(replace(t, ", count: 5", ""), 20, "probes[1]");
  expect_error(replace(t, "at: [0.1, 0.1, 0.1]", "at: [0.1, 0.1, 0.1], count: 3"), 19, "probes[0]");
}

TEST(Scene, MissingFileIsAnError) {
  try {
    floe::load_scene("/nonexistent/scene.yaml");
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.file, "/nonexistent/scene.yaml");
  }
}

TEST(Scene, EveryShippedSceneParses) {
  namespace fs = std::filesystem;
  int n = 0;
  for (const char* dir : {"/runs", "/runs/validation"})
    for (const auto& e : fs::directory_iterator(floe::test::source_dir() + dir)) {
      if (e.path().extension() != ".yaml") continue;
      EXPECT_NO_THROW(floe::load_scene(e.path().string())) << e.path();
      ++n;
    }
  EXPECT_GE(n, 10);
}

TEST(Scene, MeltingIntoADifferentDensityIsRefused) {
  expect_error(R"(domain: {size: [1, 1, 1], cell_size: 0.125}
materials:
  water: {density: 1000}
  ice: {density: 917, mode: rigid, melting_point: 0, melts_into: water}
bodies: [{shape: box, material: ice, min: [0, 0, 0], max: [0.5, 0.5, 0.5]}]
time: {frames: 1, fps: 30}
)",
               4, "materials.ice.melts_into");
}

TEST(Scene, ImmiscibleLiquidsBecomeBodiesWithTheirConstraint) {
  floe::Scene s =
      scene_from(replace(kGood, "oil: {density: 800}",
                         "oil: {density: 800, immiscible: true, release_distance: 1.5}"));
  ASSERT_EQ(s.fluids.size(), 1u);  // the oil sphere is a body now
  ASSERT_EQ(s.bodies.size(), 1u);
  const floe::Material& oil = s.materials[s.bodies[0].material];
  EXPECT_EQ(oil.name, "oil");
  EXPECT_FALSE(oil.solid);
  EXPECT_DOUBLE_EQ(oil.alpha, 0.05);  // Sec. 6
  EXPECT_DOUBLE_EQ(oil.beta, 0.8);
  EXPECT_EQ(oil.mode, floe::MatchMode::linear);
  EXPECT_DOUBLE_EQ(oil.release_distance, 1.5);
  EXPECT_FALSE(oil.conservative_release);
  expect_error(replace(kGood, "oil: {density: 800}", "oil: {density: 800, release: kind}"), 7,
               "materials.oil.release");
  expect_error(replace(kGood, "oil: {density: 800}",
                       "oil: {density: 800, immiscible: true, release_distance: 5}"),
               7, "materials.oil.release_distance");
  expect_error(replace(kGood, "oil: {density: 800}",
                       "oil: {density: 800, immiscible: true, "
                       "mode: rigid}"),
               7, "materials.oil.mode");
}

TEST(Scene, AirIsAPhaseNotAFluidBlock) {
  floe::Scene s = scene_from(kGood + std::string("air: {density: 1.2}\n"));
  ASSERT_GE(s.air, 0);
  EXPECT_TRUE(s.materials[s.air].air);
  EXPECT_DOUBLE_EQ(s.materials[s.air].density, 1.2);
  expect_error(replace(kGood, "material: water\n", "material: air\n") + "air: {density: 1.2}\n", 10,
               "fluids[0].material");
  expect_error(replace(kGood, "oil: {density: 800}", "air: {density: 1.2}"), 7, "materials.air");
}
