// Bodies in water: Archimedes' draft of a floating block.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "stages/body_sums.hpp"
#include "driver/pipeline.hpp"
#include "driver/run.hpp"
#include "helpers.hpp"
#include "kernels/shape_match_k.hpp"
#include "setup/make_simulation.hpp"
#include "setup/scene_file.hpp"

namespace {

/// Mean height of the liquid over the columns with x < x_max: the particles'
/// volume per column (the liquid fraction, not clipped at 1, so water that
/// FLIP bunches up still counts once).
double surface_height(floe::Simulation& sim, double x_max) {
  const floe::GridView& v = sim.grid.view;
  std::vector<double> f = sim.grid.fraction.to_host();
  double local[2] = {0, 0}, global[2];
  for (int k = v.lo[2]; k < v.hi[2]; ++k)
    for (int i = v.lo[0]; i < v.hi[0]; ++i) {
      if ((i + 0.5) * v.h > x_max) continue;
      double column = 0;
      for (int j = v.lo[1]; j < v.hi[1]; ++j) column += f[v.idx(i, j, k)] * v.h;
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
  floe::test::Stepped run(s);
  floe::Simulation& sim = run.sim;
  // Settle for two seconds, then average the draft over the third: the block
  // bobs a little on the waves it makes.
  const double height = 0.25;  // the block's, along y
  double sum = 0;
  int samples = 0;
  while (sim.time < 3.0) {
    run.step_cfl(3.0);
    if (sim.time < 2.0) continue;
    double bottom = sim.bodies[0].com[1] - 0.5 * height;
    sum += surface_height(sim, 0.125) - bottom;
    ++samples;
  }
  double draft = sum / samples;
  // Archimedes: density 500 in water 1000 floats with half its height under water.
  EXPECT_NEAR(draft / (0.5 * height), 1.0, 0.05) << "mean draft " << draft << " m";
  // It keeps its shape: a rigid body's rotation stays a rotation.
  const double* R = sim.bodies[0].rotation;
  double det = R[0] * (R[4] * R[8] - R[5] * R[7]) - R[1] * (R[3] * R[8] - R[5] * R[6]) +
               R[2] * (R[3] * R[7] - R[4] * R[6]);
  EXPECT_NEAR(det, 1.0, 1e-9);
}

namespace {

const char* kThrow = R"(
domain: {size: [1.5, 0.5, 0.5], cell_size: 0.03125}
materials:
  water: {density: 1000}
  rubber: {density: 800, mode: quadratic, alpha: 0.5, beta: 0.5}
fluids: [{shape: box, material: water, min: [0, 0, 0], max: [1.5, 0.2, 0.5]}]
bodies: [{shape: sphere, material: rubber, center: [0.7, 0.3, 0.25], radius: 0.08, velocity: [1.0, -0.5, 0]}]
time: {frames: 4, fps: 20}
flip: {ratio: 0.95}
)";

/// Total momentum of all particles, x component, on all ranks.
double momentum_x(floe::Simulation& sim) {
  floe::HostParticles hp = floe::to_host(sim.particles);
  double local = 0, global = 0;
  for (size_t p = 0; p < hp.v.size(); ++p)
    local += floe::particle_mass(sim.scene, hp.material[p]) * hp.v[p].x;
  MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  return global;
}

}  // namespace

TEST(Bodies, SphereThrownIntoAPoolKeepsTheHorizontalMomentum) {
  FLOE_REQUIRE_BACKEND();
  // Gravity and the floor act vertically; the side walls are out of reach in
  // 0.2 s. So the x momentum of water and body together is conserved.
  floe::Scene s = floe::test::scene_from(kThrow);
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  double p0 = momentum_x(sim);
  floe::RunOptions opt = floe::test::unwritten();
  floe::run(sim, opt);
  double p1 = momentum_x(sim);
  EXPECT_GT(p0, 1.0);
  // Not to round-off, nor to 1 %: the free surface's ghost fluid and the
  // faces the extrapolation fills act on the particles like forces. Over
  // these 0.2 s the total strays up to +12 % with FLIP alone and back to
  // +0.3 % at the end (a 1 % check here passed on that return), up to +4 % and
  // 5.6 % under at the end with the density projection (the default), up to
  // +17 % with APIC (runs/bench/NOTES.md, 2026-12-22). What is kept is its
  // order: nothing may take a tenth of it.
  EXPECT_NEAR(p1 / p0, 1.0, 0.1) << "x momentum " << p0 << " -> " << p1 << " kg m/s";
}

TEST(Bodies, ABodyAcrossTheRankBoundaryMovesTheSameOnOneAndTwoRanks) {
  FLOE_REQUIRE_BACKEND();
  if (floe::test::world_size() != 2) GTEST_SKIP() << "compares a 2-rank run with a 1-rank run";
  floe::Scene s = floe::test::scene_from(kThrow);
  floe::RunOptions opt = floe::test::unwritten(20);
  floe::Simulation two = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::run(two, opt);
  double c[3] = {0, 0, 0};
  if (floe::test::world_rank() == 0) {
    floe::Simulation one = floe::make_simulation(s, MPI_COMM_SELF, floe::test::backend());
    floe::run(one, opt);
    for (int a = 0; a < 3; ++a) c[a] = one.bodies[0].com[a];
  }
  MPI_Bcast(c, 3, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(two.bodies[0].com[a], c[a], 1e-3 * s.h) << "axis " << a;
}

TEST(Bodies, ShapeMatchingSumsEqualAPlainLoopOverTheParticles) {
  FLOE_REQUIRE_BACKEND();
  // The backend's per-body sums (warp-grouped atomics on the GPU, per-thread
  // sums on the CPU) against one loop on the host, term by term (Eq. 11).
  floe::Scene s = floe::test::scene_from(kThrow);
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::RunOptions opt = floe::test::unwritten(5);  // the sphere has moved off its rest pose
  floe::run(sim, opt);
  std::vector<double> got = floe::body_step_sums(sim);
  floe::HostParticles hp = floe::to_host(sim.particles);
  std::vector<double> local(floe::kBodySums, 0.0), want(floe::kBodySums);
  const double* c = sim.bodies[0].com;
  for (size_t p = 0; p < hp.x.size(); ++p) {
    if (hp.body[p] != 0) continue;
    double m = floe::particle_mass(s, hp.material[p]), t[9];
    double d[3] = {hp.x[p].x - c[0], hp.x[p].y - c[1], hp.x[p].z - c[2]};
    floe::quadratic_terms(hp.rest[p].x, hp.rest[p].y, hp.rest[p].z, t);
    local[0] += m;
    for (int a = 0; a < 3; ++a) local[1 + a] += m * d[a];
    for (int a = 0; a < 3; ++a)
      for (int i = 0; i < 9; ++i) local[4 + 9 * a + i] += m * d[a] * t[i];
  }
  MPI_Allreduce(local.data(), want.data(), floe::kBodySums, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  ASSERT_EQ(got.size(), want.size());
  EXPECT_GT(want[0], 0);
  double scale = 0;
  for (double w : want) scale = std::max(scale, std::abs(w));
  for (int k = 0; k < floe::kBodySums; ++k)
    EXPECT_NEAR(got[k], want[k], 1e-12 * scale) << "sum " << k;
}

TEST(Bodies, CpuAndCudaMoveTheThrownSphereTheSame) {
  if (!floe::cuda_available()) GTEST_SKIP() << "no GPU here";
  // Same scene, both backends, 20 steps: the body sums (Eqs. 8-11), contact
  // (Eqs. 19-20) and the walls (Eqs. 17-18) on the GPU against the CPU. They
  // differ only by the order of floating-point sums, so the centres of mass
  // must agree to a small part of a cell.
  floe::Scene s = floe::test::scene_from(kThrow);
  floe::RunOptions opt = floe::test::unwritten(20);
  floe::Simulation cpu = floe::make_simulation(s, MPI_COMM_WORLD, floe::Exec{});
  floe::Simulation gpu =
      floe::make_simulation(s, MPI_COMM_WORLD, floe::make_exec("cuda", floe::test::world_rank()));
  floe::run(cpu, opt);
  floe::run(gpu, opt);
  double moved = 0;
  for (int a = 0; a < 3; ++a) {
    double d = cpu.bodies[0].com[a] - cpu.bodies[0].rest_com[a];
    moved += d * d;
    EXPECT_NEAR(gpu.bodies[0].com[a], cpu.bodies[0].com[a], 0.02 * s.h) << "axis " << a;
  }
  EXPECT_GT(std::sqrt(moved), 0.5 * s.h) << "the sphere must have moved for this to compare motion";
}

TEST(Bodies, NoWaterEndsInsideTheWallOfTheThinPipe) {
  FLOE_REQUIRE_BACKEND();
  // Fig. 9 at CI size: the pipe wall is two particle layers thick.
  floe::Scene s =
      floe::load_scene(floe::test::source_dir() + "/runs/fig09_pipe.yaml", {"time.frames=15"});
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::RunOptions opt = floe::test::unwritten();
  floe::run(sim, opt);
  const floe::Body& b = sim.bodies[0];
  const floe::Shape& tube = b.shape;
  floe::HostParticles hp = floe::to_host(sim.particles);
  long long inside = 0, fluid = 0;
  for (size_t p = 0; p < hp.x.size(); ++p) {
    if (hp.body[p] >= 0) continue;
    ++fluid;
    // Into the pipe's rest frame: q = R^T (x - c) + x_cm^0.
    double d[3] = {hp.x[p].x - b.com[0], hp.x[p].y - b.com[1], hp.x[p].z - b.com[2]}, q[3];
    for (int r = 0; r < 3; ++r)
      q[r] = b.rotation[r] * d[0] + b.rotation[3 + r] * d[1] + b.rotation[6 + r] * d[2] +
             b.rest_com[r];
    inside += tube.contains({q[0], q[1], q[2]});
  }
  long long local[2] = {inside, fluid}, global[2];
  MPI_Allreduce(local, global, 2, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
  EXPECT_GT(global[1], 100);
  EXPECT_EQ(global[0], 0) << "fluid particles inside the pipe wall";
  EXPECT_GT(sim.time, 0.49);
}

class SpinAlone : public testing::TestWithParam<std::pair<std::string, std::string>> {};

TEST_P(SpinAlone, ABodyAloneKeepsItsSpinWithApic) {
  FLOE_REQUIRE_BACKEND();
  // A box turning once a second in zero gravity, nothing else in the tank, over
  // one turn at 32 cells: nothing acts on it, so its angular momentum and
  // kinetic energy stay. With APIC the particles carry the body's motion to the
  // grid and back (the faces between air cells keep the particles' velocity); a
  // rigid body's particles move with its matched motion (kept to 1e-3 with each
  // constraint), a soft one's by Eq. 16 in the frame turning with it (beta 0.5:
  // it deforms halfway; within 1 % a turn, the 5 % over 5 turns issue 42 asks),
  // where FLIP with the paper's Eq. 16 keeps 0.46 of L (docs/validation.md).
  const std::string mode = GetParam().first, constraint = GetParam().second;
  floe::Scene s = floe::test::scene_from(
      "domain: {size: [1, 1, 1], cell_size: 0.03125}\ngravity: [0, 0, 0]\n"
      "materials: {steel: {density: 2000, mode: " + mode + ", alpha: 1.0, beta: 0.5, constraint: " +
      constraint +
      "}}\n"
      "bodies: [{shape: box, material: steel, min: [0.3, 0.35, 0.4], max: [0.7, 0.65, 0.6],\n"
      "          spin: [0, 0, 6.283185307179586]}]\n"
      "flip: {transfer: apic}\ntime: {frames: 20, fps: 20}\n");
  floe::test::Stepped run(s);
  floe::Simulation& sim = run.sim;
  run.step_cfl(1.0);
  std::vector<double> first = floe::body_motion(sim);
  while (sim.time < 1.0 - 1e-9) run.step_cfl(1.0);
  std::vector<double> last = floe::body_motion(sim);
  double within = mode == "rigid" ? 1e-3 : 1e-2;
  EXPECT_NEAR(last[2] / first[2], 1.0, within) << "L_z after one turn";
  EXPECT_NEAR(last[3] / first[3], 1.0, within) << "kinetic energy after one turn";
}

INSTANTIATE_TEST_SUITE_P(Bodies, SpinAlone,
                         testing::Values(std::make_pair("rigid", "shape_matching"),
                                         std::make_pair("rigid", "macklin"),
                                         std::make_pair("rigid", "rigid_fluid"),
                                         std::make_pair("linear", "shape_matching"),
                                         std::make_pair("quadratic", "shape_matching")),
                         [](const auto& info) { return info.param.first + "_" + info.param.second; });
