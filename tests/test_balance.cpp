// Cut planes that follow the work (src/decomposition/balance.hpp, src/setup/rebalance.hpp): where they go,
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

#include "setup/rebalance.hpp"
#include "io/checkpoint.hpp"
#include "driver/run.hpp"
#include "helpers.hpp"
#include "setup/make_simulation.hpp"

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

/// `sets` with the rank grid fixed at rank_grid's for dam_break: on the grid
/// chosen for the work (1 x 1 x n, the column spans z) the planes would rarely move.
std::vector<std::string> on_fixed_grid(std::vector<std::string> sets) {
  floe::Int3 d =
      floe::rank_grid({24, 16, 8}, floe::test::world_size(), {0, 0, 0}, floe::kGhost + 1);
  sets.push_back("domain.ranks=[" + std::to_string(d[0]) + ", " + std::to_string(d[1]) + ", " +
                 std::to_string(d[2]) + "]");
  return sets;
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

TEST(Balance, TheImbalanceAheadIsThatOfTheParticlesMovedOn) {
  // The re-cut looks a step ahead: the particles moved on by their velocities
  // must count as if they stood there. Any rank count: the planes are a 2 x 2 x 1 grid's.
  FLOE_REQUIRE_BACKEND();
  floe::Simulation sim = floe::make_simulation(dam_break({"domain.balance.start=false"}),
                                               MPI_COMM_WORLD, floe::test::backend());
  floe::Int3 dims{2, 2, 1};
  floe::Cuts cuts = {std::vector<int>{6, 18}, std::vector<int>{8, 8}, std::vector<int>{8}};
  floe::HostParticles hp = floe::to_host(sim.particles);
  for (auto& v : hp.v) v = {2.0f, -1.0f, 0.0f};
  sim.particles.v.from_host(hp.v);
  double ahead =
      floe::particle_imbalance(sim.exec, sim.dec, sim.particles, sim.scene.h, dims, cuts, 0.05);
  for (auto& x : hp.x) x = {x.x + 2.0f * 0.05f, x.y - 1.0f * 0.05f, x.z};
  sim.particles.x.from_host(hp.x);
  double there =
      floe::particle_imbalance(sim.exec, sim.dec, sim.particles, sim.scene.h, dims, cuts);
  EXPECT_NEAR(ahead, there, 1e-3);  // float positions moved on against double sums
  EXPECT_GT(std::abs(ahead - floe::particle_imbalance(sim.exec, sim.dec, sim.particles, sim.scene.h,
                                                      dims, cuts, -0.05)),
            0.05)
      << "the move must change the count for the comparison to test anything";
}

TEST(Balance, ARecutKeepsEveryParticleWhereItWasAndEvensTheRanks) {
  FLOE_REQUIRE_BACKEND();
  if (floe::test::world_size() < 2) GTEST_SKIP() << "needs 2 ranks";
  floe::Scene s = dam_break({"domain.balance.start=false"});
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  Census before = census(sim);
  double uneven = floe::rank_balance(sim.dec, sim.particles.size()).particle_ratio();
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
  double even = floe::rank_balance(sim.dec, sim.particles.size()).particle_ratio();
  EXPECT_DOUBLE_EQ(floe::particle_imbalance(sim.exec, sim.dec, sim.particles, sim.scene.h,
                                            sim.dec.dims, sim.dec.counts),
                   even);
  EXPECT_GT(uneven, 1.5);
  // Up to 4 ranks the planes even them out; on 8 (4 x 2 x 1 on these 24 x 16 x 8
  // cells) the 4 cells a rank needs on a cut axis hold a box on x back.
  if (floe::test::world_size() <= 4)
    EXPECT_LT(even, 1.15) << "from " << uneven;
  else
    EXPECT_LT(even, uneven / 1.5);
}

TEST(Balance, ARecutMovesThePressureWithItsCells) {
  // The pressure is the next solve's first guess: after the planes move, every
  // owned cell (and ghost) holds what its cell held before, whoever owns it now.
  FLOE_REQUIRE_BACKEND();
  if (floe::test::world_size() < 2) GTEST_SKIP() << "needs 2 ranks";
  floe::Simulation sim = floe::make_simulation(dam_break({"domain.balance.start=false"}),
                                               MPI_COMM_WORLD, floe::test::backend());
  auto value = [](int i, int j, int k) { return 1.0 + i + 100.0 * j + 10000.0 * k; };
  auto fill = [&](floe::Simulation& s) {
    const floe::GridView& v = s.grid.view;
    std::vector<double> p(v.count(), -1.0);
    for (int k = v.lo[2]; k < v.hi[2]; ++k)
      for (int j = v.lo[1]; j < v.hi[1]; ++j)
        for (int i = v.lo[0]; i < v.hi[0]; ++i) p[v.idx(i, j, k)] = value(i, j, k);
    s.grid.pressure.from_host(p);
  };
  fill(sim);
  floe::Int3 before = sim.dec.lo;
  ASSERT_TRUE(floe::rebalance(sim));
  const floe::GridView& v = sim.grid.view;
  std::vector<double> p = sim.grid.pressure.to_host();
  int wrong = 0, ghosts = 0;
  for (int k = v.lo[2] - 1; k <= v.hi[2]; ++k)
    for (int j = v.lo[1] - 1; j <= v.hi[1]; ++j)
      for (int i = v.lo[0] - 1; i <= v.hi[0]; ++i) {
        bool inside = i >= 0 && j >= 0 && k >= 0 && i < v.n[0] && j < v.n[1] && k < v.n[2];
        if (!inside) continue;
        ghosts += v.owned(i, j, k) ? 0 : 1;
        wrong += p[v.idx(i, j, k)] == value(i, j, k) ? 0 : 1;
      }
  EXPECT_EQ(wrong, 0) << "cells of [" << v.lo[0] << ", " << v.hi[0] << ") x [" << v.lo[1] << ", "
                      << v.hi[1] << ") x [" << v.lo[2] << ", " << v.hi[2] << ")";
  int moved = sim.dec.lo != before ? 1 : 0, any = 0;
  MPI_Allreduce(&moved, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  EXPECT_EQ(any, 1) << "some rank's box must have moved for the test to test anything";
  EXPECT_GT(ghosts, 0);
}

TEST(Balance, RunsWithAndWithoutRecutsAgree) {
  FLOE_REQUIRE_BACKEND();
  if (floe::test::world_size() < 2) GTEST_SKIP() << "needs 2 ranks";
  // The planes re-cut after every step where the work moved them, against planes that never move.
  floe::Scene moving = dam_break(on_fixed_grid({"domain.balance.above=1.0"}));
  floe::Scene fixed = dam_break({"domain.balance.start=false", "domain.balance.above=1e6"});
  std::vector<Census> end;
  std::vector<int> recuts;
  for (floe::Scene* s : {&moving, &fixed}) {
    s->time.frames = 4;
    floe::Simulation sim = floe::make_simulation(*s, MPI_COMM_WORLD, floe::test::backend());
    floe::RunOptions opt = floe::test::unwritten();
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
      EXPECT_EQ(
          std::memcmp(ca.by_id.data(), cb.by_id.data(), ca.by_id.size() * sizeof(ca.by_id[0])), 0);
    fs::remove_all(dir);
  }
  return a.recuts;
}

const std::vector<std::string> kCheckpointSets = {"time.frames=6", "output.checkpoint_every=3",
                                                  "output.checkpoint_minutes=0",
                                                  "output.checkpoint_keep=5"};

TEST(Balance, ARestartAfterRecutsContinuesBitForBit) {
  FLOE_REQUIRE_BACKEND();
  if (floe::test::world_size() < 2) GTEST_SKIP() << "needs 2 ranks";
  if (floe::test::backend().backend != floe::Backend::cpu)
    GTEST_SKIP() << "GPU atomics add in no fixed order: bit-identity holds on the CPU backend";
  std::vector<std::string> sets = kCheckpointSets;
  sets.push_back("domain.balance.above=1.0");  // a re-cut after every step the work moved
  int recuts = expect_restart_bit_for_bit(dam_break(on_fixed_grid(sets)), "recut_",
                                          [](floe::Simulation&) {});
  EXPECT_GE(recuts, 3) << "re-cuts before and after the checkpoint of frame 3";
}

namespace {

/// The 64^3 dam break's column (the first 26 planes of x, 38 of y, all of z):
/// particles per cell, and the imbalance a grid's planes leave, counted here.
struct Column {
  int n = 64;
  std::vector<double> particles = std::vector<double>(64 * 64 * 64, 0.0);
  Column() {
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < 38; ++y)
        for (int x = 0; x < 26; ++x) particles[x + n * (y + n * z)] = 8;
  }
  std::array<std::vector<double>, 3> work() const {
    std::array<std::vector<double>, 3> w;
    for (int a = 0; a < 3; ++a) w[a].assign(n, 0.2 * n * n);
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
          double p = particles[x + n * (y + n * z)];
          w[0][x] += p, w[1][y] += p, w[2][z] += p;
        }
    return w;
  }
  double imbalance(const floe::Int3& dims, const floe::Cuts& cuts) const {
    std::vector<double> box(dims[0] * dims[1] * dims[2], 0.0);
    auto coord = [&](int a, int cell) {
      int r = 0, end = cuts[a][0];
      while (cell >= end) end += cuts[a][++r];
      return r;
    };
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x)
          box[coord(0, x) + dims[0] * (coord(1, y) + dims[1] * coord(2, z))] +=
              particles[x + n * (y + n * z)];
    double most = *std::max_element(box.begin(), box.end()), sum = 0;
    for (double b : box) sum += b;
    return most * box.size() / sum;
  }
};

}  // namespace

