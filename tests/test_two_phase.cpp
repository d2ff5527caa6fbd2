// Two phases: liquids of different density in one solve, the air phase of
// MultiFLIP, and the immiscible constraint of Sec. 6 (Alg. 2).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "driver/pipeline.hpp"
#include "driver/run.hpp"
#include "setup/make_simulation.hpp"
#include "setup/scene_file.hpp"
#include "stages/stages.hpp"
#include "helpers.hpp"

namespace {

floe::Scene validation(const std::string& name, const std::vector<std::string>& sets = {}) {
  return floe::load_scene(floe::test::source_dir() + "/runs/validation/" + name, sets);
}

/// Largest particle speed seen while the scene runs `seconds`.
double max_speed_over(const floe::Scene& s, double seconds) {
  floe::test::Stepped run(s);
  floe::Simulation& sim = run.sim;
  double worst = 0;
  while (sim.time < seconds) {
    run.step_cfl(seconds);
    worst = std::max(worst, floe::measure(sim).max_speed);
  }
  return worst;
}

/// Per material: particle count and the sum of heights, over all ranks.
struct ByMaterial {
  std::vector<double> count, height;
};
ByMaterial by_material(floe::Simulation& sim) {
  size_t nm = sim.scene.materials.size();
  std::vector<double> local(2 * nm, 0.0), global(2 * nm);
  floe::HostParticles hp = floe::to_host(sim.particles);
  for (size_t p = 0; p < hp.x.size(); ++p) {
    local[hp.material[p]] += 1;
    local[nm + hp.material[p]] += hp.x[p].y;
  }
  MPI_Allreduce(local.data(), global.data(), int(2 * nm), MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  return {{global.begin(), global.begin() + nm}, {global.begin() + nm, global.end()}};
}

/// Share of the oil particles with water above them: below the top of the
/// water in their column (the highest cell at least half full of water) by
/// more than a cell.
double oil_under_water(floe::Simulation& sim, int water, int oil) {
  const floe::Scene& s = sim.scene;
  int nx = s.cells[0], ny = s.cells[1], nz = s.cells[2];
  std::vector<int> local(size_t(nx) * ny * nz, 0), count(local.size());
  floe::HostParticles hp = floe::to_host(sim.particles);
  auto cell = [&](const floe::Vec3f& x, int& i, int& j, int& k) {
    i = std::min(nx - 1, int(x.x / s.h)), j = std::min(ny - 1, int(x.y / s.h));
    k = std::min(nz - 1, int(x.z / s.h));
  };
  for (size_t p = 0; p < hp.x.size(); ++p) {
    if (hp.material[p] != water) continue;
    int i, j, k;
    cell(hp.x[p], i, j, k);
    ++local[(size_t(k) * ny + j) * nx + i];
  }
  MPI_Allreduce(local.data(), count.data(), int(local.size()), MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  double n[2] = {0, 0}, total[2];
  for (size_t p = 0; p < hp.x.size(); ++p) {
    if (hp.material[p] != oil) continue;
    int i, j, k;
    cell(hp.x[p], i, j, k);
    int top = -1;
    for (int jj = 0; jj < ny; ++jj)
      if (2 * count[(size_t(k) * ny + jj) * nx + i] >= s.flip.particles_per_cell) top = jj;
    n[0] += 1;
    n[1] += hp.x[p].y < top * s.h ? 1 : 0;  // below the top cell's floor
  }
  MPI_Allreduce(n, total, 2, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  return total[1] / total[0];
}

}  // namespace

TEST(TwoPhase, StackOfTwoDensitiesStaysAtRest) {
  FLOE_REQUIRE_BACKEND();
  // Oil (800) on water (1000) under a free surface, and water under air
  // (1000:1). Particles on a regular lattice: the stack is exactly
  // hydrostatic, so any motion is the solve's error.
  const std::vector<std::vector<std::string>> cases = {
      {"flip.jitter=0"}, {"flip.jitter=0", "fluids.1.material=water", "air.density=1.2"}};
  for (const auto& c : cases) EXPECT_LT(max_speed_over(validation("stack.yaml", c), 0.5), 1e-6);
  // Jittered particles move a little as they settle; two densities must not
  // move more than one liquid does.
  double one = max_speed_over(validation("stack.yaml", {"materials.oil.density=1000"}), 0.5);
  double oil = max_speed_over(validation("stack.yaml"), 0.5);
  double air =
      max_speed_over(validation("stack.yaml", {"fluids.1.material=water", "air.density=1.2"}), 0.5);
  EXPECT_LT(oil, 1.25 * one) << "one liquid " << one << " m/s";
  EXPECT_LT(air, 1.25 * one) << "one liquid " << one << " m/s";
}

TEST(TwoPhase, AirBubbleRises) {
  FLOE_REQUIRE_BACKEND();
  floe::Scene s = validation("bubble.yaml");
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  // The bubble's particles, by id: the air below the water's surface at the start.
  std::vector<std::int64_t> ids;
  floe::HostParticles start = floe::to_host(sim.particles);
  for (size_t p = 0; p < start.x.size(); ++p)
    if (start.material[p] == s.air && start.x[p].y < 0.6) ids.push_back(start.id[p]);
  std::sort(ids.begin(), ids.end());
  auto bubble_height = [&] {
    floe::HostParticles hp = floe::to_host(sim.particles);
    double local[2] = {0, 0}, global[2];
    for (size_t p = 0; p < hp.x.size(); ++p)
      if (std::binary_search(ids.begin(), ids.end(), hp.id[p]))
        local[0] += hp.x[p].y, local[1] += 1;
    MPI_Allreduce(local, global, 2, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    return global[0] / global[1];
  };
  double y0 = bubble_height();
  floe::Totals before = floe::measure(sim);
  floe::RunOptions opt = floe::test::unwritten(0);
  sim.scene.time.frames = 6;  // 0.2 s
  floe::run(sim, opt);
  double y1 = bubble_height();
  floe::Totals after = floe::measure(sim);
  EXPECT_NEAR(y0, 0.25, 0.01);
  // Buoyancy lifts the bubble by several cells in 0.2 s (from rest, under g
  // it could rise at most g t^2 / 2 = 0.2 m).
  EXPECT_GT(y1 - y0, 3 * s.h) << "from " << y0 << " to " << y1;
  EXPECT_LT(y1 - y0, 0.2);
  EXPECT_EQ(after.particles, before.particles);
  EXPECT_NEAR(after.filled_volume / before.filled_volume, 1.0, 0.02);
  EXPECT_DOUBLE_EQ(after.liquid_volume, before.liquid_volume);
}

TEST(TwoPhase, OilDropFloatsAndSeparatesFromWater) {
  FLOE_REQUIRE_BACKEND();
  // With either transfer. FLIP's noise strays oil particles past the release
  // distance, which Alg. 2 brings back: the release is asserted there (45
  // released, 1 and 2 ranks). APIC keeps the drop whole (none released,
  // measured), so it asserts the rest.
  for (const char* transfer : {"apic", "flip"}) {
    floe::Scene s = validation("oil_drop.yaml", {std::string("flip.transfer=") + transfer});
    floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
    ByMaterial start = by_material(sim);
    floe::RunOptions opt = floe::test::unwritten();
    floe::run(sim, opt);  // 2 s
    int water = s.material_index("water"), oil = s.material_index("oil");
    ByMaterial end = by_material(sim);
    double oil_y = end.height[oil] / end.count[oil], water_y = end.height[water] / end.count[water];
    EXPECT_GT(oil_y, water_y) << transfer << ": oil centre " << oil_y << " m, water " << water_y;
    double under = oil_under_water(sim, water, oil);
    EXPECT_LT(under, 0.05) << transfer;
    if (floe::test::world_rank() == 0)
      std::printf("%s: oil centre %.4f m, water %.4f m, oil under water %.4f, released %lld\n",
                  transfer, oil_y, water_y, under, sim.report.released);
    if (std::string(transfer) == "flip") EXPECT_GT(sim.report.released, 0);
    // Alg. 2 moves particles but never creates or removes them.
    EXPECT_EQ(end.count, start.count) << transfer;
  }
}

TEST(TwoPhase, ConservativeReleaseLeavesParticlesWhereTheyAre) {
  FLOE_REQUIRE_BACKEND();
  for (const char* rule : {"conservative", "paper"}) {
    // c = 1: every oil particle farther than the mean distance goes.
    floe::Scene s = validation("oil_drop.yaml", {"materials.oil.release_distance=1",
                                                 std::string("materials.oil.release=") + rule});
    floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
    floe::HostParticles before = floe::to_host(sim.particles);
    double sum[4] = {0, 0, 0, 0}, cm[4];  // the drop's centre of mass (equal masses)
    for (size_t p = 0; p < before.x.size(); ++p)
      if (before.body[p] == 0)
        sum[0] += before.x[p].x, sum[1] += before.x[p].y, sum[2] += before.x[p].z, sum[3] += 1;
    MPI_Allreduce(sum, cm, 4, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    floe::release_immiscible(sim, 0.01);
    floe::HostParticles after = floe::to_host(sim.particles);
    const floe::Body& b = sim.bodies[0];
    long long moved = 0, released = 0, off = 0;
    for (size_t p = 0; p < before.x.size(); ++p) {
      bool went = before.body[p] >= 0 && after.body[p] < 0;
      released += went;
      bool same = before.x[p].x == after.x[p].x && before.x[p].y == after.x[p].y &&
                  before.x[p].z == after.x[p].z;
      moved += !same;
      EXPECT_TRUE(before.v[p].x == after.v[p].x && before.v[p].y == after.v[p].y &&
                  before.v[p].z == after.v[p].z);
      if (went && !same)  // Alg. 2: back to within half a cell of the centre of mass
        for (int a = 0; a < 3; ++a) {
          double d = std::abs((&after.x[p].x)[a] - cm[a] / cm[3]);
          off += d > 0.5 * s.h + 1e-3 * s.h;
        }
    }
    long long g[3], l[3] = {moved, released, off};
    MPI_Allreduce(l, g, 3, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
    EXPECT_GT(g[1], 100) << rule;
    EXPECT_EQ(sim.report.released, g[1]) << rule;
    EXPECT_EQ(g[0], std::string(rule) == "paper" ? g[1] : 0) << rule;
    EXPECT_EQ(g[2], 0) << rule;
    EXPECT_EQ(b.members + g[1], b.seeded) << rule;
  }
}

TEST(TwoPhase, OneAndTwoRanksAgree) {
  FLOE_REQUIRE_BACKEND();
  if (floe::test::world_size() != 2) GTEST_SKIP() << "needs 2 ranks";
  // An oil drop falling through air into water: both new parts at once.
  floe::Scene s = validation("oil_drop.yaml", {"air.density=1.2"});
  floe::RunOptions opt = floe::test::unwritten(20);
  floe::Simulation two = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::run(two, opt);
  ByMaterial t = by_material(two);
  double c[4] = {0, 0, 0, 0};
  if (floe::test::world_rank() == 0) {
    floe::Simulation one = floe::make_simulation(s, MPI_COMM_SELF, floe::test::backend());
    floe::run(one, opt);
    for (int a = 0; a < 3; ++a) c[a] = one.bodies[0].com[a];
    floe::HostParticles hp = floe::to_host(one.particles);
    for (size_t p = 0; p < hp.x.size(); ++p) c[3] += hp.material[p] == s.air ? hp.x[p].y : 0;
  }
  MPI_Bcast(c, 4, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(two.bodies[0].com[a], c[a], 1e-3 * s.h) << "axis " << a;
  double air_y = t.height[s.air] / t.count[s.air];
  EXPECT_NEAR(air_y, c[3] / t.count[s.air], 1e-4 * s.h);
}
