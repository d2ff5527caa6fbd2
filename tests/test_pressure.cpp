// The pressure projection: a divergence-free result to the solver's tolerance,
// and a column of water at rest holding hydrostatic pressure.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "driver/pipeline.hpp"
#include "driver/run.hpp"
#include "setup/make_simulation.hpp"
#include "stages/stages.hpp"
#include "helpers.hpp"

namespace {

/// max |h div u| over owned liquid cells, and the 2-norm of rhs, on all ranks.
void divergence_norms(floe::Simulation& sim, double& max_div, double& rhs_norm) {
  const floe::MacGrid& g = sim.grid;
  const floe::GridView& v = g.view;
  std::vector<double> u[3] = {g.u[0].to_host(), g.u[1].to_host(), g.u[2].to_host()};
  std::vector<int> cell = g.cell.to_host();
  std::vector<double> rhs = g.rhs.to_host();
  double local[2] = {0, 0};
  for (int k = v.lo[2]; k < v.hi[2]; ++k)
    for (int j = v.lo[1]; j < v.hi[1]; ++j)
      for (int i = v.lo[0]; i < v.hi[0]; ++i) {
        floe::Index l = v.idx(i, j, k);
        if (cell[l] != floe::kLiquid) continue;
        double d = 0;
        for (int a = 0; a < 3; ++a) d += u[a][l + v.stride(a)] - u[a][l];
        local[0] = std::max(local[0], std::abs(d));
        local[1] += rhs[l] * rhs[l];
      }
  double mx = 0, sum = 0;
  MPI_Allreduce(&local[0], &mx, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  MPI_Allreduce(&local[1], &sum, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  max_div = mx;
  rhs_norm = std::sqrt(sum);
}

const char* kColumn = R"(
domain: {size: [0.5, 1.0, 0.5], cell_size: 0.0625}
materials: {water: {density: 1000}}
fluids: [{shape: box, material: water, min: [0, 0, 0], max: [0.5, 0.5, 0.5]}]
time: {frames: 1, fps: 10}
pressure: {rtol: 1.0e-8}
)";

}  // namespace

class PressureSolvers : public testing::TestWithParam<std::string> {};

TEST_P(PressureSolvers, ProjectionLeavesNoDivergenceAboveTheTolerance) {
  FLOE_REQUIRE_BACKEND();
  floe::Scene s = floe::test::scene_from(R"(
domain: {size: [1, 0.5, 0.5], cell_size: 0.0625}
materials: {water: {density: 1000}}
fluids: [{shape: box, material: water, min: [0.1, 0, 0], max: [0.8, 0.3, 0.5]},
         {shape: sphere, material: water, center: [0.5, 0.4, 0.25], radius: 0.08}]
time: {frames: 1, fps: 30}
)",
                                         {"pressure.rtol=1.0e-7", "pressure.solver=" + GetParam()});
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::test::project_swirl(sim, 0.01);
  double max_div = 0, rhs_norm = 0;
  divergence_norms(sim, max_div, rhs_norm);
  ASSERT_GT(rhs_norm, 1.0) << "the test field must be far from divergence-free";
  EXPECT_TRUE(sim.report.pressure_converged);
  EXPECT_LE(sim.report.pressure_residual, 1e-7);
  // |div after| is the solver's residual, whose 2-norm is at most rtol ||b||.
  EXPECT_LE(max_div, 1e-7 * rhs_norm);
}

INSTANTIATE_TEST_SUITE_P(Pressure, PressureSolvers, testing::Values("gamg", "mgpcg"));