TEST(Balance, TheRankGridIsTheLeastHaloThatLeavesTheRanksEven) {
  // 16 ranks on a cube: three grids cut 5 planes of faces; the first is rank_grid's.
  floe::Int3 cube{64, 64, 64};
  std::vector<floe::Int3> grids = floe::grids_by_halo(cube, 16, 4);
  ASSERT_GE(grids.size(), 4u);
  EXPECT_EQ(grids[0], (floe::Int3{4, 2, 2}));
  EXPECT_EQ(grids[0], floe::rank_grid(cube, 16, {0, 0, 0}, 4));
  for (size_t i = 0; i < 3; ++i) EXPECT_EQ(floe::cut_faces(cube, grids[i]), 5.0 * 64 * 64);
  for (size_t i = 1; i < grids.size(); ++i)
    EXPECT_LE(floe::cut_faces(cube, grids[i - 1]), floe::cut_faces(cube, grids[i]));
  EXPECT_EQ(grids.back(), (floe::Int3{1, 1, 16}));

  Column col;
  std::array<std::vector<double>, 3> w = col.work();
  auto measure = [&](const floe::Int3& d, const floe::Cuts& c) { return col.imbalance(d, c); };
  for (int ranks : {8, 16}) {
    std::vector<floe::Int3> all = floe::grids_by_halo(cube, ranks, 4);
    floe::GridCut g = floe::grid_for_work(cube, all, w, 1.075, measure);
    // Within 1.075 of the mean, every grid of less halo is not, and none of as
    // much halo is evener.
    EXPECT_LE(g.imbalance, 1.075) << ranks << " ranks";
    EXPECT_DOUBLE_EQ(g.imbalance, col.imbalance(g.dims, g.cuts));
    EXPECT_EQ(g.cuts, floe::cuts_by_work(w, g.dims, floe::kGhost + 1));
    for (const floe::Int3& d : all) {
      double r = col.imbalance(d, floe::cuts_by_work(w, d, floe::kGhost + 1));
      if (floe::cut_faces(cube, d) < floe::cut_faces(cube, g.dims))
        EXPECT_GT(r, 1.075) << d[0] << " x " << d[1] << " x " << d[2];
      if (floe::cut_faces(cube, d) == floe::cut_faces(cube, g.dims))
        EXPECT_LE(g.imbalance, r) << d[0] << " x " << d[1] << " x " << d[2];
    }
    // Any imbalance will do: the evenest of the least halo. None will: the evenest grid.
    floe::GridCut least = floe::grid_for_work(cube, all, w, 1e6, measure);
    EXPECT_EQ(floe::cut_faces(cube, least.dims), floe::cut_faces(cube, all[0]));
    floe::GridCut evenest = floe::grid_for_work(cube, all, w, 1.0 - 1e-9, measure);
    for (const floe::Int3& d : all) {
      double r = col.imbalance(d, floe::cuts_by_work(w, d, floe::kGhost + 1));
      EXPECT_LE(evenest.imbalance, r);
      if (floe::cut_faces(cube, d) == floe::cut_faces(cube, all[0])) EXPECT_LE(least.imbalance, r);
    }
  }
  // 2 ranks: the three grids of one cut plane are alike in halo; the one across z,
  // along which the column lies evenly, though 1 x 2 x 1 passes the bound too.
  std::vector<floe::Int3> two = floe::grids_by_halo(cube, 2, 4);
  EXPECT_EQ(floe::grid_for_work(cube, two, w, 1.075, measure).dims, (floe::Int3{1, 1, 2}));
}

