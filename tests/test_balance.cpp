// Cut planes that follow the work (include/floe/balance.hpp): where they go,
// that moving them keeps every particle and the run's result, and that a
// restart after a re-cut continues bit for bit.
#include <gtest/gtest.h>
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>

#include "floe/balance.hpp"
#include "floe/checkpoint.hpp"
#include "floe/run.hpp"
#include "helpers.hpp"

namespace fs = std::filesystem;

namespace {

/// Count, sum of ids, mass-weighted momentum and the positions by id, over all ranks.
struct Census {
  double count = 0, ids = 0, momentum[3] = {0, 0, 0};
  std::vector<std::array<float, 3>> by_id;  // rank 0 only
};

Census census(floe::Simulation& sim) {
  floe::HostParticles hp = floe::to_host(sim.particles);
  floe::MaterialTable mt = sim.materials;
  double local[5] = {double(hp.size()), 0, 0, 0, 0}, global[5];
  std::vector<double> rows;
  for (size_t p = 0; p < hp.x.size(); ++p) {
    local[1] += double(hp.id[p]);
    double m = mt.mass[hp.material[p]];
    local[2] += m * hp.v[p].x, local[3] += m * hp.v[p].y, local[4] += m * hp.v[p].z;
    rows.insert(rows.end(), {double(hp.id[p]), hp.x[p].x, hp.x[p].y, hp.x[p].z});
  }
  MPI_Allreduce(local, global, 5, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  Census c;
  c.count = global[0], c.ids = global[1];
  for (int a = 0; a < 3; ++a) c.momentum[a] = global[2 + a];
  int n = int(rows.size()), ranks = floe::test::world_size();
  std::vector<int> counts(ranks), displs(ranks);
  MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  int total = 0;
  for (int r = 0; r < ranks; ++r) displs[r] = total, total += counts[r];
  std::vector<double> all(total);
  MPI_Gatherv(rows.data(), n, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, 0,
              MPI_COMM_WORLD);
  std::vector<std::pair<double, std::array<float, 3>>> sorted;
  for (int i = 0; i + 3 < total; i += 4)
    sorted.push_back({all[i], {float(all[i + 1]), float(all[i + 2]), float(all[i + 3])}});
  std::sort(sorted.begin(), sorted.end(), [](auto& a, auto& b) { return a.first < b.first; });
  for (auto& s : sorted) c.by_id.push_back(s.second);
  return c;
}

floe::Scene dam_break(std::vector<std::string> sets) {
  return floe::test::scene_from(floe::test::dam_break_yaml(24, 16, 8), sets);
}

}  // namespace

TEST(Balance, CutsSplitTheWorkAsEvenlyAsPlanesAllow) {
  // All the work in the first 12 of 24 planes: two parts cut at 6, not 12.
  std::array<std::vector<double>, 3> w;
  w[0].assign(24, 0.0);
  for (int i = 0; i < 12; ++i) w[0][i] = 1;
  w[1].assign(8, 1.0), w[2].assign(16, 1.0);
  floe::Cuts c = floe::cuts_by_work(w, {2, 2, 1}, 4);
  EXPECT_EQ(c[0], (std::vector<int>{6, 18}));
  EXPECT_EQ(c[1], (std::vector<int>{4, 4}));
  EXPECT_EQ(c[2], (std::vector<int>{16}));
  // Four cells at least per part: the work of one plane cannot pull a cut closer.
  w[0].assign(24, 0.0);
  w[0][0] = 100;
  c = floe::cuts_by_work(w, {3, 1, 1}, 4);
  EXPECT_EQ(c[0], (std::vector<int>{4, 4, 16}));
}

TEST(Balance, ARecutKeepsEveryParticleWhereItWasAndEvensTheRanks) {
  FLOE_REQUIRE_BACKEND();
  if (floe::test::world_size() < 2) GTEST_SKIP() << "needs 2 ranks";
  floe::Scene s = dam_break({"domain.balance.start=false"});
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  Census before = census(sim);
  double uneven = floe::rank_balance(sim).particle_ratio();
  ASSERT_TRUE(floe::rebalance(sim));
  Census after = census(sim);
  EXPECT_EQ(after.count, before.count);
  EXPECT_EQ(after.ids, before.ids);
  for (int a = 0; a < 3; ++a) EXPECT_DOUBLE_EQ(after.momentum[a], before.momentum[a]);
  if (floe::test::world_rank() == 0) {
    ASSERT_EQ(after.by_id.size(), before.by_id.size());
    EXPECT_EQ(std::memcmp(after.by_id.data(), before.by_id.data(),
                          after.by_id.size() * sizeof(after.by_id[0])),
              0);
  }
  double even = floe::rank_balance(sim).particle_ratio();
  EXPECT_GT(uneven, 1.5);
  // Up to 4 ranks the planes even them out; on 8 (4 x 2 x 1 on these 24 x 16 x 8
  // cells) the 4 cells a rank needs on a cut axis hold a box on x back.
  if (floe::test::world_size() <= 4)
    EXPECT_LT(even, 1.15) << "from " << uneven;
  else
    EXPECT_LT(even, uneven / 1.5);
}

TEST(Balance, RunsWithAndWithoutRecutsAgree) {
  FLOE_REQUIRE_BACKEND();
  if (floe::test::world_size() < 2) GTEST_SKIP() << "needs 2 ranks";
  // The planes re-cut after every step where the work moved them, against planes that never move.
  floe::Scene moving = dam_break({"domain.balance.above=1.0"});
  floe::Scene fixed = dam_break({"domain.balance.start=false", "domain.balance.above=1e6"});
  std::vector<Census> end;
  std::vector<int> recuts;
  for (floe::Scene* s : {&moving, &fixed}) {
    s->time.frames = 4;
    floe::Simulation sim = floe::make_simulation(*s, MPI_COMM_WORLD, floe::test::backend());
    floe::RunOptions opt;
    opt.write = false;
    opt.quiet = true;
    floe::run(sim, opt);
    end.push_back(census(sim));
    recuts.push_back(sim.recuts);
  }
  EXPECT_GE(recuts[0], 2) << "the planes moved at the start and after a step";
  EXPECT_EQ(recuts[1], 0);
  if (floe::test::world_rank() != 0) return;
  ASSERT_EQ(end[0].by_id.size(), end[1].by_id.size());
  double worst = 0;
  for (size_t i = 0; i < end[0].by_id.size(); ++i)
    for (int a = 0; a < 3; ++a)
      worst = std::max(worst, double(std::fabs(end[0].by_id[i][a] - end[1].by_id[i][a])));
  // The solve stops at rtol from another warm start after each re-cut: the
  // runs part by rounding and the tolerance only.
  EXPECT_LT(worst / moving.h, 1e-3) << "cells apart after 4 frames";
}

/// Runs `scene` 6 frames with a checkpoint every 3 and re-cuts after every
/// step, then again from frame 3's checkpoint into a simulation that `before`
/// may re-cut first: the second run must end bit for bit where the first did.
/// Gives the first run's re-cuts.
int expect_restart_bit_for_bit(const floe::Scene& scene, const std::string& tag,
                               const std::function<void(floe::Simulation&)>& before) {
  int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  long long pid = getpid();
  MPI_Bcast(&pid, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  std::string dir = (fs::temp_directory_path() / ("floe_" + tag + std::to_string(pid))).string();
  if (floe::test::world_rank() == 0) fs::remove_all(dir);
  MPI_Barrier(MPI_COMM_WORLD);
  floe::Simulation a = floe::make_simulation(scene, MPI_COMM_WORLD, floe::test::backend());
  floe::RunOptions opt;
  opt.out = dir + "/a";
  opt.quiet = true;
  floe::run(a, opt);
  std::string at3;
  for (const auto& e : fs::directory_iterator(dir + "/a/checkpoints"))
    at3 = at3.empty() ? e.path().string() : std::min(at3, e.path().string());
  floe::Simulation b = floe::make_simulation(scene, MPI_COMM_WORLD, floe::test::backend());
  before(b);
  floe::read_checkpoint(b, at3);
  opt.out = dir + "/b";
  opt.resumed = true;
  floe::run(b, opt);
  omp_set_num_threads(threads);
  EXPECT_EQ(b.dec.dims, a.dec.dims);
  EXPECT_EQ(b.dec.counts, a.dec.counts);
  Census ca = census(a), cb = census(b);
  if (floe::test::world_rank() == 0) {
    EXPECT_EQ(ca.by_id.size(), cb.by_id.size());
    if (ca.by_id.size() == cb.by_id.size())
      EXPECT_EQ(std::memcmp(ca.by_id.data(), cb.by_id.data(), ca.by_id.size() * sizeof(ca.by_id[0])),
                0);
    fs::remove_all(dir);
  }
  return a.recuts;
}

const std::vector<std::string> kRestartSets = {
    "domain.balance.above=1.0", "time.frames=6", "output.checkpoint_every=3",
    "output.checkpoint_minutes=0", "output.checkpoint_keep=5"};

TEST(Balance, ARestartAfterRecutsContinuesBitForBit) {
  FLOE_REQUIRE_BACKEND();
  if (floe::test::world_size() < 2) GTEST_SKIP() << "needs 2 ranks";
  if (floe::test::backend().backend != floe::Backend::cpu)
    GTEST_SKIP() << "GPU atomics add in no fixed order: bit-identity holds on the CPU backend";
  int recuts = expect_restart_bit_for_bit(dam_break(kRestartSets), "recut_", [](floe::Simulation&) {});
  EXPECT_GE(recuts, 3) << "re-cuts before and after the checkpoint of frame 3";
}

TEST(Balance, TheRankGridCutsMostAcrossTheAxisTheWorkLiesEvenlyAlong) {
  // 16 ranks on a cube: three grids cut as many faces; the first is rank_grid's.
  std::vector<floe::Int3> alike = floe::least_cut_grids({64, 64, 64}, 16, 4);
  ASSERT_EQ(alike.size(), 3u);
  EXPECT_EQ(alike[0], (floe::Int3{4, 2, 2}));
  EXPECT_EQ(alike[0], floe::rank_grid({64, 64, 64}, 16, {0, 0, 0}, 4));
  EXPECT_EQ(floe::least_cut_grids({64, 64, 64}, 8, 4), (std::vector<floe::Int3>{{2, 2, 2}}));
  // A column over the first 0.4 of x and 0.6 of y, the whole of z: z is cut 4 times.
  std::array<std::vector<double>, 3> w;
  w[0].assign(64, 0.2), w[1].assign(64, 0.2), w[2].assign(64, 1.0);
  for (int i = 0; i < 26; ++i) w[0][i] = 1;
  for (int i = 0; i < 38; ++i) w[1][i] = 1;
  EXPECT_EQ(floe::evenest_grid(alike, w), (floe::Int3{2, 2, 4}));
  // Work even along y alone: y is cut 4 times.
  w[1].assign(64, 1.0), w[2].assign(64, 0.2);
  for (int i = 0; i < 20; ++i) w[2][i] = 1;
  EXPECT_EQ(floe::evenest_grid(alike, w), (floe::Int3{2, 4, 2}));
  // Even everywhere: the first, as rank_grid chose it.
  w[0].assign(64, 1.0), w[2].assign(64, 1.0);
  EXPECT_EQ(floe::evenest_grid(alike, w), alike[0]);
}

TEST(Balance, ARestartTakesTheRankGridItWasWrittenOn) {
  FLOE_REQUIRE_BACKEND();
  if (floe::test::world_size() < 2) GTEST_SKIP() << "needs 2 ranks";
  if (floe::test::backend().backend != floe::Backend::cpu)
    GTEST_SKIP() << "GPU atomics add in no fixed order: bit-identity holds on the CPU backend";
  // A cube, the column the whole of z: on 2 or 4 ranks the grid chosen for the
  // work (1 x 1 x 2, 1 x 2 x 2) is not the one rank_grid alone gives.
  floe::Scene cube = floe::test::scene_from(floe::test::dam_break_yaml(16, 16, 16), kRestartSets);
  floe::Int3 plain = floe::rank_grid(cube.cells, floe::test::world_size(), {0, 0, 0}, floe::kGhost + 1);
  floe::Simulation a = floe::make_simulation(cube, MPI_COMM_WORLD, floe::test::backend());
  if (floe::test::world_size() == 2 || floe::test::world_size() == 4) {
    EXPECT_EQ(a.dec.dims[0], 1);
    EXPECT_EQ(a.dec.dims[2], 2);
    EXPECT_NE(a.dec.dims, plain);
  }
  // The restart's simulation on rank_grid's grid, cut evenly, as a start that
  // chose otherwise would have it: the checkpoint's grid must win.
  expect_restart_bit_for_bit(cube, "rank_grid_", [&](floe::Simulation& b) {
    floe::Decomposition even = floe::decompose(MPI_COMM_WORLD, b.dec.cells, plain, floe::kGhost + 1);
    floe::apply_cuts(b, even.dims, even.counts);
  });
}
