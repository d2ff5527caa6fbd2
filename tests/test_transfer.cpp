// The particle-grid transfer: p2g keeps mass and momentum, the trilinear kernel
// reproduces linear fields, and a uniform flow survives p2g + g2p unchanged.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "kernels/scatter.hpp"
#include "setup/make_simulation.hpp"
#include "stages/stages.hpp"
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
  floe::Exec cpu;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> pos(0.0, 1.0), vel(-2.0, 2.0);
  const int n = 2000;
  std::vector<floe::Vec3f> hx(n);
  std::vector<double> hu(n);
  double sum_v = 0;
  for (int p = 0; p < n; ++p) {
    hx[p] = floe::Vec3f{float(pos(rng)), float(pos(rng)), float(pos(rng))};
    hu[p] = vel(rng);
    sum_v += hu[p];
  }
  floe::Array<floe::Vec3f> x(cpu, n);
  x.from_host(hx);
  std::vector<double> mom[3], w[3];
  floe::SplatTarget<3, 2> out;
  for (int a = 0; a < 3; ++a) {
    mom[a].assign(v.count(), 0.0), w[a].assign(v.count(), 0.0);
    out.c[a][0] = mom[a].data(), out.c[a][1] = w[a].data();
  }
  const floe::Vec3f* px = hx.data();
  const double* pu = hu.data();
  floe::splat_particles(
      cpu, v, x,
      [=](floe::Index p, floe::Splat<3, 2>& s) {
        floe::face_stencils(v, px[p].x, px[p].y, px[p].z, s.st);
        for (int a = 0; a < 3; ++a) s.val[a][0] = pu[p], s.val[a][1] = 1;
        return true;
      },
      out);
  for (int a = 0; a < 3; ++a) {
    double sum_m = 0, sum_w = 0;
    for (size_t l = 0; l < mom[a].size(); ++l) sum_m += mom[a][l], sum_w += w[a][l];
    EXPECT_NEAR(sum_w, n, 1e-9 * n) << "axis " << a;
    EXPECT_NEAR(sum_m, sum_v, 1e-9 * n) << "axis " << a;
  }
}

TEST(Transfer, BackendSplatEqualsAPlainLoopInAnyParticleOrder) {
  FLOE_REQUIRE_BACKEND();
  // The level set's volume splat (the backend's splat_particles: on the GPU
  // through each block's box in shared memory, or straight to the grid when the
  // box is too large) against a host loop. Seeded order keeps blocks compact;
  // shuffled, every block takes the direct path.
  floe::Scene s = floe::test::scene_from(R"(
domain: {size: [1, 0.5, 0.5], cell_size: 0.03125}
materials: {water: {density: 1000}}
fluids: [{shape: box, material: water, min: [0, 0, 0], max: [0.4, 0.3, 0.5]},
         {shape: sphere, material: water, center: [0.7, 0.3, 0.25], radius: 0.1}]
time: {frames: 1, fps: 30}
)");
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_SELF, floe::test::backend());
  for (bool shuffled : {false, true}) {
    if (shuffled) {
      std::vector<floe::Index> perm(sim.particles.size());
      for (size_t p = 0; p < perm.size(); ++p) perm[p] = floe::Index(p);
      std::shuffle(perm.begin(), perm.end(), std::mt19937(3));
      floe::Array<floe::Index> order(sim.exec, floe::Index(perm.size()));
      order.from_host(perm);
      floe::select_particles(sim.exec, sim.particles, order);
    }
    floe::build_level_set(sim, 0.0);
    const floe::GridView& v = sim.grid.view;
    std::vector<double> got = sim.grid.fraction.to_host(), want(v.count(), 0.0);
    std::vector<double> fill = sim.grid.fill.to_host();
    std::vector<int> solid = sim.grid.solid.to_host();
    for (const floe::Vec3f& x : floe::to_host(sim.particles).x)
      floe::for_corners(v, floe::stencil(v, x.x, x.y, x.z, 0.5, 0.5, 0.5),
                        [&](floe::Index l, double w) { want[l] += w; });
    double worst = 0, total = 0;
    for (floe::Index l = 0; l < v.count(); ++l) {
      double f = solid[l] ? 0.0 : want[l] / s.flip.particles_per_cell / fill[l];
      worst = std::max(worst, std::abs(got[l] - f));
      total += f;
    }
    EXPECT_LT(worst, 1e-12) << (shuffled ? "shuffled" : "seeded order");
    EXPECT_GT(total, 100.0);  // the scene has liquid to splat
  }
}