TEST(Balance, ARestartTakesTheRankGridItWasWrittenOn) {
  FLOE_REQUIRE_BACKEND();
  if (floe::test::world_size() < 2) GTEST_SKIP() << "needs 2 ranks";
  if (floe::test::backend().backend != floe::Backend::cpu)
    GTEST_SKIP() << "GPU atomics add in no fixed order: bit-identity holds on the CPU backend";
  // A cube, the column in the first 0.4 of x: on 2 or 4 ranks the grid chosen
  // for the work does not cut x, as rank_grid alone would.
  floe::Scene cube =
      floe::test::scene_from(floe::test::dam_break_yaml(16, 16, 16), kCheckpointSets);
  floe::Int3 plain =
      floe::rank_grid(cube.cells, floe::test::world_size(), {0, 0, 0}, floe::kGhost + 1);
  floe::Simulation a = floe::make_simulation(cube, MPI_COMM_WORLD, floe::test::backend());
  if (floe::test::world_size() == 2 || floe::test::world_size() == 4) {
    EXPECT_EQ(a.dec.dims[0], 1);
    EXPECT_GT(plain[0], 1);
  }
  // The restart's simulation on rank_grid's grid, cut evenly, as a start that
  // chose otherwise would have it: the checkpoint's grid must win.
  expect_restart_bit_for_bit(cube, "rank_grid_", [&](floe::Simulation& b) {
    floe::Decomposition even =
        floe::decompose(MPI_COMM_WORLD, b.dec.cells, plain, floe::kGhost + 1);
    floe::apply_cuts(b, even.dims, even.counts);
  });
}
