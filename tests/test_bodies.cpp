// Bodies in water: Archimedes' draft of a floating block.
#include <gtest/gtest.h>

#include "floe/run.hpp"
#include "helpers.hpp"

namespace {

/// Mean height of the liquid over the columns with x < x_max, from the liquid fraction.
double surface_height(floe::Simulation& sim, double x_max) {
  const floe::GridView& v = sim.grid.view;
  std::vector<double> f = sim.grid.fraction.to_host();
  double local[2] = {0, 0}, global[2];
  for (int k = v.lo[2]; k < v.hi[2]; ++k)
    for (int i = v.lo[0]; i < v.hi[0]; ++i) {
      if ((i + 0.5) * v.h > x_max) continue;
      double column = 0;
      for (int j = v.lo[1]; j < v.hi[1]; ++j) column += std::min(f[v.idx(i, j, k)], 1.0) * v.h;
      local[0] += column;
      local[1] += v.lo[1] == 0 ? 1 : 0;  // count each column once (on the rank at its bottom)
    }
  // Columns split over ranks along y add up; only the bottom rank counts them.
  MPI_Allreduce(local, global, 2, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  return global[0] / global[1];
}

}  // namespace

TEST(Bodies, RigidBlockOfHalfDensityFloatsHalfSubmerged) {
  FLOE_REQUIRE_BACKEND();
  floe::Scene s =
      floe::load_scene(floe::test::source_dir() + "/runs/validation/floating_block.yaml");
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::RunOptions opt;
  opt.write = false;
  opt.quiet = true;
  floe::run(sim, opt);
  const double height = 0.25;  // the block's, along y
  double bottom = sim.bodies[0].com[1] - 0.5 * height;
  double draft = surface_height(sim, 0.125) - bottom;
  // Archimedes: density 500 in water 1000 floats with half its height under water.
  EXPECT_NEAR(draft / (0.5 * height), 1.0, 0.05) << "draft " << draft << " m";
  // It keeps its shape: a rigid body's rotation stays a rotation.
  const double* R = sim.bodies[0].rotation;
  double det = R[0] * (R[4] * R[8] - R[5] * R[7]) - R[1] * (R[3] * R[8] - R[5] * R[6]) +
               R[2] * (R[3] * R[7] - R[4] * R[6]);
  EXPECT_NEAR(det, 1.0, 1e-9);
}
