// The stability suite: every scene in runs/stability runs with the invariants
// checked after each step (src/driver/invariants.hpp); a break names the
// invariant, the step and the rank.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "driver/invariants.hpp"
#include "driver/run.hpp"
#include "helpers.hpp"
#include "setup/make_simulation.hpp"
#include "setup/scene_file.hpp"

namespace {

std::vector<std::string> stability_scenes() {
  std::vector<std::string> names;
  for (const auto& e :
       std::filesystem::directory_iterator(floe::test::source_dir() + "/runs/stability"))
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

floe::Scene stability(const std::string& name) {
  return floe::load_scene(floe::test::source_dir() + "/runs/stability/" + name + ".yaml");
}

class Stability : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(Stability, EveryInvariantHoldsAfterEveryStep) {
  FLOE_REQUIRE_BACKEND();
  floe::Scene s = stability(GetParam());
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::RunOptions opt = floe::test::unwritten();
  opt.check = true;
  try {
    floe::RunSummary r = floe::run(sim, opt);
    EXPECT_GT(r.steps, 0);
    EXPECT_NEAR(sim.time, s.time.frames / s.time.fps, 1e-9);
  } catch (const std::exception& e) {
    ADD_FAILURE() << GetParam() << ": " << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, Stability, ::testing::ValuesIn(stability_scenes()),
                         [](const auto& info) { return info.param; });

TEST(StabilityScenes, AreWhatTheySay) {
  FLOE_REQUIRE_BACKEND();
  EXPECT_GE(stability_scenes().size(), 12u);
  // Degenerate bodies: one particle, a line, a plane, 2 x 2 x 2.
  floe::Scene d = stability("degenerate_bodies");
  floe::Simulation sim = floe::make_simulation(d, MPI_COMM_WORLD, floe::test::backend());
  std::vector<long long> members;
  for (const floe::Body& b : sim.bodies) members.push_back(b.members);
  EXPECT_EQ(members, (std::vector<long long>{1, 8, 72, 8}));
  // The long run is 10,000 steps of 1 ms.
  floe::Scene l = stability("long_run");
  EXPECT_NEAR(l.time.frames / l.time.fps / l.time.fixed_dt, 10000, 1e-6);
  // The whole block melts.
  floe::Scene m = stability("melt_whole_body");
  floe::Simulation melt = floe::make_simulation(m, MPI_COMM_WORLD, floe::test::backend());
  floe::RunOptions opt = floe::test::unwritten();
  long long seeded = melt.bodies[0].members;
  floe::run(melt, opt);
  EXPECT_EQ(melt.bodies[0].members, 0);
  EXPECT_EQ(melt.report.melted, seeded);
}

TEST(Invariants, ABreakNamesTheInvariantStepAndRank) {
  FLOE_REQUIRE_BACKEND();
  floe::Scene s = stability("one_rank_empty");
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::Baseline base = floe::take_baseline(sim);
  EXPECT_TRUE(floe::check_invariants(sim, base).empty());
  // Rank 0 holds the water: a NaN in its first particle, and one particle too many.
  floe::HostParticles hp = floe::to_host(sim.particles);
  if (sim.dec.rank == 0) {
    hp.v[0].x = std::nanf("");
    hp.x[1].y = -1.0f;
  }
  sim.particles.resize(0);
  floe::append_particles(sim.particles, hp);
  sim.step = 7;
  std::vector<floe::Violation> v = floe::check_invariants(sim, base);
  std::vector<std::string> names;
  for (const floe::Violation& x : v) names.push_back(x.invariant);
  ASSERT_GE(v.size(), 2u);
  EXPECT_EQ(v[0].invariant, "finite");
  EXPECT_EQ(v[0].rank, 0);
  EXPECT_EQ(v[0].step, 7);
  EXPECT_EQ(v[1].invariant, "inside the domain");
  EXPECT_NE(v[0].message().find("at step 7 on rank 0"), std::string::npos) << v[0].message();
  // Energy: a fast particle raises it past the margin.
  floe::Simulation fast = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::HostParticles f = floe::to_host(fast.particles);
  if (fast.dec.rank == 0) f.v[0] = floe::Vec3f{100, 0, 0};
  fast.particles.resize(0);
  floe::append_particles(fast.particles, f);
  std::vector<floe::Violation> e = floe::check_invariants(fast, base);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].invariant, "energy bounded by the work of the forces");
  EXPECT_EQ(e[0].rank, -1);
}
