// The particle-grid transfer: p2g keeps mass and momentum, the trilinear kernel
// reproduces linear fields, and a uniform flow survives p2g + g2p unchanged.
#include <gtest/gtest.h>

#include <random>

#include "floe/stages.hpp"
#include "helpers.hpp"
#include "kernels/transfer_k.hpp"

namespace {

floe::GridView single_box(int n, double h) {
  floe::GridView v;
  for (int a = 0; a < 3; ++a)
    v.lo[a] = 0, v.hi[a] = n, v.n[a] = n, v.ex[a] = n + 2 * floe::kGhost + 1;
  v.h = h;
  return v;
}

}  // namespace

TEST(Transfer, SplatConservesMassAndMomentum) {
  floe::GridView v = single_box(8, 0.125);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> pos(0.0, 1.0), vel(-2.0, 2.0);
  for (int a = 0; a < 3; ++a) {
    std::vector<double> mom(v.count(), 0.0), w(v.count(), 0.0);
    double ox, oy, oz, sum_v = 0;
    floe::sample_offset(a, ox, oy, oz);
    const int n = 2000;
    for (int p = 0; p < n; ++p) {
      double x = pos(rng), y = pos(rng), z = pos(rng), u = vel(rng);
      floe::splat(v, floe::stencil(v, x, y, z, ox, oy, oz), u, mom.data(), w.data());
      sum_v += u;
    }
    double sum_m = 0, sum_w = 0;
    for (size_t l = 0; l < mom.size(); ++l) sum_m += mom[l], sum_w += w[l];
    EXPECT_NEAR(sum_w, n, 1e-9 * n) << "axis " << a;
    EXPECT_NEAR(sum_m, sum_v, 1e-9 * n) << "axis " << a;
  }
}

TEST(Transfer, InterpolationIsExactForLinearFields) {
  floe::GridView v = single_box(8, 0.125);
  std::vector<double> f(v.count());
  auto linear = [](double x, double y, double z) { return 0.3 + 2 * x - 1.5 * y + 0.25 * z; };
  for (floe::Index l = 0; l < v.count(); ++l) {
    int i, j, k;
    v.ijk(l, i, j, k);
    f[l] = linear(i * v.h, (j + 0.5) * v.h, (k + 0.5) * v.h);  // an x-face grid
  }
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> pos(0.0, 1.0);
  for (int p = 0; p < 500; ++p) {
    double x = pos(rng), y = pos(rng), z = pos(rng);
    double got = floe::interpolate(v, floe::stencil(v, x, y, z, 0.0, 0.5, 0.5), f.data());
    EXPECT_NEAR(got, linear(x, y, z), 1e-12);
  }
}

TEST(Transfer, UniformFlowIsReproducedByP2gAndG2p) {
  FLOE_REQUIRE_BACKEND();
  // A pure-PIC transfer (a = 0) of a block clear of the walls, no gravity.
  floe::Scene s = floe::test::scene_from(R"(
domain: {size: [1, 1, 1], cell_size: 0.0625}
gravity: [0, 0, 0]
materials: {water: {density: 1000}}
fluids: [{shape: box, material: water, min: [0.25, 0.25, 0.25], max: [0.75, 0.75, 0.75],
          velocity: [0.5, -1.0, 0.25]}]
time: {frames: 1, fps: 30}
flip: {ratio: 0.0}
)");
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::p2g(sim, 0.01);
  floe::g2p_advect(sim, 0.01);
  floe::HostParticles hp = floe::to_host(sim.particles);
  double worst = 0;
  for (const floe::Vec3f& u : hp.v)
    worst = std::max({worst, std::abs(u.x - 0.5), std::abs(u.y + 1.0), std::abs(u.z - 0.25)});
  EXPECT_LT(worst, 1e-6);
  EXPECT_EQ(floe::measure(sim).particles, 8 * 8 * 8 * 8);  // 8^3 cells of 8
}
