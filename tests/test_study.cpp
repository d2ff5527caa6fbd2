// floe study: the points a study sweeps, and a tiny study end to end.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "model/scene.hpp"
#include "setup/make_simulation.hpp"
#include "setup/scene_file.hpp"
#include "tools/metrics.hpp"
#include "tools/study.hpp"
#include "helpers.hpp"

namespace fs = std::filesystem;

namespace {
std::string study_file(const std::string& name) {
  return floe::test::source_dir() + "/runs/study/" + name;
}
}  // namespace

TEST(Study, SweepsOneKnobAtATimeOrEveryCombination) {
  floe::StudySpec s;
  s.sets = {"time.frames=2"};
  s.knobs = {{"a", {"1", "2", "3"}}, {"b", {"x", "y"}}};
  std::vector<std::vector<std::string>> one = floe::study_points(s);
  ASSERT_EQ(one.size(), 4u);  // the base, a=2, a=3, b=y
  EXPECT_EQ(one[0], (std::vector<std::string>{"time.frames=2", "a=1", "b=x"}));
  EXPECT_EQ(one[3], (std::vector<std::string>{"time.frames=2", "a=1", "b=y"}));
  s.product = true;
  EXPECT_EQ(floe::study_points(s).size(), 6u);
}

TEST(Study, ShippedStudiesParseAndBadOnesAreRefused) {
  for (const char* f :
       {"tiny_hydrostatic.yaml", "dam_break.yaml", "floating_body.yaml", "oil_drop.yaml"})
    EXPECT_NO_THROW(floe::load_study(study_file(f))) << f;
  std::string bad =
      (fs::temp_directory_path() / ("bad_study_" + std::to_string(getpid()) + "_" +
                                    std::to_string(floe::test::world_rank()) + ".yaml"))
          .string();
  std::ofstream(bad) << "scene: " << floe::test::source_dir()
                     << "/runs/default.yaml\nsweep:\n  flip.ratio: [0.9, 1.7]\n";
  try {
    floe::load_study(bad);
    ADD_FAILURE() << "a point with flip.ratio 1.7 was accepted";
  } catch (const floe::SceneError& e) {
    EXPECT_EQ(e.key, "--set flip.ratio") << e.what();
  }
  fs::remove(bad);
}

TEST(Study, TinyStudyWritesItsPointsAndErrorsShrinkWithTheCells) {
  FLOE_REQUIRE_BACKEND();
  long long pid = getpid();
  MPI_Bcast(&pid, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  std::string out = (fs::temp_directory_path() / ("floe_study_" + std::to_string(pid))).string();
  floe::StudySpec spec = floe::load_study(study_file("tiny_hydrostatic.yaml"));
  std::string csv = floe::run_study(spec, out, MPI_COMM_WORLD, "auto");
  if (floe::test::world_rank() != 0) return;
  std::ifstream in(csv);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header,
            "point,domain.cell_size,status,particles,steps,ms_per_step,hydrostatic_error,"
            "volume_drift,energy_drift");
  std::vector<double> h, error;
  while (std::getline(in, line)) {
    std::vector<std::string> c;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) c.push_back(x);
    h.push_back(std::stod(c[1]));
    EXPECT_EQ(c[2], "ok");
    error.push_back(std::stod(c[6]));
  }
  ASSERT_EQ(h, (std::vector<double>{0.125, 0.0625, 0.03125}));
  // Halving the cell makes the pressure of water at rest closer to rho g (H - y).
  EXPECT_LT(error[1], error[0]);
  EXPECT_LT(error[2], error[1]);
  EXPECT_TRUE(fs::exists(out + "/study.md"));
  if (std::system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") == 0)
    for (const std::string& m : spec.metrics) EXPECT_TRUE(fs::exists(out + "/" + m + ".png")) << m;
  fs::remove_all(out);
}

TEST(Study, AngularMomentumIsAboutTheCentreOfMass) {
  FLOE_REQUIRE_BACKEND();
  // A block moving as a whole has none about its centre of mass, however far
  // from the origin it is (about the origin it has M x_cm x V).
  floe::Scene s = floe::test::scene_from(floe::test::free_block_yaml(1, 2, 3));
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  std::array<double, 3> L = floe::angular_momentum(sim);
  double M = 1000.0 * 0.5 * 0.5 * 0.5, scale = M * std::sqrt(14.0) * 0.5;  // M |V| size
  for (int a = 0; a < 3; ++a) EXPECT_LT(std::abs(L[a]), 1e-6 * scale) << a;
  // A box a x b x c turning at w about z: L_z = M (a^2 + b^2) / 12 w, to the
  // particle lattice's share (spacing h / 2 against sides of 6 to 13 cells).
  floe::Scene spin = floe::load_scene(floe::test::source_dir() + "/runs/validation/spin.yaml");
  floe::Simulation sp = floe::make_simulation(spin, MPI_COMM_WORLD, floe::test::backend());
  std::array<double, 3> Ls = floe::angular_momentum(sp);
  double Ms = 2000.0 * 0.4 * 0.3 * 0.2, w = 2 * M_PI;
  double exact = Ms * (0.4 * 0.4 + 0.3 * 0.3) / 12 * w;
  EXPECT_NEAR(Ls[2] / exact, 1.0, 0.02);
  // About x and y, only the jittered lattice's products of inertia (I_xz w):
  // 0.3 % of L_z here.
  EXPECT_LT(std::abs(Ls[0]) + std::abs(Ls[1]), 1e-2 * exact);
}
