// Meshes: the inside test fills a closed mesh with its own volume; a closed
// mesh is an obstacle by its signed distance; an open one is refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "kernels/faces_k.hpp"
#include "model/mesh.hpp"
#include "model/scene.hpp"
#include "helpers.hpp"
#include "setup/make_simulation.hpp"

namespace {

/// Volume enclosed by a closed mesh (divergence theorem).
double enclosed_volume(const floe::TriangleMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles) {
    const auto &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
    v += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
         a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  return std::abs(v) / 6;
}

}  // namespace

TEST(Mesh, BunnyIsFilledWithItsVolume) {
  floe::TriangleMesh m = floe::read_mesh(floe::test::source_dir() + "/runs/bunny.obj");
  EXPECT_EQ(m.vertices.size(), 1839u);
  m.place({0, 0, 0}, 1.0);
  const double step = 1.0 / 32;
  long inside = 0;
  for (double x = m.lo[0] + step / 2; x < m.hi[0]; x += step)
    for (double y = m.lo[1] + step / 2; y < m.hi[1]; y += step)
      for (double z = m.lo[2] + step / 2; z < m.hi[2]; z += step) inside += m.contains({x, y, z});
  double filled = inside * step * step * step, exact = enclosed_volume(m);
  EXPECT_NEAR(filled / exact, 1.0, 0.03) << filled << " vs " << exact << " m^3";
  EXPECT_FALSE(m.contains({m.hi[0] + 0.1, 0, 0}));
}

TEST(Mesh, SceneNamesAMissingMeshFile) {
  try {
    floe::test::scene_from(R"(
domain: {size: [1, 1, 1], cell_size: 0.125}
materials: {plastic: {density: 800, mode: rigid}}
bodies:
  - {shape: mesh, file: no_such.obj, center: [0.5, 0.5, 0.5], size: 0.5, material: plastic}
time: {frames: 1, fps: 30}
)");
    FAIL();
  } catch (const floe::SceneError& e) {
    EXPECT_EQ(e.key, "bodies[0].file");
    EXPECT_EQ(e.line, 5);
    EXPECT_NE(std::string(e.what()).find("no_such.obj"), std::string::npos);
  }
}

TEST(Mesh, ACubesSignedDistanceIsNegativeInsideAndTheDistanceNearItsFaces) {
  // The unit cube [0, 1]^3, twelve triangles, closed; sampled every 0.05 m.
  floe::TriangleMesh m;
  for (int v = 0; v < 8; ++v) m.vertices.push_back({double(v & 1), double((v >> 1) & 1), double(v >> 2)});
  int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (auto& q : quads) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  EXPECT_EQ(floe::open_edges(m), 0);
  double h = 0.05;
  std::array<int, 3> n{41, 41, 41};
  std::vector<double> d = floe::signed_distance(m, h, {-0.5, -0.5, -0.5}, n, 4);
  auto at = [&](int i, int j, int k) { return d[(std::size_t(k) * n[1] + j) * n[0] + i]; };
  // (0.5, 0.5, 0.5) is point (20, 20, 20): deep inside, beyond the band.
  EXPECT_LT(at(20, 20, 20), 0);
  // Along x through the middle, x = -0.5 + 0.05 i: near the face x = 0 the
  // distance is -x (outside positive), to the grid's single precision.
  for (int i = 8; i <= 12; ++i) EXPECT_NEAR(at(i, 20, 20), 0.5 - h * i, 1e-5) << "x = " << -0.5 + h * i;
  // Outside the band: positive.
  EXPECT_GT(at(0, 20, 20), 0);
  m.triangles.pop_back();  // a hole
  EXPECT_GT(floe::open_edges(m), 0);
}

