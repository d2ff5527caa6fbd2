// Moving obstacles: a motion's pose at a time (velocity, oscillation, spin,
// keyframes), a piston that drives the liquid ahead of it at its own speed,
// a restart mid-motion that continues bit for bit, floe mesh's obstacle at a
// frame's time, and the scene's errors.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "driver/run.hpp"
#include "helpers.hpp"
#include "io/checkpoint.hpp"
#include "setup/make_simulation.hpp"
#include "stages/stages.hpp"
#include "tools/surface.hpp"

namespace fs = std::filesystem;

namespace {

/// A box mesh from lo to hi, written once into a folder every rank sees.
std::string box_obj(const std::string& name, const double lo[3], const double hi[3]) {
  std::string dir = floe::test::shared_dir(name + "_mesh"), obj = dir + "/" + name + ".obj";
  if (floe::test::world_rank() == 0) {
    fs::create_directories(dir);
    std::ofstream f(obj);
    for (int v = 0; v < 8; ++v)
      f << "v " << (v & 1 ? hi[0] : lo[0]) << " " << (v & 2 ? hi[1] : lo[1]) << " "
        << (v & 4 ? hi[2] : lo[2]) << "\n";
    f << "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";
  }
  MPI_Barrier(MPI_COMM_WORLD);
  return obj;
}

/// A plate 0.04 m thick across a channel 0.1 m square (reaching past its walls).
std::string plate_obj() {
  const double lo[3] = {0, -0.05, -0.05}, hi[3] = {0.04, 0.15, 0.15};
  return box_obj("plate", lo, hi);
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

TEST(Motion, AMovingBoxObstacleIsAPistonAsItsMeshIs) {
  FLOE_REQUIRE_BACKEND();
  // The plate as a box obstacle with the same motion: the mesh of its faces.
  std::string yaml = channel("{velocity: [0.2, 0, 0]}");
  std::size_t at = yaml.find("obstacles:"), end = yaml.find("\n", at);
  yaml.replace(at, end - at,
               "obstacles: [{shape: box, min: [0, -0.05, -0.05], max: [0.04, 0.15, 0.15], "
               "motion: {velocity: [0.2, 0, 0]}}]");
  floe::Scene s = floe::test::scene_from(yaml);
  ASSERT_TRUE(s.obstacles.empty());
  ASSERT_EQ(s.colliders.size(), 1u);
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::RunOptions opt = floe::test::unwritten();
  opt.check = true;
  floe::run(sim, opt);
  floe::HostParticles hp = floe::to_host(sim.particles);
  double sum[2] = {0, double(hp.size())}, all[2];
  for (const floe::Vec3f& v : hp.v) sum[0] += v.x;
  MPI_Allreduce(sum, all, 2, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  EXPECT_NEAR(all[0] / all[1], 0.2, 0.2 * 0.02) << "mean speed of the liquid, m/s";
}

TEST(Motion, APlateCarriesTheBodyItHitsAndTheBodyGoesOnWhenItStops) {
  FLOE_REQUIRE_BACKEND();
  // No gravity, no liquid: a plate at 0.2 m/s for 1 s, then still, meets a
  // rigid block 0.11 m ahead of it at t = 0.55 s. It carries the block at its
  // own speed, just ahead of it; when it stops, the block goes on at that
  // speed (nothing acts on it; before the plate's push reached bodies it moved
  // through the block, which stayed where it was).
  auto run_to = [](int frames, double& speed, double& back) {
    std::string yaml =
        "domain: {size: [0.6, 0.2, 0.2], cell_size: 0.0125}\n"
        "gravity: [0, 0, 0]\n"
        "materials: {wood: {density: 500, mode: rigid, alpha: 1.0}}\n"
        "bodies: [{shape: box, material: wood, min: [0.15, 0.05, 0.05], max: [0.25, 0.15, 0.15]}]\n"
        "obstacles: [{shape: box, min: [0, -0.05, -0.05], max: [0.04, 0.25, 0.25], motion: "
        "{keyframes: [{time: 0, offset: [0, 0, 0]}, {time: 1, offset: [0.2, 0, 0]}]}}]\n"
        "time: {frames: " + std::to_string(frames) + ", fps: 10}\n";
    floe::Scene s = floe::test::scene_from(yaml);
    floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
    floe::RunOptions opt = floe::test::unwritten();
    opt.check = true;  // none of its particles inside the plate
    floe::run(sim, opt);
    floe::HostParticles hp = floe::to_host(sim.particles);
    double sum[2] = {0, double(hp.size())}, all[2], least = 1e9;
    for (std::size_t p = 0; p < hp.size(); ++p)
      sum[0] += hp.v[p].x, least = std::min(least, double(hp.x[p].x));
    MPI_Allreduce(sum, all, 2, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    MPI_Allreduce(&least, &back, 1, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
    speed = all[0] / all[1];
  };
  double speed, back;
  run_to(9, speed, back);  // carried: the plate's front at 0.04 + 0.2 t = 0.22 m
  EXPECT_NEAR(speed, 0.2, 0.2 * 0.02) << "the block's speed while carried, m/s";
  EXPECT_GT(back, 0.22) << "the block's back, m: not inside the plate";
  EXPECT_LT(back, 0.22 + 0.0125) << "the block's back, m: within a cell of the plate";
  run_to(15, speed, back);  // half a second after the plate stopped (its front at 0.24 m)
  // While the stopped plate's faces held the block's cells (as liquid) to it,
  // the separation took 11 % of its speed (0.177 m/s); a body may now leave.
  EXPECT_NEAR(speed, 0.2, 0.2 * 0.02) << "the block's speed after the plate stopped, m/s";
  EXPECT_NEAR(back, 0.24 + 0.5 * 0.2, 0.0125) << "the block's back, m";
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

TEST(Motion, LiquidPushedThroughAGapMovesAtTheGapsTrueWidth) {
  FLOE_REQUIRE_BACKEND();
  // A still block narrows the channel from below to a gap of 5.75 of its 8
  // cells, its face a quarter cell above the centres of the cells it cuts: the
  // cut faces' open share (3/4) lets the liquid through the gap's true width,
  // so it crosses the gap 8 / 5.75 times as fast as it comes down the channel
  // (continuity); through a staircase gap 6 cells wide, 8 / 6 (4 % slower).
  const double h = 0.0125, top = 2.25 * h;
  const double lo[3] = {0.25, -0.05, -0.05}, hi[3] = {0.45, top, 0.15};
  std::string block = box_obj("gap_block", lo, hi);
  std::string yaml = channel("{velocity: [0.2, 0, 0]}");
  yaml.replace(yaml.find("}]\ntime"), 2,
               "}, {shape: mesh, file: " + block + ", center: [0.35, " +
                   std::to_string(0.5 * (top - 0.05)) + ", 0.05], size: 0.2}]");
  floe::Scene s = floe::test::scene_from(yaml, {"time.frames=6"});
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::run(sim, floe::test::unwritten());
  // The particles' mean speed along the channel ahead of the gap and in the
  // gap's middle, each well past the entrance's turn.
  floe::HostParticles hp = floe::to_host(sim.particles);
  double sum[4] = {0, 0, 0, 0}, all[4];
  for (std::size_t p = 0; p < hp.size(); ++p) {
    double x = hp.x[p].x;
    int at = x > 0.12 && x < 0.18 ? 0 : x > 0.33 && x < 0.41 ? 2 : -1;
    if (at >= 0) sum[at] += hp.v[p].x, sum[at + 1] += 1;
  }
  MPI_Allreduce(sum, all, 4, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  ASSERT_GT(all[1], 0);
  ASSERT_GT(all[3], 0);
  double ratio = (all[2] / all[3]) / (all[0] / all[1]);
  EXPECT_NEAR(ratio / (8 / 5.75), 1.0, 0.01) << "speed in the gap over ahead of it, over theory's";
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

TEST(Motion, FloeMeshDrawsTheObstacleWhereTheFrameHasIt) {
  FLOE_REQUIRE_BACKEND();
  // The plate at 0.2 m/s, frames at 20 fps: frame 2 (t = 0.1 s) has its back
  // face, 0 at rest, at x = 0.02 m.
  floe::Scene s = floe::test::scene_from(channel("{velocity: [0.2, 0, 0]}"), {"time.frames=2"});
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::RunOptions opt = floe::test::quiet_to(floe::test::shared_dir("mesh_motion"));
  floe::run(sim, opt);
  EXPECT_EQ(floe::mesh_frames(opt.out, MPI_COMM_WORLD), 6);  // 3 frames x liquid, obstacles
  if (floe::test::world_rank() != 0) return;
  std::ifstream ply(opt.out + "/meshes/obstacles_000002.ply", std::ios::binary);
  ASSERT_TRUE(ply.good());
  std::string line;
  long vertices = 0, faces = 0;
  while (std::getline(ply, line) && line != "end_header") {
    std::sscanf(line.c_str(), "element vertex %ld", &vertices);
    std::sscanf(line.c_str(), "element face %ld", &faces);
  }
  EXPECT_EQ(vertices, 8);
  EXPECT_EQ(faces, 12);  // the OBJ's 6 quads
  std::vector<float> xyz(3 * vertices);
  ply.read(reinterpret_cast<char*>(xyz.data()), std::streamsize(xyz.size() * sizeof(float)));
  float lo = 1e9f, hi = -1e9f;
  for (long v = 0; v < vertices; ++v) lo = std::min(lo, xyz[3 * v]), hi = std::max(hi, xyz[3 * v]);
  EXPECT_NEAR(lo, 0.02, 1e-6);
  EXPECT_NEAR(hi, 0.06, 1e-6);
  fs::remove_all(opt.out);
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
  // Obstacles are boxes or meshes.
  EXPECT_EQ(key_of("domain: {size: [1, 1, 1], cell_size: 0.125}\nmaterials: {water: {density: 1000}}\n"
                   "fluids: [{shape: box, material: water, min: [0, 0, 0], max: [1, 0.5, 1]}]\n"
                   "obstacles: [{shape: sphere, center: [0.5, 0.5, 0.5], radius: 0.1, "
                   "motion: {velocity: [1, 0, 0]}}]\ntime: {frames: 1, fps: 30}\n"),
            "obstacles[0].shape");
}