TEST(Transfer, BackendP2gEqualsAPlainLoopOverMixedMagnitudes) {
  FLOE_REQUIRE_BACKEND();
  // p2g with two densities (momentum, mass and count per face: the three-field
  // splat) and velocities from 1e-6 to 10 m/s in random signs, against a host
  // loop. On the GPU a block sums in fixed point scaled to its largest value,
  // so a small velocity beside a large one is where it would lose digits: the
  // face velocities must still agree to 1e-12 of the largest.
  floe::Scene s = floe::test::scene_from(R"(
domain: {size: [1, 0.5, 0.5], cell_size: 0.03125}
gravity: [0, 0, 0]
materials: {water: {density: 1000}, oil: {density: 800}}
fluids: [{shape: box, material: water, min: [0.2, 0.1, 0.1], max: [0.5, 0.4, 0.4]},
         {shape: box, material: oil, min: [0.5, 0.1, 0.1], max: [0.8, 0.4, 0.4]}]
time: {frames: 1, fps: 30}
)");
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_SELF, floe::test::backend());
  floe::HostParticles hp = floe::to_host(sim.particles);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> decade(-6.0, 1.0), sign(-1.0, 1.0);
  for (floe::Vec3f& u : hp.v)
    for (float* c : {&u.x, &u.y, &u.z})
      *c = float(std::copysign(std::pow(10.0, decade(rng)), sign(rng)));
  sim.particles.v.from_host(hp.v);
  floe::p2g(sim, 0.0);
  const floe::GridView& v = sim.grid.view;
  for (int a = 0; a < 3; ++a) {
    std::vector<double> mom(v.count(), 0.0), mass(v.count(), 0.0);
    for (floe::Index p = 0; p < hp.size(); ++p) {
      floe::Stencil st[3];
      floe::face_stencils(v, hp.x[p].x, hp.x[p].y, hp.x[p].z, st);
      double rho = s.materials[hp.material[p]].density;
      double c[3] = {hp.v[p].x, hp.v[p].y, hp.v[p].z};
      floe::for_corners(v, st[a], [&](floe::Index l, double w) {
        mom[l] += w * rho * c[a];
        mass[l] += w * rho;
      });
    }
    std::vector<double> got = sim.grid.u[a].to_host();
    double worst = 0, largest = 0;
    floe::Index faces = 0;
    for (floe::Index l = 0; l < v.count(); ++l) {
      if (mass[l] <= 0) continue;
      double want = mom[l] / mass[l];
      worst = std::max(worst, std::abs(got[l] - want));
      largest = std::max(largest, std::abs(want));
      ++faces;
    }
    EXPECT_GT(faces, 1000) << "axis " << a;  // the liquid reached the faces
    EXPECT_LT(worst, 1e-12 * largest) << "axis " << a;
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
  floe::Scene s =
      floe::test::scene_from(floe::test::free_block_yaml(0.5, -1.0, 0.25) + "flip: {ratio: 0.0}\n");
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

TEST(Transfer, ExtrapolationEqualsJacobiLayersOverAnyValidFaces) {
  FLOE_REQUIRE_BACKEND();
  // extrapolate_faces against the rule run plainly: each layer, every face of
  // the extent's inside without a value takes the mean of its neighbours that
  // had one before the layer. The valid faces are a ball with holes, a slab
  // touching the extent's edge and a lone face, so rows with gaps, rows next
  // to empty ones and the outermost layer all occur. Same sums in the same
  // order: the values must be equal to the last bit.
  floe::Scene s = floe::test::scene_from(R"(
domain: {size: [1, 0.75, 0.5], cell_size: 0.0625}
materials: {water: {density: 1000}}
fluids: [{shape: box, material: water, min: [0, 0, 0], max: [0.25, 0.25, 0.25]}]
time: {frames: 1, fps: 30}
)");
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_SELF, floe::test::backend());
  const floe::GridView& v = sim.grid.view;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> value(-1.0, 1.0), coin(0.0, 1.0);
  std::vector<std::vector<double>> want(3);
  for (int a = 0; a < 3; ++a) {
    std::vector<double> u(v.count());
    std::vector<int> ok(v.count(), 0);
    for (floe::Index l = 0; l < v.count(); ++l) {
      int i, j, k;
      v.ijk(l, i, j, k);
      double r2 = (i - 9.5) * (i - 9.5) + (j - 6.0) * (j - 6.0) + (k - 4.0) * (k - 4.0);
      ok[l] = (r2 < 9.0 && coin(rng) < 0.8) || (k < -1 && j > 8) || l == 300;
      u[l] = ok[l] ? value(rng) : 0.0;
    }
    sim.grid.u[a].from_host(u);
    sim.grid.valid[a].from_host(ok);
    for (int layer = 0; layer < floe::kGhost; ++layer) {
      std::vector<double> u1 = u;
      std::vector<int> ok1 = ok;
      for (floe::Index l = 0; l < v.count(); ++l) {
        int i, j, k;
        v.ijk(l, i, j, k);
        if (ok[l] || !v.interior(i, j, k)) continue;
        double sum = 0;
        int n = 0;
        for (int b = 0; b < 3; ++b)
          for (int d = -1; d <= 1; d += 2) {
            floe::Index m = l + d * v.stride(b);
            if (ok[m]) sum += u[m], ++n;
          }
        if (n > 0) u1[l] = sum / n, ok1[l] = 2 + layer;
      }
      u = u1, ok = ok1;
    }
    want[a] = u;
  }
  floe::extrapolate_faces(sim, sim.grid.u, sim.grid.valid, floe::kGhost);
  for (int a = 0; a < 3; ++a) {
    std::vector<double> got = sim.grid.u[a].to_host();
    floe::Index grown = 0, wrong = 0;
    for (floe::Index l = 0; l < v.count(); ++l) {
      wrong += got[l] != want[a][l];
      grown += want[a][l] != 0.0;
    }
    EXPECT_EQ(wrong, 0) << "axis " << a;
    EXPECT_GT(grown, 500) << "axis " << a;  // the layers reached well past the ball
  }
}