TEST(Mesh, AStillPoolOverAMeshSlopeIsHydrostaticAndNoParticleEntersIt) {
  FLOE_REQUIRE_BACKEND();
  // runs/validation/slope.obj: y = 0.15 (0.4 - x) / 0.4 under 0.2 m of water.
  std::string slope = floe::test::source_dir() + "/runs/validation/slope.obj";
  std::string text =
      "domain: {size: [0.4, 0.3, 0.1], cell_size: 0.0125}\n"
      "materials: {water: {density: 1000}}\n"
      "fluids: [{shape: box, material: water, min: [0, 0, 0], max: [0.4, 0.2, 0.1]}]\n"
      "obstacles: [{shape: mesh, file: " + slope + ", center: [0.2, 0.059375, 0.05], size: 0.5}]\n"
      "time: {frames: 10, fps: 20}\n";
  floe::Scene s = floe::test::scene_from(text);
  // The largest particle speed of a run: the flat pool's is its settling's.
  auto fastest = [](floe::Simulation& sim, floe::RunSummary* summary) {
    double most = 0;
    floe::RunOptions opt = floe::test::unwritten();
    opt.check = true;  // no particle deeper than 1e-3 cells in the mesh, after every step
    opt.after_step = [&most](floe::Simulation& s) { most = std::max(most, floe::measure(s).max_speed); };
    *summary = floe::run(sim, opt);
    return most;
  };
  floe::Simulation flat = floe::make_simulation(floe::test::scene_from(text, {"obstacles=[]"}),
                                                MPI_COMM_WORLD, floe::test::backend());
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::RunSummary r, r_flat;
  double flat_speed = fastest(flat, &r_flat), speed = fastest(sim, &r);
  // A slope that counted its cut cells as air drove 1 m/s currents (the flat pool 0.11).
  EXPECT_LT(speed, 1.5 * flat_speed) << "the slope drives currents of its own";
  // The level from what the liquid fills and the slope's 0.003 m^3 in the box.
  double H = (r.end.filled_volume + 0.4 * 0.15 / 2 * 0.1) / (0.4 * 0.1), rho_g = 1000 * 9.81;
  std::vector<double> P = sim.grid.pressure.to_host();
  double to_pa = floe::pressure_to_pascals(sim), worst = 0;
  for (int c = 0; c < 7; ++c) {  // a cell above the slope, from x = 0.05 to 0.35
    double x = 0.05 + 0.05 * c, y = 0.15 * (0.4 - x) / 0.4 + s.h;
    int i = int(x / s.h), j = int(y / s.h), k = 4;
    if (!sim.grid.view.owned(i, j, k)) continue;
    double p = P[sim.grid.view.idx(i, j, k)] * to_pa, ideal = rho_g * (H - (j + 0.5) * s.h);
    worst = std::max(worst, std::abs(p - ideal) / (rho_g * H));
  }
  double all = 0;
  MPI_Allreduce(&worst, &all, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  EXPECT_LT(all, 0.02) << "of rho g H off hydrostatic just above the slope";
  // A mesh with a hole has no inside: refused, naming the key.
  std::string dir = floe::test::shared_dir("open_mesh"), obj = dir + "/open.obj";
  if (floe::test::world_rank() == 0) {
    std::filesystem::create_directories(dir);
    std::ofstream f(obj);
    f << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\n";  // a missing face
  }
  MPI_Barrier(MPI_COMM_WORLD);
  try {
    floe::test::scene_from(
        "domain: {size: [1, 1, 1], cell_size: 0.125}\nmaterials: {water: {density: 1000}}\n"
        "fluids: [{shape: box, material: water, min: [0, 0, 0], max: [1, 0.5, 1]}]\n"
        "obstacles: [{shape: mesh, file: " + obj + ", center: [0.5, 0.5, 0.5], size: 0.5}]\n"
        "time: {frames: 1, fps: 30}\n");
    FAIL() << "an open mesh was taken as an obstacle";
  } catch (const floe::SceneError& e) {
    EXPECT_EQ(e.key, "obstacles[0].file");
    EXPECT_NE(std::string(e.what()).find("not closed"), std::string::npos) << e.what();
  }
}

TEST(Mesh, AFacesOpenShareFromItsCornersIsAPlanesExactly) {
  // Planes across a unit square at every angle and offset: the share from the
  // corner distances against the area on the open side counted on a 400^2 lattice.
  for (int t = 0; t < 24; ++t)
    for (int o = -6; o <= 6; ++o) {
      double a = 0.2618 * t + 0.1, n[2] = {std::cos(a), std::sin(a)}, d = 0.13 * o;
      auto dist = [&](double x, double y) { return n[0] * (x - 0.5) + n[1] * (y - 0.5) + d; };
      double phi[4] = {dist(0, 0), dist(1, 0), dist(1, 1), dist(0, 1)};
      int in = 0, m = 400;
      for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j) in += dist((i + 0.5) / m, (j + 0.5) / m) >= 0;
      double exact = double(in) / (m * m);
      double expect = exact < floe::kLeastOpen ? 0.0 : exact;
      EXPECT_NEAR(floe::open_share(phi), expect, 3e-3) << "angle " << a << ", offset " << d;
    }
  // Two open corners apart: joined across the middle where it is open, two
  // triangles where it is not.
  double joined[4] = {1, -0.2, 1, -0.2}, apart[4] = {0.2, -1, 0.2, -1};
  EXPECT_GT(floe::open_share(joined), 0.5);
  EXPECT_NEAR(floe::open_share(apart), 2 * 0.5 * (0.2 / 1.2) * (0.2 / 1.2), 1e-12);
}

