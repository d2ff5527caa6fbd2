// Moving obstacles: a motion's pose at a time (velocity, oscillation, spin,
// keyframes), a piston that drives the liquid ahead of it at its own speed,
// a restart mid-motion that continues bit for bit, and the scene's errors.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "driver/run.hpp"
#include "helpers.hpp"
#include "io/checkpoint.hpp"
#include "setup/make_simulation.hpp"
#include "stages/stages.hpp"

namespace fs = std::filesystem;

namespace {

/// A plate 0.04 m thick across a channel 0.1 m square, as a box mesh (reaching
/// past the channel's walls), written once into a folder every rank sees.
std::string plate_obj() {
  std::string dir = floe::test::shared_dir("plate_mesh"), obj = dir + "/plate.obj";
  if (floe::test::world_rank() == 0) {
    fs::create_directories(dir);
    std::ofstream f(obj);
    double lo[3] = {0, -0.05, -0.05}, hi[3] = {0.04, 0.15, 0.15};
    for (int v = 0; v < 8; ++v)
      f << "v " << (v & 1 ? hi[0] : lo[0]) << " " << (v & 2 ? hi[1] : lo[1]) << " "
        << (v & 4 ? hi[2] : lo[2]) << "\n";
    f << "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
  }
  MPI_Barrier(MPI_COMM_WORLD);
  return obj;
}

/// A channel 0.5 m long, full of water ahead of the plate, no gravity, open at
/// its far end; `motion` is the plate's.
std::string channel(const std::string& motion) {
  return "domain: {size: [0.5, 0.1, 0.1], cell_size: 0.0125, open: [x_max]}\n"
         "gravity: [0, 0, 0]\n"
         "materials: {water: {density: 1000}}\n"
         "fluids: [{shape: box, material: water, min: [0.05, 0, 0], max: [0.5, 0.1, 0.1]}]\n"
         "obstacles: [{shape: mesh, file: " +
         plate_obj() + ", center: [0.02, 0.05, 0.05], size: 0.2, motion: " + motion +
         "}]\n"
         "time: {frames: 10, fps: 20}\n";
}

}  // namespace

TEST(Motion, APoseFollowsItsMotion) {
  floe::Motion m;
  m.kind = floe::Motion::Kind::oscillate;
  m.amplitude = {0.1, 0, 0};
  m.period = 2;
  EXPECT_NEAR(m.at(0.5).offset[0], 0.1, 1e-12);  // a quarter period: the full amplitude
  EXPECT_NEAR(m.at(1.0).offset[0], 0.0, 1e-12);
  m.kind = floe::Motion::Kind::spin;
  m.spin = {0, 0, M_PI};  // half a turn a second about z through the pivot
  m.pivot = {1, 0, 0};
  floe::Vec3 x = m.at(1.0).apply({2, 0, 0});
  EXPECT_NEAR(x[0], 0, 1e-12);
  EXPECT_NEAR(x[1], 0, 1e-12);
  // Keyframes: offset linear, rotation slerped (90 degrees about y at the
  // second key: 45 halfway), held after the last.
  m.kind = floe::Motion::Kind::keyframes;
  m.centre = {0, 0, 0};
  m.keys = {{0, {0, 0, 0}, {0, 0, 0}}, {2, {1, 0, 0}, {0, 90, 0}}};
  floe::Pose half = m.at(1.0);
  EXPECT_NEAR(half.offset[0], 0.5, 1e-12);
  floe::Vec3 turned = half.apply({1, 0, 0});
  EXPECT_NEAR(turned[0], 0.5 + std::cos(M_PI / 4), 1e-9);
  EXPECT_NEAR(turned[2], -std::sin(M_PI / 4), 1e-9);  // about y: x turns towards -z
  floe::Vec3 back = half.undo(turned);
  EXPECT_NEAR(back[0], 1, 1e-12);
  EXPECT_NEAR(m.at(5.0).offset[0], 1.0, 1e-12);
}