namespace {

/// A block turning at 2 rad/s about z through its centre, no gravity, after one
/// p2g and g2p with `transfer`: the worst velocity error against the rigid motion
/// (relative to the largest speed), the worst affine error (APIC), and the
/// angular momentum about the centre after over before.
struct TurnAfterTransfer {
  double velocity = 0, affine = 0, momentum = 0;
};
TurnAfterTransfer turn_after_transfer(const std::string& flip) {
  bool apic = flip.find("apic") != std::string::npos;
  std::string yaml = floe::test::free_block_yaml(0, 0, 0);
  yaml.replace(yaml.find("velocity: [0, 0, 0]"), 19, "velocity: [0, 0, 0], spin: [0, 0, 2]");
  floe::Scene s = floe::test::scene_from(yaml + "flip: {" + flip + "}\n");
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  auto momentum = [&] {
    floe::HostParticles hp = floe::to_host(sim.particles);
    double l = 0;
    for (size_t p = 0; p < hp.x.size(); ++p)
      l += (hp.x[p].x - 0.5) * hp.v[p].y - (hp.x[p].y - 0.5) * hp.v[p].x;
    double all = 0;
    MPI_Allreduce(&l, &all, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    return all;
  };
  double before = momentum();
  floe::HostParticles start = floe::to_host(sim.particles);
  floe::p2g(sim, 1e-9);
  floe::g2p_advect(sim, 1e-9);  // samples where the particles were, then moves them 1e-9 s
  floe::HostParticles hp = floe::to_host(sim.particles);
  TurnAfterTransfer r;
  const double most = 2 * std::sqrt(0.5) * 0.25;  // the corners' speed
  for (size_t p = 0; p < hp.x.size(); ++p) {
    double rx = start.x[p].x - 0.5, ry = start.x[p].y - 0.5;
    double u = hp.v[p].x, v = hp.v[p].y, w = hp.v[p].z;
    r.velocity = std::max({r.velocity, std::abs(u + 2 * ry) / most, std::abs(v - 2 * rx) / most,
                           std::abs(w) / most});
    if (apic)
      r.affine = std::max({r.affine, std::abs(hp.c[0][p].y + 2.0) / 2, std::abs(hp.c[1][p].x - 2.0) / 2,
                           std::abs(double(hp.c[0][p].x)) / 2, std::abs(double(hp.c[2][p].z)) / 2});
  }
  double worst[2] = {r.velocity, r.affine}, all[2];
  MPI_Allreduce(worst, all, 2, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  r.velocity = all[0], r.affine = all[1];
  r.momentum = momentum() / before;
  return r;
}

}  // namespace

TEST(Transfer, ApicCarriesARigidTurnThroughP2gAndG2pWherePicLosesIt) {
  FLOE_REQUIRE_BACKEND();
  // APIC's splat reproduces an affine velocity field at every face a particle
  // reaches, and its gather reads it back with its gradient: a rigid turn comes
  // back to round-off, its angular momentum kept. PIC averages the turn over each
  // face's particles and loses some of it, most at the block's rim.
  TurnAfterTransfer apic = turn_after_transfer("transfer: apic");
  EXPECT_LT(apic.velocity, 1e-5);
  EXPECT_LT(apic.affine, 1e-5);
  EXPECT_NEAR(apic.momentum, 1.0, 1e-6);
  TurnAfterTransfer pic = turn_after_transfer("transfer: flip, ratio: 0");
  EXPECT_GT(pic.velocity, 1e-2);
  EXPECT_LT(pic.momentum, 0.999);
  std::printf("a rigid turn through p2g and g2p: APIC velocity error %.2e, L %.9f; PIC %.2e, L %.6f\n",
              apic.velocity, apic.momentum, pic.velocity, pic.momentum);
}