namespace {

/// Particles past a plate from x0 to x1 (thinner than a cell, across a tank,
/// water on its low side) after 0.3 s, over every rank.
double particles_past_plate(const std::string& name, double x0, double x1) {
  const double across[2] = {x0, x1}, up[2] = {-0.1, 0.4}, deep[2] = {-0.1, 0.2};
  std::string obj = floe::test::box_obj(name, across, up, deep);
  char place[160];
  std::snprintf(place, sizeof place, "center: [%.17g, 0.15, 0.05], size: 0.5", 0.5 * (x0 + x1));
  std::string text =
      "domain: {size: [0.4, 0.2, 0.1], cell_size: 0.0125}\n"
      "materials: {water: {density: 1000}}\n"
      "fluids: [{shape: box, material: water, min: [0, 0, 0], max: [0.2, 0.15, 0.1]}]\n"
      "obstacles: [{shape: mesh, file: " + obj + ", " + place + "}]\n"
      "time: {frames: 6, fps: 20}\n";
  floe::Simulation sim = floe::make_simulation(floe::test::scene_from(text), MPI_COMM_WORLD,
                                               floe::test::backend());
  floe::RunOptions opt = floe::test::unwritten();
  opt.check = true;
  floe::run(sim, opt);
  std::vector<floe::Vec3f> x = sim.particles.x.to_host();
  double past = 0, all = 0;
  for (const floe::Vec3f& p : x) past += p.x > x1 ? 1 : 0;
  MPI_Allreduce(&past, &all, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  return all;
}

}  // namespace

TEST(Mesh, ALinesTwoCrossingsMarkTheFaceAThinPartLiesAcross) {
  // Centres at (i + 0.5, j + 0.5, k + 0.5), 8 x 4 x 4 cells of 1 m. A box 0.3
  // thick between the centres x = 2.5 and 3.5 and through every line along x
  // marks cell 3's low x face on every line, nothing else; one whose sides lie
  // on the lines y = 1.5 and 2.5 marks those lines and the ones between (a
  // line along the surface meets it: the box is closed); a box thicker than
  // the gap between two centres marks nothing.
  const std::array<int, 3> first = {0, 0, 0};
  const std::array<int, 3> n = {8, 4, 4};
  auto marked = [&](const floe::TriangleMesh& m, int a) {
    std::vector<std::array<int, 3>> out;
    std::array<std::vector<unsigned char>, 3> t = floe::crossed_twice(m, 1.0, first, n);
    for (int k = 0; k < n[2]; ++k)
      for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i)
          if (t[a][(k * n[1] + j) * n[0] + i]) out.push_back({i, j, k});
    return out;
  };
  floe::TriangleMesh across = floe::box_mesh({3.1, -1, -1}, {3.4, 9, 9});
  std::vector<std::array<int, 3>> x = marked(across, 0);
  EXPECT_EQ(x.size(), 16u);
  for (const auto& c : x) EXPECT_EQ(c[0], 3);
  EXPECT_TRUE(marked(across, 1).empty());
  EXPECT_TRUE(marked(across, 2).empty());
  x = marked(floe::box_mesh({3.1, 1.5, -1}, {3.4, 2.5, 9}), 0);
  EXPECT_EQ(x.size(), 8u);
  for (const auto& c : x) EXPECT_TRUE(c[0] == 3 && (c[1] == 1 || c[1] == 2)) << c[0] << ' ' << c[1];
  // A line through the shared edge of two triangles (each box face's diagonal)
  // meets the surface once there, not twice: a box face alone marks nothing.
  floe::TriangleMesh face = floe::box_mesh({3.1, -1, -1}, {3.4, 9, 9});
  face.triangles = {face.triangles[8], face.triangles[9]};  // the x = 3.1 face, split along y = z
  EXPECT_TRUE(marked(face, 0).empty());
  face.triangles.push_back({face.triangles[0][0], face.triangles[0][2], face.triangles[0][1]});
  EXPECT_EQ(marked(face, 0).size(), 0u) << "the same triangle twice is the same point";
  EXPECT_TRUE(marked(floe::box_mesh({2.2, -1, -1}, {5.7, 9, 9}), 0).empty());
}

TEST(Mesh, APlateThinnerThanACellHoldsTheLiquidBack) {
  FLOE_REQUIRE_BACKEND();
  // A plate 0.4 cells thick across a tank, through a row of cell centres (x =
  // 16.5 h), water on one side: the cells it passes through are open at both
  // faces across it, but solid, or the water went through the plate.
  const double h = 0.0125;
  EXPECT_EQ(particles_past_plate("thin_plate", 16.3 * h, 16.7 * h), 0)
      << "particles went through a plate 0.4 cells thick in 0.3 s";
}

TEST(Mesh, APlateBetweenTheCentresAndTheCornersHoldsTheLiquidBack) {
  FLOE_REQUIRE_BACKEND();
  // The same plate between the corners' plane x = 16 h and the centres' x =
  // 16.5 h: neither a centre nor a corner lies in it, and the distance there
  // sees nothing; the line between the centres on either side crosses it
  // twice, which shuts the face between them.
  const double h = 0.0125;
  EXPECT_EQ(particles_past_plate("plate_between", 16.05 * h, 16.45 * h), 0)
      << "particles went through a plate 0.4 cells thick between a row of centres and corners";
}
