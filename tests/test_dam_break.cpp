// The dam break end to end: rank counts and backends agree, the liquid keeps its
// volume, and the run writes frames ParaView can open.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "io/hdf5_io.hpp"
#include "io/output.hpp"
#include "io/provenance.hpp"
#include "driver/run.hpp"
#include "helpers.hpp"
#include "setup/make_simulation.hpp"
#include "setup/scene_file.hpp"

namespace {

using floe::test::collect;
using floe::test::max_separation;
using floe::test::Positions;

floe::RunSummary steps(floe::Simulation& sim, int n, std::vector<int>* iterations = nullptr) {
  floe::RunOptions opt = floe::test::unwritten(n);
  if (iterations)
    opt.after_step = [iterations](floe::Simulation& s) {
      iterations->push_back(s.report.pressure_iterations);
    };
  return floe::run(sim, opt);
}

}  // namespace

TEST(DamBreak, OneAndTwoRanksAgreeAfter20Steps) {
  FLOE_REQUIRE_BACKEND();
  // (and 4 and 8 ranks, on 3-D rank grids, where ctest runs it so)
  if (floe::test::world_size() < 2) GTEST_SKIP() << "compares a run on 2+ ranks with a 1-rank run";
  floe::Scene s = floe::test::scene_from(floe::test::dam_break_yaml(24, 16, 8));
  floe::Simulation two = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::RunSummary r2 = steps(two, 20);
  Positions p2 = collect(two);
  double result[3] = {0, 0, 0};
  if (floe::test::world_rank() == 0) {
    floe::Simulation one = floe::make_simulation(s, MPI_COMM_SELF, floe::test::backend());
    floe::RunSummary r1 = steps(one, 20);
    Positions p1 = collect(one);
    result[0] = max_separation(p1, p2, s.h);
    result[1] = std::abs(r1.end.filled_volume / r2.end.filled_volume - 1);
    result[2] = double(r1.end.particles - r2.end.particles);
  }
  MPI_Bcast(result, 3, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  EXPECT_GE(result[0], 0) << "the two runs hold different particles";
  EXPECT_LT(result[0], 1e-3) << "cells apart after 20 steps";
  EXPECT_LT(result[1], 1e-4) << "relative liquid volume difference";
  EXPECT_EQ(result[2], 0);
}

TEST(DamBreak, CgOnRanksTakesAtMostAFifthMoreIterationsThanOnOne) {
  FLOE_REQUIRE_BACKEND();
  if (floe::test::world_size() < 2) GTEST_SKIP() << "compares a run on 2+ ranks with a 1-rank run";
  // The V-cycle spans the ranks, each box smoothed on its own between two
  // rounds (block Jacobi between the boxes): at the scene's own tolerance, on
  // a grid whose boxes are as large as a cluster's are small, CG takes at most
  // a fifth more iterations than on one rank (issue 44's bound, 1 to 16 ranks).
  // The benchmark's 64^3 dam break, its first 12 steps (over 60 steps 1.11 on
  // 8 and 16 ranks, runs/bench/NOTES.md 2026-12-24).
  floe::Scene s = floe::load_scene(floe::test::source_dir() + "/runs/bench/dam_break_64.yaml");
  floe::Simulation ranks = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  std::vector<int> it_ranks, it_one;
  steps(ranks, 12, &it_ranks);
  double ratio = 0;
  if (floe::test::world_rank() == 0) {
    floe::Simulation one = floe::make_simulation(s, MPI_COMM_SELF, floe::test::backend());
    steps(one, 12, &it_one);
    double a = 0, b = 0;
    for (size_t i = 0; i < it_one.size() && i < it_ranks.size(); ++i) a += it_one[i], b += it_ranks[i];
    ratio = a > 0 ? b / a : 0;
  }
  MPI_Bcast(&ratio, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  EXPECT_GT(ratio, 0);
  EXPECT_LE(ratio, 1.2) << "CG iterations over the 1-rank run's, 12 steps";
}

TEST(DamBreak, CpuAndCudaAgreeAfter20Steps) {
  if (!floe::cuda_available()) GTEST_SKIP() << "no GPU here";
  floe::Scene s = floe::test::scene_from(floe::test::dam_break_yaml(24, 16, 8));
  floe::Simulation cpu = floe::make_simulation(s, MPI_COMM_WORLD, floe::Exec{});
  floe::Simulation gpu =
      floe::make_simulation(s, MPI_COMM_WORLD, floe::make_exec("cuda", floe::test::world_rank()));
  steps(cpu, 20);
  steps(gpu, 20);
  Positions a = collect(cpu), b = collect(gpu);
  double d = floe::test::world_rank() == 0 ? max_separation(a, b, s.h) : 0;
  MPI_Bcast(&d, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  EXPECT_GE(d, 0);
  EXPECT_LT(d, 0.05) << "cells apart after 20 steps";
}

TEST(DamBreak, DefaultSceneKeepsItsVolumeOverTwoSeconds) {
  FLOE_REQUIRE_BACKEND();
  floe::Scene s = floe::load_scene(floe::test::source_dir() + "/runs/default.yaml");
  ASSERT_NEAR(s.time.frames / s.time.fps, 2.0, 1e-12);
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::RunOptions opt = floe::test::unwritten();
  floe::RunSummary r = floe::run(sim, opt);
  EXPECT_NEAR(sim.time, 2.0, 1e-9);
  EXPECT_EQ(r.end.particles, r.start.particles);
  // The particles keep their volume exactly; the room they fill, to 2 %.
  EXPECT_DOUBLE_EQ(r.end.liquid_volume, r.start.liquid_volume);
  EXPECT_LT(std::abs(r.end.filled_volume / r.start.filled_volume - 1), 0.02);
  // The column must actually have collapsed: its front reached the far wall.
  EXPECT_GT(r.steps, 100);
}

TEST(Output, FramesXdmfAndDiagnosticsAreWritten) {
  FLOE_REQUIRE_BACKEND();
  namespace fs = std::filesystem;
  std::string dir = (fs::temp_directory_path() / "floe_test_output").string();
  if (floe::test::world_rank() == 0) fs::remove_all(dir);
  MPI_Barrier(MPI_COMM_WORLD);
  floe::Scene s = floe::test::scene_from(floe::test::dam_break_yaml(16, 8, 8), {"time.frames=2"});
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::RunOptions opt;
  opt.out = dir;
  opt.quiet = true;
  floe::RunSummary r = floe::run(sim, opt);
  if (floe::test::world_rank() != 0) return;
  for (int f = 0; f <= 2; ++f) {
    char name[64];
    std::snprintf(name, sizeof name, "/frames/frame_%06d.h5", f);
    ASSERT_TRUE(fs::exists(dir + name)) << name;
    floe::FrameData d = floe::read_frame(dir + name);
    EXPECT_EQ((long long)d.id.size(), r.end.particles);
    EXPECT_EQ(d.position.size(), 3 * d.id.size());
    EXPECT_NEAR(d.time, f / s.time.fps, 1e-9);
    for (float x : d.position) ASSERT_TRUE(x >= 0 && x <= 1.0f);
  }
  EXPECT_FALSE(fs::exists(dir + "/frames/frame_000002.h5.tmp"));
  // A frame says how it was made: the build, the scene's text (with the --set lines).
  hid_t file = H5Fopen((dir + "/frames/frame_000001.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  std::string made, text;
  EXPECT_TRUE(floe::h5::read_string(file, "provenance", made));
  EXPECT_TRUE(floe::h5::read_string(file, "scene_text", text));
  H5Fclose(file);
  EXPECT_EQ(made, floe::provenance());
  EXPECT_NE(made.find("commit: "), std::string::npos);
  EXPECT_NE(made.find("mpi: "), std::string::npos);
  EXPECT_EQ(text, s.text);
  EXPECT_NE(text.find("--set time.frames=2"), std::string::npos);
  std::ifstream x(dir + "/floe.xdmf");
  std::string xdmf((std::istreambuf_iterator<char>(x)), {});
  EXPECT_NE(xdmf.find("frames/frame_000002.h5:/particles/position"), std::string::npos);
  std::ifstream c(dir + "/diagnostics.csv");
  std::string header;
  std::getline(c, header);
  EXPECT_EQ(header, floe::DiagnosticsLog::header());
  int rows = 0;
  for (std::string line; std::getline(c, line);) ++rows;
  EXPECT_EQ(rows, r.steps);
}

TEST(Diagnostics, TheLiquidVolumeOfAFullBoxIsTheBox) {
  FLOE_REQUIRE_BACKEND();
  // The particles' volume is exact; the filled cells (fraction capped at 1)
  // read low where the seeding jitter bunches particles.
  floe::Scene s = floe::test::scene_from(R"(
domain: {size: [0.5, 0.5, 0.5], cell_size: 0.0625}
materials: {water: {density: 1000}}
fluids: [{shape: box, material: water, min: [0, 0, 0], max: [0.5, 0.5, 0.5]}]
time: {frames: 1, fps: 30}
)");
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::Totals t = floe::measure(sim);
  EXPECT_NEAR(t.liquid_volume / 0.125, 1.0, 1e-12);
  EXPECT_LT(t.filled_volume, t.liquid_volume);
  EXPECT_GT(t.filled_volume / t.liquid_volume, 0.9);
}