/// A column of water at rest for 40 steps: slower than free fall by far, and
/// its pressure rho g depth to 1 % below the surface cell.
static void expect_hydrostatic_column(const std::vector<std::string>& sets) {
  floe::Scene s = floe::test::scene_from(kColumn, sets);
  floe::test::Stepped run(s);
  floe::Simulation& sim = run.sim;
  double dt = 0;
  for (int n = 0; n < 40; ++n) dt = run.step_cfl(100.0);
  floe::Totals t = floe::measure(sim);
  // Free fall over the same time would reach g t; at rest means far below it.
  EXPECT_LT(t.max_speed, 0.01 * 9.81 * sim.time) << "after " << sim.time << " s";

  const floe::GridView& v = sim.grid.view;
  std::vector<double> P = sim.grid.pressure.to_host();
  std::vector<int> cell = sim.grid.cell.to_host();
  double worst = 0;
  for (int k = v.lo[2]; k < v.hi[2]; ++k)
    for (int j = v.lo[1]; j < v.hi[1]; ++j)
      for (int i = v.lo[0]; i < v.hi[0]; ++i) {
        double depth = 0.5 - (j + 0.5) * s.h;
        if (depth < 1.5 * s.h) continue;  // the surface cell carries the interface
        ASSERT_EQ(cell[v.idx(i, j, k)], floe::kLiquid);
        double p = P[v.idx(i, j, k)] * 1000.0 * s.h / dt;  // P = p dt / (rho h)
        worst = std::max(worst, std::abs(p / (1000.0 * 9.81 * depth) - 1));
      }
  double all = 0;
  MPI_Allreduce(&worst, &all, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  EXPECT_LT(all, 0.01);
}

TEST(Pressure, HydrostaticColumnStaysAtRestWithPressureRhoGDepth) {
  FLOE_REQUIRE_BACKEND();
  expect_hydrostatic_column({});
}

TEST(Pressure, HydrostaticColumnStaysAtRestWithApicToo) {
  FLOE_REQUIRE_BACKEND();
  // APIC keeps the air faces p2g gave a velocity, but not beside the liquid:
  // there they let the particles above the surface fall freely onto it
  // (0.56 m/s within 2 s, the pressure 1.7 % off).
  expect_hydrostatic_column({"flip.transfer=apic"});
}

TEST(Pressure, HydrostaticColumnStaysAtRestWithTheDensityProjectionToo) {
  FLOE_REQUIRE_BACKEND();
  // The particles' shift must not stir a liquid at rest.
  expect_hydrostatic_column({"flip.density_projection=1"});
}

TEST(Pressure, HydrostaticColumnStaysAtRestWithThePressurePredictedToo) {
  FLOE_REQUIRE_BACKEND();
  // The push's change along the move is 0 for a liquid at rest: its jumps at
  // the surface, sampled, would stir it (0.5 m/s in 2.3 s).
  expect_hydrostatic_column({"flip.predict_pressure=true"});
}

namespace {

/// A column of water turning rigidly at 1 turn/s about its axis in zero
/// gravity (floor to ceiling, so no end moves), for 0.2 s: the angular
/// velocity of the particles within 2/3 of its radius (no surface in their
/// stencils) over its first value, the whole column's angular momentum over
/// its first, and the loss the split predicts, the sum over the steps of
/// (w dt)^2 / 2 (a velocity carried along an arc of w dt without turning,
/// then projected, keeps cos(w dt) of its speed), and the first step's share
/// of it (no pressure yet to predict from).
struct TurnKept {
  double kept, whole, predicted, first;
};

/// Water turning once a second about y in zero gravity, 0.03125 m cells: a
/// box of side `side` holding `fluid` (a shape's keys), one frame at `fps`.
floe::Scene turning_water(double side, const std::string& fluid, int fps,
                          const std::vector<std::string>& sets) {
  char yaml[512];
  std::snprintf(yaml, sizeof yaml,
                "domain: {size: [%g, %g, %g], cell_size: 0.03125}\n"
                "gravity: [0, 0, 0]\n"
                "materials: {water: {density: 1000}}\n"
                "fluids: [{%s, material: water, spin: [0, 6.283185307179586, 0]}]\n"
                "time: {frames: 1, fps: %d}\n",
                side, side, side, fluid.c_str(), fps);
  return floe::test::scene_from(yaml, sets);
}

TurnKept turning_column(const std::vector<std::string>& sets) {
  floe::Scene s = turning_water(
      1, "shape: cylinder, center: [0.5, 0.5, 0.5], radius: 0.3, height: 1.0, axis: y", 5, sets);
  floe::test::Stepped run(s);
  floe::Simulation& sim = run.sim;
  // sum (v x r)_y and sum r^2 over the inner particles (their mean angular
  // velocity), and sum (v x r)_y over all of them.
  struct Spin {
    double inner, whole;
  };
  auto spin = [&] {
    std::vector<floe::Vec3f> x = sim.particles.x.to_host(), v = sim.particles.v.to_host();
    double local[3] = {0, 0, 0}, all[3] = {0, 0, 0};
    for (size_t p = 0; p < x.size(); ++p) {
      double dx = x[p].x - 0.5, dz = x[p].z - 0.5, r2 = dx * dx + dz * dz;
      double l = v[p].x * dz - v[p].z * dx;
      local[2] += l;
      if (r2 <= 0.2 * 0.2) local[0] += l, local[1] += r2;
    }
    MPI_Allreduce(local, all, 3, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    return Spin{all[0] / all[1], all[2]};
  };
  Spin start = spin();
  double predicted = 0, first = -1, w = 2 * M_PI;
  while (sim.time < 0.2 - 1e-9) {
    double dt = run.step_cfl(0.2);
    predicted += (w * dt) * (w * dt) / 2;
    if (first < 0) first = predicted;
  }
  Spin end = spin();
  return {end.inner / start.inner, end.whole / start.whole, predicted, first};
}

}  // namespace

TEST(Pressure, ATurningColumnKeepsItsSpinWithThePressurePredicted) {
  FLOE_REQUIRE_BACKEND();
  // Without the prediction the inner liquid loses what the split predicts
  // (measured 0.92 of it); with it, the push's turn along each move is given
  // back (measured 0.14 of it, most of that in the first two steps, before
  // a pressure is there to predict from).
  TurnKept off = turning_column({"flip.move=rk2", "flip.predict_pressure=false"});
  TurnKept on = turning_column({"flip.move=rk2", "flip.predict_pressure=true"});
  EXPECT_GT(1 - off.kept, 0.7 * off.predicted) << "the split's loss is not what (w dt)^2 / 2 says";
  EXPECT_LT(1 - on.kept, 0.4 * on.predicted);
  std::printf("a turning column over 0.2 s: the split predicts %.4f lost; kept %.4f without the "
              "prediction, %.4f with it\n",
              off.predicted, off.kept, on.kept);
}

TEST(Pressure, ATurningColumnKeepsItsSpinToItsSurfaceWithThePressurePredicted) {
  FLOE_REQUIRE_BACKEND();
  // The whole column, surface and all, pure FLIP with the increment
  // consistent (so that the split is what is left to lose): every step but
  // the first (no pressure yet) is predicted, so the loss is the first
  // step's share of the split's and a tenth of the rest at most. With the
  // last push only one face past the surface, the particles at the surface
  // read faces without one and kept only the projection (measured 0.9877,
  // past that bound; 0.9928 with the push grown as far as the velocity).
  std::vector<std::string> pure = {"flip.transfer=flip", "flip.move=rk2", "flip.ratio=1",
                                   "flip.density_projection=0", "flip.consistent_increment=true",
                                   "flip.predict_pressure=false"};
  TurnKept off = turning_column(pure);
  pure.back() = "flip.predict_pressure=true";
  TurnKept on = turning_column(pure);
  EXPECT_GT(1 - off.whole, 0.7 * off.predicted) << "the split's loss is not what (w dt)^2 / 2 says";
  EXPECT_LT(1 - on.whole, on.first + 0.1 * (on.predicted - on.first));
  std::printf("the whole turning column over 0.2 s: the split predicts %.4f lost (%.4f in the "
              "first step); kept %.4f without the prediction, %.4f with it\n",
              off.predicted, off.first, off.whole, on.whole);
}

namespace {

/// The particles' angular momentum about y through their centre, over all
/// ranks; with `affine` (APIC) the affine part each particle splats too
/// (Jiang et al. 2015: the sum over its faces of w (x_i - x_p) x e_a (c_a .
/// (x_i - x_p)), D_a c_a x e_a, with D_a's diagonal f (1 - f) h^2 for the
/// trilinear weights at its offsets f on face grid a).
double momentum_about_y(floe::Simulation& sim, bool affine) {
  floe::HostParticles hp = floe::to_host(sim.particles);
  double m[4] = {0, 0, 0, double(hp.x.size())}, c[4];
  for (const floe::Vec3f& q : hp.x) m[0] += q.x, m[1] += q.y, m[2] += q.z;
  MPI_Allreduce(m, c, 4, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  const double h = sim.grid.view.h;
  auto spread = [&](double x, double offset) {  // f (1 - f) h^2
    double g = x / h - offset, f = g - std::floor(g);
    return f * (1 - f) * h * h;
  };
  double l = 0, all = 0;
  for (size_t p = 0; p < hp.x.size(); ++p) {
    const floe::Vec3f& q = hp.x[p];
    l += (q.z - c[2] / c[3]) * hp.v[p].x - (q.x - c[0] / c[3]) * hp.v[p].z;
    if (affine) l += spread(q.z, 0.5) * hp.c[0][p].z - spread(q.x, 0.5) * hp.c[2][p].x;
  }
  MPI_Allreduce(&l, &all, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  return all;
}

/// A ball of water of radius 0.2 m turning once a second about y, alone in
/// zero gravity, ten steps with `sets`: its angular momentum over its first.
double ball_spin_kept(double side, const std::vector<std::string>& sets) {
  char ball[96];
  std::snprintf(ball, sizeof ball, "shape: sphere, center: [%g, %g, %g], radius: 0.2", side / 2,
                side / 2, side / 2);
  floe::Scene s = turning_water(side, ball, 1, sets);
  floe::test::Stepped run(s);
  bool affine = run.sim.particles.columns.affine;
  double before = momentum_about_y(run.sim, affine);
  for (int step = 0; step < 10; ++step) run.step_cfl(10.0);
  return momentum_about_y(run.sim, affine) / before;
}

/// Pure FLIP without the density projection at a sixteenth of the CFL number.
double flip_ball_spin_kept(const std::vector<std::string>& sets) {
  std::vector<std::string> all = {"flip.transfer=flip", "flip.ratio=1", "flip.density_projection=0",
                                  "flip.predict_pressure=false", "time.cfl=0.0625"};
  all.insert(all.end(), sets.begin(), sets.end());
  return ball_spin_kept(2, all);
}

}  // namespace

TEST(Pressure, ATurningBallKeepsItsSpinAtSmallStepsWithTheIncrementConsistent) {
  FLOE_REQUIRE_BACKEND();
  // At these steps the split's (w dt)^2 / 2 is 5e-5 a step. FLIP's increment
  // on the air faces beside the surface (p2g's value there, overwritten after
  // the projection by the extrapolation) takes 0.1-1 % a step whatever dt
  // (measured 2.2 % in ten steps); taken as the increment extrapolated, the
  // spin is kept (measured 0.9998).
  double off = flip_ball_spin_kept({"flip.consistent_increment=false"});
  double on = flip_ball_spin_kept({"flip.consistent_increment=true"});
  EXPECT_LT(off, 0.99) << "the surface's increment no longer loses spin: is this test still needed?";
  EXPECT_NEAR(on, 1.0, 2e-3);
  std::printf("a turning ball, ten small steps: L kept %.5f, %.5f with the increment consistent\n",
              off, on);
}

TEST(Pressure, ApicMovesATurningBallWithoutLosingItsSpin) {
  FLOE_REQUIRE_BACKEND();
  // APIC's p2g and g2p keep angular momentum, the pressure's push is central
  // and the move along the new velocity leaves x x v as it was: what the ball
  // still loses is the extrapolation's overwrite of the air faces beside its
  // surface. RK2's move took (w dt)^2 / 2 more a step (1.2 % at this CFL
  // number, 12 % in ten steps). At the default CFL number, a quarter turn: the
  // rim reaches 0.27 m from the axis, clear of the 1 m box's walls.
  double kept = ball_spin_kept(1, {"flip.transfer=apic", "flip.density_projection=0",
                                    "flip.predict_pressure=false"});
  double rk2 = 10 * 0.5 * std::pow(2 * M_PI * 0.025, 2);  // ten steps' (w dt)^2 / 2 at dt 0.025
  EXPECT_GT(kept, 1.0 - 0.5 * rk2) << "the move no longer keeps x x v";
  EXPECT_LT(kept, 1.0 + 1e-3);
  // The density projection's shift turns each shifted particle's velocity
  // with it (u - 2 C d): a small change either way.
  double shifted = ball_spin_kept(1, {"flip.transfer=apic"});
  std::printf("a turning ball with APIC, ten steps at CFL 1: L kept %.6f, %.6f with the density "
              "projection (RK2's move would take %.3f more)\n", kept, shifted, rk2);
}

TEST(Pressure, FlipMovesATurningBallStraightWithoutLosingItsSpin) {
  FLOE_REQUIRE_BACKEND();
  // Pure FLIP (the increment consistent, no density projection), moved by
  // the grid's new velocity (flip.move auto, away from the walls) against RK2
  // everywhere: RK2's midpoint takes (w dt)^2 / 2 a step that the straight
  // move does not.
  std::vector<std::string> pure = {"flip.transfer=flip", "flip.ratio=1", "flip.density_projection=0",
                                   "flip.predict_pressure=false"};
  double straight = ball_spin_kept(1, pure);
  pure.push_back("flip.move=rk2");
  double rk2_kept = ball_spin_kept(1, pure);
  double rk2 = 10 * 0.5 * std::pow(2 * M_PI * 0.025, 2);
  EXPECT_GT(straight, 1.0 - 0.5 * rk2) << "the straight move no longer keeps x x u";
  EXPECT_LT(rk2_kept, 1.0 - 0.5 * rk2) << "RK2 no longer loses what (w dt)^2 / 2 says";
  std::printf("a turning ball, pure FLIP, ten steps at CFL 1: L kept %.6f moved straight, %.6f "
              "by RK2 (its (w dt)^2 / 2: %.3f)\n", straight, rk2_kept, rk2);
}

TEST(Pressure, AFailingSolveIsRetriedWithSmallerStepsThenReported) {
  FLOE_REQUIRE_BACKEND();
  // Two Jacobi-CG iterations cannot reach 1e-6: every attempt fails.
  floe::Scene s = floe::test::scene_from(floe::test::dam_break_yaml(16, 8, 8),
                                         {"pressure.solver=jacobi", "pressure.max_iterations=2"});
  floe::Simulation sim = floe::make_simulation(s, MPI_COMM_WORLD, floe::test::backend());
  floe::RunOptions opt = floe::test::unwritten();
  try {
    floe::run(sim, opt);
    FAIL() << "a solve that cannot converge was not reported";
  } catch (const std::runtime_error& e) {
    std::string m = e.what();
    EXPECT_NE(m.find("pressure solve did not converge at step 1"), std::string::npos) << m;
    EXPECT_NE(m.find("after 3 retries"), std::string::npos) << m;
  }
  EXPECT_EQ(sim.step, 0);  // no step was taken on an unconverged pressure
}