TEST(Motion, APistonDrivesTheLiquidAheadOfItAtItsSpeed) {
  FLOE_REQUIRE_BACKEND();
  // Incompressible liquid filling a channel whose far end is open moves as a
  // plug at the piston's speed, and leaves at speed x area.
  floe::Scene s = floe::test::scene_from(channel("{velocity: [0.2, 0, 0]}"));
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::RunOptions opt = floe::test::unwritten();
  opt.check = true;  // none inside the plate, the count against what left
  floe::RunSummary r = floe::run(sim, opt);
  floe::HostParticles hp = floe::to_host(sim.particles);
  double sum[2] = {0, double(hp.size())}, all[2];
  for (const floe::Vec3f& v : hp.v) sum[0] += v.x;
  MPI_Allreduce(sum, all, 2, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  EXPECT_NEAR(all[0] / all[1], 0.2, 0.2 * 0.02) << "mean speed of the liquid, m/s";
  double out = double(sim.report.removed) * s.h * s.h * s.h / s.flip.particles_per_cell;
  EXPECT_NEAR(out / (0.2 * 0.01 * sim.time), 1.0, 0.05) << "outflow over speed x area x time";
  EXPECT_GT(r.end.particles, 0);
}

TEST(Motion, OnlyTheMovingMeshsFacesMove) {
  FLOE_REQUIRE_BACKEND();
  // The plate in a closed channel: its faces take its 0.2 m/s, the walls'
  // faces (the far end's too, where a wall cell's nearest mesh is the plate
  // once its distance is far) stay still.
  floe::Scene s = floe::test::scene_from(channel("{velocity: [0.2, 0, 0]}"), {"domain.open=[]"});
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::move_obstacles(sim, 0.01);
  std::vector<double> u = sim.grid.wall_u[0].to_host();
  std::vector<int> solid = sim.grid.solid.to_host();
  const floe::GridView& v = sim.grid.view;
  double plate = 0, walls = 0;
  for (int k = v.lo[2]; k < v.hi[2]; ++k)
    for (int j = v.lo[1]; j < v.hi[1]; ++j)
      for (int i = v.lo[0]; i <= v.hi[0]; ++i) {
        floe::Index l = v.idx(i, j, k), m = l - 1;
        if ((solid[l] != 0) == (solid[m] != 0)) continue;  // not a boundary face
        bool wall = i == 0 || i == v.n[0];
        (wall ? walls : plate) = std::max(wall ? walls : plate, std::abs(u[l]));
      }
  double got[2] = {plate, walls}, all[2];
  MPI_Allreduce(got, all, 2, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  EXPECT_NEAR(all[0], 0.2, 1e-9) << "the plate's faces";
  EXPECT_EQ(all[1], 0.0) << "the channel's end walls' faces";
}

TEST(Motion, ARestartMidMotionContinuesBitForBit) {
  FLOE_REQUIRE_BACKEND();
  if (floe::test::backend().backend != floe::Backend::cpu)
    GTEST_SKIP() << "GPU atomics add in no fixed order: bit-identity holds on the CPU backend";
  floe::Scene s = floe::test::scene_from(
      channel("{oscillate: {amplitude: [0.02, 0, 0], period: 0.4}}"),
      {"time.frames=4", "output.checkpoint_every=2", "output.checkpoint_minutes=0",
       "output.checkpoint_keep=5"});
  floe::test::Restarted r = floe::test::run_and_restart(s, floe::test::shared_dir("restart_motion"));
  floe::Simulation &a = r.whole, &b = r.resumed;
  EXPECT_EQ(r.from_frame, 2);
  EXPECT_EQ(b.step, a.step);
  EXPECT_EQ(b.report.removed, a.report.removed);
  EXPECT_EQ(floe::test::max_separation(floe::test::collect(a), floe::test::collect(b), s.h), 0.0);
}

TEST(Motion, BadMotionsAreSceneErrors) {
  auto key_of = [](const std::string& text) -> std::string {
    try {
      floe::test::scene_from(text);
    } catch (const floe::SceneError& e) {
      return e.key;
    }
    return "no error";
  };
  EXPECT_EQ(key_of(channel("{keyframes: [{time: 1, offset: [0.1, 0, 0]}, {time: 0.5}]}")),
            "obstacles[0].motion.keyframes[1].time");
  EXPECT_EQ(key_of(channel("{velocity: [1, 0, 0], spin: [0, 0, 1]}")), "obstacles[0].motion");
  EXPECT_EQ(key_of(channel("{oscillate: {amplitude: [0.1, 0, 0], period: 0}}")),
            "obstacles[0].motion.oscillate.period");
  EXPECT_EQ(key_of(channel("{velocity: [1, 0, 0], pivot: [0, 0, 0]}")), "obstacles[0].motion.pivot");
  // A box obstacle stays put.
  EXPECT_EQ(key_of("domain: {size: [1, 1, 1], cell_size: 0.125}\nmaterials: {water: {density: 1000}}\n"
                   "fluids: [{shape: box, material: water, min: [0, 0, 0], max: [1, 0.5, 1]}]\n"
                   "obstacles: [{shape: box, min: [0, 0, 0], max: [0.2, 0.2, 0.2], "
                   "motion: {velocity: [1, 0, 0]}}]\ntime: {frames: 1, fps: 30}\n"),
            "obstacles[0].motion");
}
