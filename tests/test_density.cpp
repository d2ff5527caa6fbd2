// The density projection (flip.density_projection, Kugelstadt et al. 2021): a
// block of particles squeezed to 1.6 times its rest density spreads back to
// rest density by moving its particles, with no velocity given to them; the
// seeding starts at rest density; a column at rest stays at rest; a turning
// block that spreads keeps its angular momentum.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "driver/pipeline.hpp"
#include "driver/run.hpp"
#include "helpers.hpp"
#include "setup/make_simulation.hpp"
#include "stages/stages.hpp"

namespace {

/// The block of free_block_yaml at rest, squeezed about its centre to `scale`
/// of its size along every axis (each particle kept, its velocity 0).
floe::Simulation squeezed_block(double projection, double scale) {
  floe::Scene s = floe::test::scene_from(
      floe::test::free_block_yaml(0, 0, 0),
      {"flip.density_projection=" + std::to_string(projection), "flip.ratio=1"});
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::HostParticles hp = floe::to_host(sim.particles);
  for (floe::Vec3f& x : hp.x) {
    x.x = float(0.5 + scale * (x.x - 0.5));
    x.y = float(0.5 + scale * (x.y - 0.5));
    x.z = float(0.5 + scale * (x.z - 0.5));
  }
  sim.particles.x.from_host(hp.x);
  return sim;
}

struct Relaxed {
  double start = 0, end = 0;  // filled volume over the particles' volume
  double max_speed = 0;       // m/s, at the end
};

/// `steps` steps of the scene's pipeline (dt 1/300 s) from the squeezed block.
Relaxed relax(double projection, int steps) {
  floe::test::Stepped run(squeezed_block(projection, 0.85));
  floe::Simulation& sim = run.sim;
  Relaxed r;
  floe::build_level_set(sim, 0.0);
  floe::Totals t = floe::measure(sim);
  r.start = t.filled_volume / t.liquid_volume;
  for (int n = 0; n < steps; ++n) run.step(1.0 / 300);
  floe::build_level_set(sim, 0.0);
  t = floe::measure(sim);
  r.end = t.filled_volume / t.liquid_volume;
  r.max_speed = t.max_speed;
  return r;
}

/// The most iterations the density solve took in the first 10 steps of `s`
/// (failures are EXPECTed none), and the particles `outside` says are out
/// at the end, over every rank.
template <class Outside>
std::pair<int, double> density_iterations_and_out(const floe::Scene& s, Outside outside) {
  floe::test::Stepped run(s);
  floe::Simulation& sim = run.sim;
  int worst = 0;
  for (int n = 0; n < 10; ++n) {
    run.step_cfl(1.0);
    worst = std::max(worst, sim.report.density_iterations);
  }
  EXPECT_EQ(sim.report.density_failures, 0);
  std::vector<floe::Vec3f> x = sim.particles.x.to_host();
  double out = 0, all = 0;
  for (const floe::Vec3f& p : x) out += outside(p) ? 1 : 0;
  MPI_Allreduce(&out, &all, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  return {worst, all};
}

}  // namespace

TEST(Density, ASqueezedBlockSpreadsBackToRestDensityWithoutMoving) {
  FLOE_REQUIRE_BACKEND();
  // 0.85^3 = 0.614 of its volume: its cells hold 1.63 times their share, so
  // the cells it fills hold about 0.614 of the particles' volume.
  Relaxed on = relax(1.0, 20), off = relax(0.0, 20);
  // (0.74, not 0.61: the squeezed block's edge cells count in part).
  EXPECT_LT(on.start, 0.78);
  // The divergence-free solve sees no velocity to correct: the block stays
  // squeezed without the projection...
  EXPECT_LT(off.end, 0.78);
  // ... and takes its volume back with it, to the jitter's few per mille.
  EXPECT_GT(on.end, 0.99);
  EXPECT_LT(on.end, 1.005);
  // Positions move, velocities do not: the block gains no speed.
  EXPECT_LT(on.max_speed, 1e-9);
}

TEST(Density, TheSeedingStartsAtRestDensity) {
  FLOE_REQUIRE_BACKEND();
  // The seeding's jitter leaves the filled volume of a dam break's column 2-3 %
  // under its particles'; the settling sweeps take it to within 1 %.
  auto filled = [](double projection) {
    floe::Scene s = floe::test::scene_from(
        floe::test::dam_break_yaml(32, 16, 8),
        {"flip.density_projection=" + std::to_string(projection)});
    floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
    floe::Totals t = floe::measure(sim);
    return t.filled_volume / t.liquid_volume;
  };
  double off = filled(0.0), on = filled(1.0);
  EXPECT_LT(off, 0.985);
  EXPECT_GT(on, 0.99);
  EXPECT_LT(on, 1.002);
}

TEST(Density, ALiquidSealedInAFullChamberIsSolvedRegionByRegion) {
  FLOE_REQUIRE_BACKEND();
  // A chamber of box walls full of water, the air outside it: the water's
  // system has no value fixed (no air beside it), and its excess cannot
  // leave, so unbalanced its solve ran to max_iterations every step
  // (DIVERGED_ITS, residual 8e8) and shifted nothing, or shifted particles
  // through a mesh wall; its mean taken out region by region, each solve
  // converges in a few iterations and the water stays inside.
  floe::Scene s = floe::test::scene_from(R"(
domain: {size: [1, 1, 1], cell_size: 0.03125}
materials: {water: {density: 1000}}
fluids: [{shape: box, material: water, min: [0.25, 0.125, 0.25], max: [0.75, 0.5, 0.75]}]
obstacles:
  - {shape: box, min: [0.1875, 0.0625, 0.1875], max: [0.8125, 0.125, 0.8125]}
  - {shape: box, min: [0.1875, 0.5, 0.1875], max: [0.8125, 0.5625, 0.8125]}
  - {shape: box, min: [0.1875, 0.125, 0.1875], max: [0.25, 0.5, 0.8125]}
  - {shape: box, min: [0.75, 0.125, 0.1875], max: [0.8125, 0.5, 0.8125]}
  - {shape: box, min: [0.25, 0.125, 0.1875], max: [0.75, 0.5, 0.25]}
  - {shape: box, min: [0.25, 0.125, 0.75], max: [0.75, 0.5, 0.8125]}
time: {frames: 1, fps: 10}
)");
  const double e = 1e-3;
  auto [worst, out] = density_iterations_and_out(s, [e](const floe::Vec3f& p) {
    return p.x < 0.25 - e || p.x > 0.75 + e || p.y < 0.125 - e || p.y > 0.5 + e ||
           p.z < 0.25 - e || p.z > 0.75 + e;
  });
  EXPECT_LT(worst, 50);
  EXPECT_EQ(out, 0) << "particles left the chamber";
  std::printf("a sealed chamber: the density solve's most iterations in 10 steps %d\n", worst);
}

TEST(Density, ALiquidAThinMeshPlateSealsIsSolvedAsSealed) {
  FLOE_REQUIRE_BACKEND();
  // Water from floor to ceiling left of a plate 0.4 cells thick between the
  // corners' plane x = 16 h and the centres' 16.5 h, air right of it: the
  // faces at x = 16 h are shut though both their cells are open (the line
  // between the centres crosses the plate twice), and the air beyond them is
  // not the water's: its region is sealed, and must be solved as sealed.
  const double h = 0.0125;
  const double x[2] = {16.05 * h, 16.45 * h}, y[2] = {-0.1, 0.3}, z[2] = {-0.1, 0.2};
  std::string obj = floe::test::box_obj("sealed_by_plate", x, y, z);
  char place[160];
  std::snprintf(place, sizeof place, "center: [%.17g, 0.1, 0.05], size: 0.4", 16.25 * h);
  floe::Scene s = floe::test::scene_from(
      "domain: {size: [0.4, 0.15, 0.1], cell_size: 0.0125}\n"
      "materials: {water: {density: 1000}}\n"
      "fluids: [{shape: box, material: water, min: [0, 0, 0], max: [0.2, 0.15, 0.1]}]\n"
      "obstacles: [{shape: mesh, file: " + obj + ", " + place + "}]\n"
      "time: {frames: 1, fps: 10}\n");
  auto [worst, past] =
      density_iterations_and_out(s, [h](const floe::Vec3f& p) { return p.x > 16.45 * h; });
  EXPECT_LT(worst, 50);
  EXPECT_EQ(past, 0) << "particles went through the plate";
  std::printf("water a thin plate seals: the density solve's most iterations in 10 steps %d\n",
              worst);
}

TEST(Density, ASqueezedTurningBlockSpreadsKeepingItsAngularMomentum) {
  FLOE_REQUIRE_BACKEND();
  // The squeezed block turning at 1 rad/s about y through its centre, pure
  // FLIP: as it spreads back, each particle's velocity turns with its shift
  // (v - G d), so the block keeps its angular momentum L and turns slower, as
  // a spinning skater opening her arms. Kept v (x x v changing by d x v),
  // L would grow with the block's size, as the square root of its moment of
  // inertia I about the axis (measured 1.1466 where I grew 1.3190 times).
  // The turn is first order and p2g's field is smeared at the block's
  // surface, where it spreads most: a quarter of that gain may be left
  // (measured 0.13 of it).
  floe::test::Stepped run(squeezed_block(1.0, 0.85));
  floe::Simulation& sim = run.sim;
  floe::HostParticles hp = floe::to_host(sim.particles);
  for (size_t p = 0; p < hp.x.size(); ++p)
    hp.v[p] = floe::Vec3f{float(hp.x[p].z - 0.5), 0.0f, float(0.5 - hp.x[p].x)};
  sim.particles.v.from_host(hp.v);
  auto turn = [&] {  // {L_y, I_y} over every rank
    std::vector<floe::Vec3f> x = sim.particles.x.to_host(), v = sim.particles.v.to_host();
    double local[2] = {0, 0}, all[2];
    for (size_t p = 0; p < x.size(); ++p) {
      double dx = x[p].x - 0.5, dz = x[p].z - 0.5;
      local[0] += dz * v[p].x - dx * v[p].z;
      local[1] += dx * dx + dz * dz;
    }
    MPI_Allreduce(local, all, 2, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    return std::make_pair(all[0], all[1]);
  };
  std::pair<double, double> start = turn();
  for (int n = 0; n < 20; ++n) run.step(1.0 / 300);
  std::pair<double, double> end = turn();
  double kept = end.first / start.first, grew = end.second / start.second;
  EXPECT_GT(grew, 1.15) << "the block did not spread";
  EXPECT_LT(std::abs(kept - 1), 0.25 * (std::sqrt(grew) - 1));
  if (floe::test::world_rank() == 0)
    std::printf("a squeezed turning block spreading: I grew %.4f times, L kept %.5f (v kept "
                "would give about %.4f)\n", grew, kept, std::sqrt(grew));
}
