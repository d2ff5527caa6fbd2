// floe's own pressure solver (mgpcg) against PETSc on the same systems: the
// free surface, liquids of two densities, and the closed two-phase box, on
// this run's ranks (1 and 2 in CI).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "solvers/multigrid.hpp"
#include "backend/scan.hpp"
#include "setup/make_simulation.hpp"
#include "stages/stages.hpp"
#include "helpers.hpp"

namespace {

struct Projected {
  std::vector<double> u[3];
  std::vector<int> valid[3];
  floe::StepReport report;
  long long rounds = 0;  // halo rounds of the projection
};

/// The face velocities after one projection of a swirling, compressive field.
Projected project_with(const std::string& yaml, const std::string& solver,
                       std::vector<std::string> sets = {}) {
  sets.insert(sets.begin(), {"pressure.solver=" + solver, "pressure.rtol=1.0e-10"});
  floe::Scene s = floe::test::scene_from(yaml, sets);
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  long long before = sim.dec.clock->calls[floe::comm::kHalo];
  floe::test::project_swirl(sim, 0.01);
  Projected r;
  r.rounds = sim.dec.clock->calls[floe::comm::kHalo] - before;
  for (int a = 0; a < 3; ++a) {
    r.u[a] = sim.grid.u[a].to_host();
    r.valid[a] = sim.grid.valid[a].to_host();
  }
  r.report = sim.report;
  return r;
}

/// The largest face speed of a (over all ranks) and the largest difference from b.
void largest_speed_and_difference(const Projected& a, const Projected& b, double all[2]) {
  all[0] = all[1] = 0;  // what the caller reads if the assertion below returns early
  double scale = 0, diff = 0;
  for (int d = 0; d < 3; ++d) {
    ASSERT_EQ(a.valid[d], b.valid[d]);
    for (size_t l = 0; l < a.u[d].size(); ++l) {
      if (!a.valid[d][l]) continue;
      scale = std::max(scale, std::abs(a.u[d][l]));
      diff = std::max(diff, std::abs(a.u[d][l] - b.u[d][l]));
    }
  }
  double local[2] = {scale, diff};
  MPI_Allreduce(local, all, 2, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
}

struct Case {
  const char* name;
  const char* yaml;
};

// Without the density projection: its settling of the seeding would move the
// particles by each solver's own round-off before the projection compared.
const Case kCases[] = {
    {"free_surface", R"(
domain: {size: [1, 0.5, 0.5], cell_size: 0.03125}
materials: {water: {density: 1000}}
fluids: [{shape: box, material: water, min: [0.1, 0, 0], max: [0.8, 0.3, 0.5]},
         {shape: sphere, material: water, center: [0.5, 0.4, 0.25], radius: 0.08}]
time: {frames: 1, fps: 30}
flip: {density_projection: 0}
)"},
    {"oil_on_water", R"(
domain: {size: [0.5, 0.75, 0.5], cell_size: 0.03125}
materials: {water: {density: 1000}, oil: {density: 800}}
fluids: [{shape: box, material: water, min: [0, 0, 0], max: [0.5, 0.25, 0.5]},
         {shape: box, material: oil, min: [0, 0.25, 0], max: [0.5, 0.5, 0.5]}]
time: {frames: 1, fps: 30}
flip: {density_projection: 0}
)"},
    {"water_under_air", R"(
domain: {size: [0.5, 0.75, 0.5], cell_size: 0.03125}
materials: {water: {density: 1000}}
fluids: [{shape: box, material: water, min: [0, 0, 0], max: [0.5, 0.3, 0.5]}]
air: {density: 1.2}
time: {frames: 1, fps: 30}
flip: {density_projection: 0}
)"},
};

class MultigridAgainstPetsc : public testing::TestWithParam<Case> {};

}  // namespace

TEST_P(MultigridAgainstPetsc, GivesTheSameProjectedVelocities) {
  FLOE_REQUIRE_BACKEND();
  Projected ref = project_with(GetParam().yaml, "gamg");
  Projected mg = project_with(GetParam().yaml, "mgpcg");
  ASSERT_TRUE(ref.report.pressure_converged);
  ASSERT_TRUE(mg.report.pressure_converged);
  EXPECT_LE(mg.report.pressure_residual, 1e-10);
  double all[2];
  largest_speed_and_difference(ref, mg, all);
  ASSERT_GT(all[0], 0.1);
  // Both solves reach 1e-10 of ||rhs||: the fields may differ by about that.
  EXPECT_LT(all[1], 1e-7 * all[0]) << "largest face speed " << all[0] << " m/s";
  // The V-cycle is a preconditioner far beyond the Jacobi scale: on these
  // 16^3-32^3 boxes 1e-10 takes a few tens of iterations, not hundreds.
  EXPECT_LT(mg.report.pressure_iterations, 40);
}

INSTANTIATE_TEST_SUITE_P(Systems, MultigridAgainstPetsc, testing::ValuesIn(kCases),
                         [](const testing::TestParamInfo<Case>& i) { return i.param.name; });

TEST(Multigrid, GatheringEarlierAcrossRanksTakesFewerRoundsForTheSameProjection) {
  FLOE_REQUIRE_BACKEND();
  if (floe::test::world_size() < 2) GTEST_SKIP() << "gathers coarse levels across ranks";
  // 32 x 16 x 16 cells: by default the first coarse level (about 16 x 8 x 8 over
  // the ranks' boxes) is gathered; at most 128 cells keeps it on the ranks' boxes.
  const char* yaml = kCases[0].yaml;
  Projected early = project_with(yaml, "mgpcg");
  Projected late = project_with(yaml, "mgpcg", {"pressure.gather_cells=128"});
  ASSERT_TRUE(early.report.pressure_converged);
  ASSERT_TRUE(late.report.pressure_converged);
  double all[2];
  largest_speed_and_difference(early, late, all);
  ASSERT_GT(all[0], 0.1);
  EXPECT_LT(all[1], 1e-7 * all[0]) << "largest face speed " << all[0] << " m/s";
  EXPECT_LE(std::abs(early.report.pressure_iterations - late.report.pressure_iterations), 1);
  // Each level kept on the ranks' boxes exchanges before every half-sweep.
  EXPECT_LT(early.rounds, late.rounds) << early.report.pressure_iterations << " iterations";
}

// The smoother sweeps a level's cells in two lists apart (the box's outer layer,
// which reads ghost cells, and the rest), taken from the list of its update
// cells: together they are that list, each in its order. (CPU backend: a test
// file is not compiled for the GPU.)
TEST(Multigrid, EntriesWhereSplitsAListIntoItsKeptValuesInOrder) {
  floe::Exec cpu;
  std::mt19937 random(7);
  std::vector<int> cells;
  for (int c = 0; c < 5000; ++c)
    if (random() % 3 == 0) cells.push_back(c);
  floe::Array<int> list(cpu, 0);
  list.from_host(cells);
  auto outer = [](floe::Index c) { return c % 10 == 0 || c % 10 == 9; };
  std::vector<int> edge = floe::entries_where(cpu, list, outer).to_host();
  std::vector<int> inner =
      floe::entries_where(cpu, list, [&](floe::Index c) { return !outer(c); }).to_host();
  std::vector<int> want_edge, want_inner;
  for (int c : cells) (outer(c) ? want_edge : want_inner).push_back(c);
  EXPECT_EQ(edge, want_edge);
  EXPECT_EQ(inner, want_inner);
  EXPECT_EQ(edge.size() + inner.size(), cells.size());
  EXPECT_FALSE(edge.empty());
}

// CG's dot products of an iteration in one pass (reduce_sums): each sum as the
// one-value reduction gives it, here exact (whole numbers below 2^53). (CPU
// backend; the GPU's kernel is what the solves on FLOE_TEST_BACKEND=cuda take.)
TEST(Multigrid, SumsInOnePassAreTheSumsApart) {
  floe::Exec cpu;
  const floe::Index n = 100000;
  double got[3];
  floe::reduce_sums<3>(
      cpu, n,
      [](floe::Index i, double* v) {
        v[0] = 1.0, v[1] = double(i), v[2] = double(i % 7) * double(i);
      },
      got);
  double want2 = 0;
  for (floe::Index i = 0; i < n; ++i) want2 += double(i % 7) * double(i);
  EXPECT_EQ(got[0], double(n));
  EXPECT_EQ(got[1], double(n) * (n - 1) / 2);
  EXPECT_EQ(got[2], want2);
  EXPECT_EQ(got[2], floe::reduce_sum(cpu, n, [](floe::Index i) { return double(i % 7) * i; }));
}
