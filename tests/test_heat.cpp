// Heat (Eq. 21) and melting (Sec. 5.3).
#include <gtest/gtest.h>

#include <cmath>
#include <Eigen/Dense>
#include <sstream>

#include "driver/pipeline.hpp"
#include "driver/run.hpp"
#include "helpers.hpp"
#include "setup/make_simulation.hpp"
#include "setup/scene_file.hpp"

namespace {

/// A rigid ice block (at T = 0, melting at 0.5) across the middle of a 1 x 0.5 x 0.5
/// domain, zero gravity, the part beyond x = heater_from inside a heater at T = 2.
std::string ice_in_heater(double ice_diffusivity, double heater_from, int frames) {
  std::ostringstream s;
  s << "domain: {size: [1, 0.5, 0.5], cell_size: 0.0625}\n"
    << "gravity: [0, 0, 0]\n"
    << "materials:\n"
    << "  water: {density: 1000, diffusivity: 1.0e-4}\n"
    << "  ice: {density: 1000, mode: rigid, diffusivity: " << ice_diffusivity
    << ", melting_point: 0.5, melts_into: water}\n"
    << "bodies: [{shape: box, material: ice, min: [0.25, 0.125, 0.125], max: [0.75, 0.375, 0.375],"
    << " temperature: 0}]\n"
    << "heat:\n"
    << "  sources: [{shape: box, min: [" << heater_from << ", 0, 0], max: [1, 0.5, 0.5], temperature: 2}]\n"
    << "time: {frames: " << frames << ", fps: 10}\n";
  return s.str();
}

/// A bar along x of nx cells (4 x 4 across), left half at T = 1, right at 0, at rest.
std::string slab(int nx) {
  std::ostringstream s;
  s.precision(17);
  double h = 1.0 / nx;
  s << "domain: {size: [1, " << 4 * h << ", " << 4 * h << "], cell_size: " << h << "}\n"
    << "gravity: [0, 0, 0]\n"
    << "materials: {rod: {density: 1000, diffusivity: 1.0e-3}}\n"
    << "fluids:\n"
    << "  - {shape: box, material: rod, min: [0, 0, 0], max: [0.5, 1, 1], temperature: 1}\n"
    << "  - {shape: box, material: rod, min: [0, 0, 0], max: [1, 1, 1], temperature: 0}\n"
    << "time: {frames: 10, fps: 1, max_dt: 0.05}\n"
    << "flip: {jitter: 0.5}\n"
    << "heat: {solver: {rtol: 1.0e-10}}\n";
  return s.str();
}

struct SlabResult {
  double max_error, heat_start, heat_end;
};

SlabResult run_slab(int nx) {
  floe::Scene s = floe::test::scene_from(slab(nx));
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  auto total_heat = [&] {
    floe::HostParticles hp = floe::to_host(sim.particles);
    double local = 0, global = 0;
    for (float t : hp.temperature) local += t;
    MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    return global;
  };
  SlabResult r;
  r.heat_start = total_heat();
  floe::RunOptions opt = floe::test::unwritten();
  floe::run(sim, opt);
  r.heat_end = total_heat();
  // The erf solution of two half-spaces brought into contact at x = 1/2.
  double b = 1e-3, t = sim.time, local = 0;
  floe::HostParticles hp = floe::to_host(sim.particles);
  for (size_t p = 0; p < hp.x.size(); ++p) {
    double exact = 0.5 * std::erfc((hp.x[p].x - 0.5) / (2 * std::sqrt(b * t)));
    local = std::max(local, std::abs(hp.temperature[p] - exact));
  }
  MPI_Allreduce(&local, &r.max_error, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  return r;
}

}  // namespace

TEST(Heat, SlabConductionFollowsTheErfSolutionAndConvergesWithResolution) {
  FLOE_REQUIRE_BACKEND();
  SlabResult coarse = run_slab(32), fine = run_slab(64);
  EXPECT_LT(fine.max_error, 0.01) << "max |T - T_erf| at 64 cells";
  EXPECT_LT(fine.max_error, coarse.max_error) << "coarse " << coarse.max_error;
  // Insulated walls, no source: the particles' heat is kept.
  EXPECT_NEAR(fine.heat_end / fine.heat_start, 1.0, 1e-6);
  EXPECT_NEAR(coarse.heat_end / coarse.heat_start, 1.0, 1e-6);
}

TEST(Heat, HalfMeltedRigidBodyKeepsItsRestShapeAndTheRunItsMass) {
  FLOE_REQUIRE_BACKEND();
  // An ice block across the middle of the domain (where a rank boundary falls),
  // its right half inside a heater: that half melts, the rest stays a rigid body.
  floe::Scene s = floe::test::scene_from(ice_in_heater(1.0e-4, 0.5, 4));
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::Totals before = floe::measure(sim);
  long long members0 = sim.bodies[0].members;
  floe::RunOptions opt = floe::test::unwritten();
  floe::RunSummary r = floe::run(sim, opt);
  const floe::Body& b = sim.bodies[0];
  EXPECT_EQ(r.end.particles, before.particles);
  EXPECT_GT(sim.report.melted, members0 / 3);
  EXPECT_LT(sim.report.melted, 2 * members0 / 3);
  EXPECT_EQ(b.members + sim.report.melted, members0);
  // Mass per material: what melted is water now; the total is unchanged.
  floe::HostParticles hp = floe::to_host(sim.particles);
  double local[3] = {0, 0, 0}, global[3];
  Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(b.rotation);
  for (size_t p = 0; p < hp.x.size(); ++p) {
    local[0] += floe::particle_mass(s, hp.material[p]);
    if (hp.body[p] != 0) continue;
    Eigen::Vector3d q(hp.rest[p].x, hp.rest[p].y, hp.rest[p].z);
    Eigen::Vector3d x(hp.x[p].x, hp.x[p].y, hp.x[p].z);
    local[1] += (x - (R * q + Eigen::Vector3d(b.com))).squaredNorm();
    local[2] += 1;
  }
  MPI_Allreduce(local, global, 3, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  EXPECT_NEAR(global[0], before.particles * floe::particle_mass(s, 0), 1e-9 * global[0]);
  double rms = std::sqrt(global[1] / global[2]);
  EXPECT_LT(rms, 0.01 * 0.25) << "RMS deviation of the unmelted part from a rigid motion, m";
}

TEST(Heat, MeltingIsTheSameOnOneAndTwoRanks) {
  FLOE_REQUIRE_BACKEND();
  if (floe::test::world_size() != 2) GTEST_SKIP() << "compares a 2-rank run with a 1-rank run";
  floe::Scene s = floe::test::scene_from(ice_in_heater(1.0e-3, 0.6, 3));
  floe::RunOptions opt = floe::test::unwritten();
  floe::Simulation two = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::run(two, opt);
  long long one_melted = 0;
  if (floe::test::world_rank() == 0) {
    floe::Simulation one = floe::make_simulation(s, MPI_COMM_SELF, floe::test::backend());
    floe::run(one, opt);
    one_melted = one.report.melted;
  }
  MPI_Bcast(&one_melted, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  EXPECT_GT(two.report.melted, 0);
  EXPECT_EQ(two.report.melted, one_melted);
}

TEST(Heat, AColdSceneHasNoHeatStageAndNoTemperatures) {
  FLOE_REQUIRE_BACKEND();
  floe::Scene s = floe::test::scene_from(floe::test::dam_break_yaml(16, 8, 8));
  EXPECT_FALSE(s.heat.on);
  for (const floe::Stage& st : floe::build_pipeline(s, 1))
    EXPECT_NE(std::string(st.name), "diffuse_heat");
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  EXPECT_EQ(sim.particles.temperature.size(), 0);
  EXPECT_FALSE(sim.heat);
  floe::Scene hot = floe::test::scene_from(slab(16));
  floe::Simulation warm = floe::make_simulation(hot, MPI_COMM_WORLD, floe::test::backend());
  EXPECT_EQ(warm.particles.temperature.size(), warm.particles.size());
}

TEST(Heat, IceMeltingInHotWaterStaysBounded) {
  FLOE_REQUIRE_BACKEND();
  // Once a body has lost members its seeding shape is no longer its volume;
  // treating it so pushed the melt water around until the run blew up.
  floe::Scene s = floe::load_scene(floe::test::source_dir() + "/runs/ice_in_hot_water.yaml",
                                   {"time.frames=40"});
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::RunOptions opt = floe::test::unwritten();
  floe::RunSummary r = floe::run(sim, opt);  // throws on NaN or Inf
  EXPECT_GT(sim.report.melted, sim.bodies[0].seeded / 4);
  // Velocities that run away show first as a collapsing CFL step (about 90
  // steps with the fix; thousands without).
  EXPECT_LT(r.steps, 400);
  // Kinetic energy stays below the potential energy of lifting all the mass
  // through the whole domain height: nothing in the scene can supply more.
  double mass = r.end.particles * floe::particle_mass(s, 0);
  EXPECT_LT(r.end.kinetic_energy, mass * 9.81 * s.size[1]);
}
